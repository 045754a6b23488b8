"""Test rig: the carrier loop alone in MuJoCo with its block and controllers, scanned as the
plant does (sensors -> block.read -> controllers -> block.write -> physics), and a timed robot
side that finishes each program after a given time (a test double for the stations' robots)."""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco

from cell.devices.carrier_geometry import LoopGeometry
from cell.devices.carrier_loop import build_carrier_loop
from cell.signals import SignalImage
from cell.sim.blocks.base import SensorFrame
from cell.sim.blocks.carrier_loop import CarrierLoopIO, PartLook
from controllers.carrier_load import LoadConfig, LoadController
from controllers.carrier_station import StationStopConfig, StationStopController
from controllers.carrier_units import UnitConfig, UnitController

DT_S, SCAN_S = 0.002, 0.010


@dataclass
class TimedWork:
    """Finishes `<tf>.<st>.program` after `times_s[program]` seconds of `work_start`."""

    loop: str
    station: str
    times_s: dict[str, float]
    started: float | None = None
    log: list[tuple[float, str]] = field(default_factory=list)

    def scan(self, t: float, image: SignalImage) -> None:
        p = f"{self.loop}.{self.station}"
        if image[f"{p}.work_start"] is True:
            if self.started is None:
                self.started = t
                self.log.append((t, str(image[f"{p}.program"])))
            elif t - self.started >= self.times_s[str(image[f"{p}.program"])] - 1e-9:
                image[f"{p}.work_done"] = True
        else:
            self.started = None
            image[f"{p}.work_done"] = False


def loop_controllers(geo: LoopGeometry, programs: dict[str, dict[str, str]],
                     mix: tuple[tuple[str, float], ...], load_time_s: float = 1.0,
                     parts: int = 0, seed: int = 1, tf: str = "tf1") -> list:
    """The load station, station stops and units for `geo` (as the composition builds them)."""
    debounce = 3 * 0.02 / geo.speed_mps
    stops = (*geo.station_names, "end")
    end_cap = int((geo.stop("end").face_x_m - geo.stop(geo.station_names[-1]).face_x_m)
                  // geo.pitch_m)
    caps = [geo.buffer_capacity + 1] * len(geo.station_names) + [end_cap]
    out: list = [LoadController(LoadConfig(tf, mix, stops[0], caps[0], load_time_s, parts, seed,
                                           debounce))]
    for i, st in enumerate(geo.station_names):
        out.append(StationStopController(StationStopConfig(
            tf, st, stops[i + 1], caps[i + 1], stops[i + 1] != "end", programs.get(st, {}),
            debounce)))
    out.append(UnitController(UnitConfig(tf, "end", "end", True, +1, f"{tf}.landing_occupied")))
    out.append(UnitController(UnitConfig(tf, "start", "return", False, -1,
                                         f"{tf}.entry_occupied")))
    return out


class LoopRig:
    """The loop `geo` with its controllers and robot-side doubles, stepped scan by scan."""

    def __init__(self, geo: LoopGeometry, controllers: list, work: list[TimedWork],
                 looks: dict[str, PartLook] | None = None, lift_time_s: float = 0.4) -> None:
        spec = build_carrier_loop(geo)
        spec.option.timestep = DT_S
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[10, 10, 0.1])
        parent = mujoco.MjSpec()
        parent.option.timestep = DT_S
        parent.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        frame = parent.worldbody.add_frame()
        parent.attach(spec, prefix="tf1/", frame=frame)
        self.m = parent.compile()
        self.d = mujoco.MjData(self.m)
        mujoco.mj_forward(self.m, self.d)
        self.frame = SensorFrame()
        self.block = CarrierLoopIO("tf1", self.m, self.d, self.frame, geo=geo, prefix="tf1/",
                                   lift_time_s=lift_time_s, looks=looks or {})
        self.image = SignalImage()
        self.block.declare(self.image)
        self.controllers = controllers
        self.work = work
        for c in controllers:
            c.declare(self.image)
        self.t = 0.0
        self.steps = int(round(SCAN_S / DT_S))

    def scan(self) -> None:
        """One PLC scan and the physics to the next."""
        self.image.set_time(self.t)
        self.frame.values = self.d.sensordata.tolist()
        self.block.read(self.t, self.image)
        for c in self.controllers:
            c.scan(self.t, self.image)
        for w in self.work:
            w.scan(self.t, self.image)
        self.block.write(self.t, self.image, SCAN_S)
        mujoco.mj_step(self.m, self.d, nstep=self.steps)
        self.t += SCAN_S

    def run(self, until_s: float, each=None) -> None:  # type: ignore[no-untyped-def]
        """Scan until `until_s`, calling `each(rig)` after every scan when given."""
        while self.t < until_s - 1e-9:
            self.scan()
            if each is not None:
                each(self)
