"""Scenario schema: frozen dataclasses, one per TOML table, with defaults and ranges.

A field's metadata may carry `lo`/`hi` (inclusive range), `choices`, `length` (for vectors) and
`doc`. The loader (`cell.scenario.loader`) checks every key against these declarations.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from cell.scenario.events import EventSpec
from cell.scenario.inline_schema import SeamSpec, StationSpec, TransferSpec
from cell.scenario.nsync_schema import PartTypeSpec
from cell.scenario.safety_schema import SafetySpec
from cell.scenario.schema_fields import spec


@dataclass(frozen=True)
class RunSpec:
    """How long and how finely to simulate."""
    parts: int = spec(20, lo=0, hi=1_000_000, doc="stop after this many finished parts (0: no limit)")
    duration_s: float = spec(3600.0, lo=0.0, hi=1e6, doc="stop after this much simulated time")
    seed: int = spec(1, lo=0, hi=2**31 - 1)
    physics_dt_s: float = spec(0.002, lo=0.0005, hi=0.01, doc="MuJoCo timestep")
    scan_s: float = spec(0.010, lo=0.001, hi=0.1, doc="PLC scan period")
    path_rate_hz: float = spec(250.0, lo=60.0, hi=2000.0, doc="robot path-update rate")
    skip_quiescent: bool = spec(True, doc="coast the clock without physics while the cell is "
                                "still and nothing is commanded (cell.sim.quiescence; exact to a scan)")


@dataclass(frozen=True)
class RobotSpec:
    """The robot: its model, where it stands and how fast its programs move it."""
    name: str = spec("r1")
    kind: str = spec("arm6", choices=("arm6", "cylindrical", "polar", "cartesian"),
                     doc="configuration: arm6 (jointed arm), cylindrical, polar, cartesian (gantry)")
    model: str = spec("arm6", choices=("arm6", "cylindrical", "polar", "cartesian"),
                      doc="the robot's model in models/; equals kind (set from it when not given)")
    base_xyz: tuple[float, ...] = spec((0.0, 0.0, 0.45), length=3, doc="base frame in the world, m")
    base_yaw_deg: float = spec(0.0, lo=-360.0, hi=360.0)
    pedestal: bool = spec(True, doc="stand the robot on a pedestal below its base")
    joint_speed: float = spec(1.0, lo=0.05, hi=1.0, doc="fraction of each joint's maximum rate")
    joint_accel: float = spec(1.0, lo=0.05, hi=1.0, doc="fraction of each joint's maximum acceleration")
    tcp_speed_mps: float = spec(1.0, lo=0.01, hi=2.0, doc="straight-line TCP speed")
    tcp_accel_mps2: float = spec(4.0, lo=0.1, hi=20.0)
    approach_height_m: float = spec(0.10, lo=0.02, hi=0.4, doc="via points above a station")
    motion: str = spec("joint", choices=("joint", "slew"), doc="motion type between via points")
    job_timeout_s: float = spec(30.0, lo=1.0, hi=600.0)
    home_yaw_deg: float = spec(165.0, lo=-170.0, hi=170.0,
                               doc="J1 of the home pose (the model's home keyframe otherwise)")
    home_deg: tuple[float, ...] = spec((), doc="a taught home pose, six joint values: degrees, "
                                       "or mm for a prismatic joint")
    rated_torque_fraction: float = spec(1.0, lo=0.05, hi=1.0,
                                        doc="share of each joint's rated torque (the model's "
                                        "dh.toml torque_nm) a move may use: the payload check "
                                        "slows moves to fit it; below 1 for weaker drives")
    machines: tuple[str, ...] = spec((), doc="[[robots]]: the machining centres this robot "
                                     "serves, by name (one robot: every machine)")
    pallet: str = spec("", doc="[[robots]]: the output pallet this robot places on, by name "
                       "(one robot: the cell's pallet)")
    rail: str = spec("", doc="the floor track this robot stands on, by name (layout = mobile: "
                     "the cell's [rail], set from it when not given)")


@dataclass(frozen=True)
class GripperSpec:
    """The end effector."""
    kind: str = spec("parallel", choices=("parallel", "vacuum", "double"))
    close_time_s: float = spec(0.12, lo=0.01, hi=2.0, doc="closing command ramp")
    grasp_retries: int = spec(2, lo=0, hi=10)


@dataclass(frozen=True)
class ArrivalSpec:
    """When the infeed releases raw parts onto the conveyor."""
    kind: str = spec("periodic", choices=("periodic", "random", "list"))
    period_s: float = spec(8.0, lo=0.5, hi=1e5, doc="periodic: time between releases")
    mean_s: float = spec(8.0, lo=0.5, hi=1e5, doc="random: mean time between releases (exponential)")
    min_gap_s: float = spec(1.0, lo=0.0, hi=1e4, doc="random: shortest gap between releases")
    start_s: float = spec(0.0, lo=0.0, hi=1e6)
    times_s: tuple[float, ...] = spec((), doc="list: release times")
    max_queue: int = spec(4, lo=1, hi=200, doc="parts on the belt at most; the infeed waits when full")


@dataclass(frozen=True)
class PartSpec:
    """The raw part."""
    shape: str = spec("box", choices=("box", "cylinder"))
    size_m: tuple[float, ...] = spec((0.05, 0.05, 0.05), doc="box: x y z edges; cylinder: diameter height")
    mass_kg: float = spec(0.2, lo=0.01, hi=5.0)
    friction: float = spec(0.8, lo=0.05, hi=2.0)


@dataclass(frozen=True)
class ConveyorSpec:
    """The infeed conveyor; `pick_xyz` is the part stop on the belt centreline at floor level."""
    name: str = spec("cv1")
    pick_xyz: tuple[float, ...] = spec((0.62, 0.0, 0.0), length=3)
    yaw_deg: float = spec(-90.0, lo=-360.0, hi=360.0, doc="direction of belt travel")
    speed_mps: float = spec(0.25, lo=0.01, hi=1.0)


@dataclass(frozen=True)
class MachineSpec:
    """A machining centre, placed by its fixture; yaw turns its door toward the robot."""
    name: str = spec("mc1")
    xyz: tuple[float, ...] = spec((0.0, -0.80, 0.0), length=3)
    yaw_deg: float = spec(90.0, lo=-360.0, hi=360.0)
    machining_time_s: float = spec(6.0, lo=0.1, hi=1e5)
    approach_clearance_m: float = spec(0.25, lo=0.05, hi=1.0,
                                       doc="the robot waits this far in front of the door")


@dataclass(frozen=True)
class PalletSpec:
    """The output pallet: rows x cols slots at a pitch, centred on `xyz`."""
    name: str = spec("pal1")
    xyz: tuple[float, ...] = spec((0.0, 0.62, 0.0), length=3)
    yaw_deg: float = spec(0.0, lo=-360.0, hi=360.0)
    rows: int = spec(2, lo=1, hi=10)
    cols: int = spec(3, lo=1, hi=10)
    pitch_m: tuple[float, ...] = spec((0.11, 0.11), length=2)
    swap_time_s: float = spec(10.0, lo=0.0, hi=1e4)


@dataclass(frozen=True)
class RailSpec:
    """`[rail]`: a floor track with a carriage the robot stands on (layout = mobile), the seventh
    axis. Travel 0 puts the robot's base above `start_xy`; positive travel runs along `yaw_deg`."""
    name: str = spec("tr1")
    start_xy: tuple[float, ...] = spec((0.0, 0.0), length=2, doc="track start on the floor, m")
    yaw_deg: float = spec(0.0, lo=-360.0, hi=360.0, doc="direction of travel")
    length_m: float = spec(3.0, lo=0.5, hi=20.0, doc="travel of the carriage")
    speed_mps: float = spec(1.0, lo=0.05, hi=3.0, doc="highest carriage speed")
    accel_mps2: float = spec(2.0, lo=0.1, hi=10.0, doc="highest carriage acceleration")
    carriage_height_m: float = spec(0.45, lo=0.15, hi=1.5,
                                    doc="height of the robot's base (the carriage top) above the floor")
    home_m: float = spec(0.0, lo=0.0, hi=20.0, doc="track position of home")
    coordinated: bool = spec(True, doc="true: track and arm in one seven-axis joint move; "
                             "false: the track travels first, then the arm moves")


@dataclass(frozen=True)
class FaultsSpec:
    """`[faults]`: how the cell controller detects faults and recovers from them."""
    grasp_timeout_s: float = spec(1.0, lo=0.05, hi=60.0, doc="close -> grasp sensed, else retry")
    auto_recover_s: float = spec(5.0, lo=0.0, hi=3600.0,
                                 doc="recovery delay after a dropped part when there is no reset")
    debounce_s: float = spec(0.2, lo=0.0, hi=10.0, doc="plausibility checks hold this long")
    interlock_timeouts_s: dict[str, float] = spec(
        factory=dict, doc="per-interlock wait timeouts (s), e.g. raw_part_present = 60")


@dataclass(frozen=True)
class Scenario:
    """A whole cell: what is in it, where, and how it is run."""
    name: str = spec("cell")
    description: str = spec("")
    layout: str = spec("robot_centred", choices=("robot_centred", "mobile", "in_line"),
                       doc="robot_centred: the robot on a pedestal; mobile: on the floor track "
                       "[rail]; in_line: robots along a transfer [transfer] at [[stations]]")
    run: RunSpec = spec(factory=RunSpec)
    robot: RobotSpec = spec(factory=RobotSpec)
    gripper: GripperSpec = spec(factory=GripperSpec)
    part: PartSpec = spec(factory=PartSpec)
    arrivals: ArrivalSpec = spec(factory=ArrivalSpec)
    conveyor: ConveyorSpec = spec(factory=ConveyorSpec)
    machine: MachineSpec = spec(factory=MachineSpec)
    machines: tuple[MachineSpec, ...] = spec(
        (), doc="[[machines]]: the machining centres, when more than one")
    pallet: PalletSpec = spec(factory=PalletSpec)
    robots: tuple[RobotSpec, ...] = spec(
        (), doc="[[robots]]: the robots, when more than one (each serves its own machines)")
    pallets: tuple[PalletSpec, ...] = spec(
        (), doc="[[pallets]]: the output pallets, when more than one (one per robot)")
    safety: SafetySpec = spec(factory=SafetySpec)
    rail: RailSpec = spec(factory=RailSpec, doc="[rail]: the floor track of a mobile cell")
    events: tuple[EventSpec, ...] = spec((), doc="[[events]]: operator, e-stop, reset, faults")
    transfer: TransferSpec = spec(factory=TransferSpec, doc="[transfer]: the in-line cell's "
                                  "transfer system")
    stations: tuple[StationSpec, ...] = spec((), doc="[[stations]]: the in-line cell's robot "
                                             "stations along the transfer")
    seams: tuple[SeamSpec, ...] = spec((), doc="[[seams]]: process paths in the part's frame")
    part_types: tuple[PartTypeSpec, ...] = spec((), doc="[[part_types]]: the mix of a "
                                                "non-synchronous line (tags pick programs)")
    faults: FaultsSpec = spec(factory=FaultsSpec)
    source: str = spec("", doc="the file it was loaded from (set by the loader)")

    @property
    def all_machines(self) -> tuple[MachineSpec, ...]:
        """The cell's machining centres in scenario order: `[[machines]]`, else the one `[machine]`."""
        return self.machines or (self.machine,)

    @property
    def mobile(self) -> bool:
        """Whether the robot stands on the floor track `rail` (layout = mobile)."""
        return self.layout == "mobile"

    @property
    def in_line(self) -> bool:
        """Whether the robots stand along a transfer (layout = in_line)."""
        return self.layout == "in_line"

    @property
    def all_robots(self) -> tuple[RobotSpec, ...]:
        """The cell's robots in scenario order: `[[robots]]`, else the one `[robot]`."""
        return self.robots or (self.robot,)

    @property
    def all_pallets(self) -> tuple[PalletSpec, ...]:
        """The cell's output pallets in scenario order: `[[pallets]]`, else the one `[pallet]`."""
        return self.pallets or (self.pallet,)

    def served_machines(self, robot: RobotSpec) -> tuple[MachineSpec, ...]:
        """The machining centres `robot` serves, in scenario order: those it names, else all."""
        if not robot.machines:
            return self.all_machines
        return tuple(mc for mc in self.all_machines if mc.name in robot.machines)

    def robot_pallet(self, robot: RobotSpec) -> PalletSpec:
        """The output pallet `robot` places on: the one it names, else the cell's pallet."""
        if not robot.pallet:
            return self.all_pallets[0]
        return next(p for p in self.all_pallets if p.name == robot.pallet)

    def machine_key(self, name: str) -> str:
        """The scenario key of machine `name`: `machines[k]`, or `machine` for the one."""
        if not self.machines:
            return "machine"
        return f"machines[{[mc.name for mc in self.machines].index(name)}]"

    def pallet_key(self, name: str) -> str:
        """The scenario key of pallet `name`: `pallets[k]`, or `pallet` for the one."""
        if not self.pallets:
            return "pallet"
        return f"pallets[{[p.name for p in self.pallets].index(name)}]"

    def robot_key(self, name: str) -> str:
        """The scenario key of robot `name`: `robots[k]`, or `robot` for the one."""
        if not self.robots:
            return "robot"
        return f"robots[{[r.name for r in self.robots].index(name)}]"

    def sub_cell(self, robot: RobotSpec) -> "Scenario":
        """The cell as `robot` sees it: the same scenario with `robot` as its `robot` (its
        program and controllers are built from it; `served_machines(robot)` and
        `robot_pallet(robot)` say which stations are its own)."""
        return dataclasses.replace(self, robot=robot)
