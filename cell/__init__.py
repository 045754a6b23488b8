"""workcell: a MuJoCo simulator of industrial robot work cells (plant, tools and CLI)."""

__version__ = "0.1.0"
