"""The `spec` field helper of the scenario schema: defaults with the loader's metadata."""

from __future__ import annotations

from dataclasses import field
from typing import Any


def spec(default: Any = None, *, lo: float | None = None, hi: float | None = None,
         choices: tuple[str, ...] | None = None, length: int | None = None, doc: str = "",
         factory: Any = None) -> Any:
    """A dataclass field with the loader's metadata."""
    meta = {"lo": lo, "hi": hi, "choices": choices, "length": length, "doc": doc}
    if factory is not None:
        return field(default_factory=factory, metadata=meta)
    return field(default=default, metadata=meta)
