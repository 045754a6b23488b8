"""Part presence on the pallet slots: one upward light beam per slot, cast by MuJoCo's `mj_ray`.

A touch sensor cannot see a part that rests there: MuJoCo puts a resting part to sleep and a
sleeping body has no contacts. A beam from just below the slot's surface up through it is broken
by a part standing on the slot, asleep or not, and not by a gripper passing above (a part
shorter than the gap would be; parts are at least a few centimetres tall). One ray per slot per
PLC scan costs about 1 us each, far less than a rangefinder sensor evaluated at every physics step.
"""

from __future__ import annotations

import mujoco
import numpy as np

BEAM_START_BELOW_M = 0.005     # the emitter sits 5 mm under the slot surface, in the board
                               # (deeper than a resting part ever sinks into it)
BLOCKED_WITHIN_M = 0.010       # a part standing on the slot breaks the beam within 10 mm


class SlotEyes:
    """Presence of a part on each pallet slot, from a ray up through the slot site."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, slot_sites: np.ndarray) -> None:
        self.m, self.d = model, data
        self.sites = [int(s) for s in slot_sites]
        self._board = [int(model.site_bodyid[s]) for s in self.sites]
        self._up = np.array([0.0, 0.0, 1.0])
        self._geom = np.zeros(1, dtype=np.int32)
        self._starts = [None] * len(self.sites)

    def read(self) -> list[bool]:
        """One presence value per slot, in slot order."""
        out = []
        for k, site in enumerate(self.sites):
            start = self._starts[k]
            if start is None:   # pallet boards are fixed in the world: read each start once
                start = self.d.site_xpos[site] - BEAM_START_BELOW_M * self._up
                self._starts[k] = start = np.array(start)
            dist = mujoco.mj_ray(self.m, self.d, start, self._up, None, 0, self._board[k],
                                 self._geom)
            out.append(0.0 <= dist <= BLOCKED_WITHIN_M + BEAM_START_BELOW_M)
        return out
