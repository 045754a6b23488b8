"""Registers `workcell/WorkCell-v0` with Gymnasium by its entry point: the env (cell.gym.env), and
MuJoCo with it, are imported only when it is made. Gymnasium 1.x reads no plugin entry points of
installed packages, so `import cell` registers it (cell/__init__.py), and
`gymnasium.make("cell:workcell/WorkCell-v0")` imports `cell` itself."""

from __future__ import annotations

import gymnasium

ENV_ID = "workcell/WorkCell-v0"
ENTRY_POINT = "cell.gym.env:WorkCellEnv"


def register() -> None:
    """Register the env once (again: nothing)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point=ENTRY_POINT)
