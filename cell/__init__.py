"""workcell: a MuJoCo simulator of industrial robot work cells (plant, tools and CLI)."""

from cell.registration import register as _register_env

__version__ = "0.1.0"

_register_env()   # `gymnasium.make("workcell/WorkCell-v0")` after `import cell`
