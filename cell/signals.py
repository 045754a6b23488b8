"""The signal image: the named inputs, outputs and internal bits a PLC scans.

Every signal is declared once with a kind (DI, DO, AI, AO, INT) and an initial value whose type
(bool, int, float or str) it keeps for life. Reads and writes are dictionary look-ups; a write
that changes a value appends `(t, name, value)` to `changes`, with `t` the simulation clock set by
`set_time` at each scan. An unknown name raises `ScenarioError` naming the close matches.

>>> img = SignalImage()
>>> img.declare("cv1.part_present", "DI", False, doc="photo-eye at the pick position")
>>> img.set_time(0.01)
>>> img["cv1.part_present"] = True
>>> img.changes[-1]
(0.01, 'cv1.part_present', True)
"""

from __future__ import annotations

import difflib
from collections.abc import Iterator

from cell.errors import ScenarioError

Value = bool | int | float | str

# IEC 61131-3 style I/O kinds: digital/analogue input/output, plus INT for internal bits
# (handshakes between controllers, counters, state names).
KINDS: tuple[str, ...] = ("DI", "DO", "AI", "AO", "INT")
_TYPES: tuple[type, ...] = (bool, int, float, str)
_TYPE_NAMES = {bool: "bool", int: "int", float: "float", str: "str"}


class SignalImage:
    """Declared signals with typed values and a log of every change.

    The hot path (`__getitem__`, `__setitem__` with an unchanged or same-typed value) does one or
    two dict look-ups and allocates nothing but the change record when a value changes.
    """

    __slots__ = ("_values", "_types", "_kinds", "_docs", "t", "changes")

    def __init__(self) -> None:
        self._values: dict[str, Value] = {}
        self._types: dict[str, type] = {}
        self._kinds: dict[str, str] = {}
        self._docs: dict[str, str] = {}
        self.t: float = 0.0
        self.changes: list[tuple[float, str, Value]] = []

    # --- declaration -------------------------------------------------------------------------
    def declare(self, name: str, kind: str, initial: Value, doc: str = "") -> None:
        """Declare `name` of `kind` with `initial` value; its type is the initial value's type.

        Declaring the same name again with the same kind and type is allowed (it keeps the
        current value); a different kind or type is a `ScenarioError`.
        """
        if kind not in KINDS:
            raise ScenarioError(f"signal {name!r}: kind {kind!r} is not one of {', '.join(KINDS)}")
        typ = type(initial)
        if typ not in _TYPES:
            typ = _coerce_type(initial)
            if typ is None:
                raise ScenarioError(
                    f"signal {name!r}: initial value {initial!r} is a {type(initial).__name__},"
                    " expected bool, int, float or str"
                )
            initial = typ(initial)
        if not name or " " in name:
            raise ScenarioError(f"signal name {name!r} must be non-empty and without spaces")
        if name in self._values:
            if self._kinds[name] != kind or self._types[name] is not typ:
                raise ScenarioError(
                    f"signal {name!r} already declared as {self._kinds[name]} "
                    f"{_TYPE_NAMES[self._types[name]]}, not {kind} {_TYPE_NAMES[typ]}"
                )
            if doc and not self._docs[name]:
                self._docs[name] = doc
            return
        self._values[name] = initial
        self._types[name] = typ
        self._kinds[name] = kind
        self._docs[name] = doc

    # --- access ------------------------------------------------------------------------------
    def __getitem__(self, name: str) -> Value:
        try:
            return self._values[name]
        except KeyError:
            raise self._unknown(name) from None

    def __setitem__(self, name: str, value: Value) -> None:
        try:
            old = self._values[name]
        except KeyError:
            raise self._unknown(name) from None
        typ = self._types[name]
        if value.__class__ is not typ:
            value = self._convert(name, typ, value)
        if old != value:
            self._values[name] = value
            self.changes.append((self.t, name, value))

    def assign(self, names: tuple[str, ...] | list[str], values: list[Value]) -> None:
        """`img[name] = value` for each pair, in order (one call for a block of inputs).

        Same checks, conversions and change records as `__setitem__`.
        """
        current, types, changes, t = self._values, self._types, self.changes, self.t
        for name, value in zip(names, values, strict=True):
            try:
                old = current[name]
            except KeyError:
                raise self._unknown(name) from None
            typ = types[name]
            if value.__class__ is not typ:
                value = self._convert(name, typ, value)
            if old != value:
                current[name] = value
                changes.append((t, name, value))

    def __contains__(self, name: object) -> bool:
        return name in self._values

    def __len__(self) -> int:
        return len(self._values)

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def get(self, name: str) -> Value:
        """The value of `name` (same as `img[name]`)."""
        return self[name]

    def set_time(self, t: float) -> None:
        """Set the simulation clock (s) stamped on the changes written from now on."""
        self.t = float(t)

    # --- introspection -----------------------------------------------------------------------
    def names(self, prefix: str = "") -> list[str]:
        """Declared names starting with `prefix`, in declaration order."""
        return [n for n in self._values if n.startswith(prefix)]

    def kind(self, name: str) -> str:
        """The kind (DI, DO, AI, AO or INT) of `name`."""
        try:
            return self._kinds[name]
        except KeyError:
            raise self._unknown(name) from None

    def type_of(self, name: str) -> type:
        """The value type (bool, int, float or str) of `name`."""
        try:
            return self._types[name]
        except KeyError:
            raise self._unknown(name) from None

    def doc(self, name: str) -> str:
        """The one-line description given at declaration."""
        try:
            return self._docs[name]
        except KeyError:
            raise self._unknown(name) from None

    def snapshot(self) -> dict[str, Value]:
        """A copy of every current value."""
        return dict(self._values)

    def require(self, names: Iterator[str] | list[str] | tuple[str, ...], who: str) -> None:
        """Raise `ScenarioError` if any of `names` is undeclared (checked once at build time)."""
        missing = [n for n in names if n not in self._values]
        if missing:
            hints = "; ".join(str(self._unknown(n)) for n in missing[:3])
            raise ScenarioError(f"{who} needs undeclared signals {missing}: {hints}")

    # --- errors ------------------------------------------------------------------------------
    def _unknown(self, name: str) -> ScenarioError:
        prefix = name.split(".", 1)[0] + "."
        same_device = [n for n in self._values if n.startswith(prefix)]
        close = difflib.get_close_matches(name, list(self._values), n=5, cutoff=0.6)
        hints = close or same_device[:10]
        if hints:
            return ScenarioError(f"unknown signal {name!r}; did you mean one of: {', '.join(hints)}")
        return ScenarioError(f"unknown signal {name!r}; no signal starts with {prefix!r}")

    @staticmethod
    def _convert(name: str, typ: type, value: object) -> Value:
        """Accept numpy scalars and an int for a float; refuse anything else."""
        if typ is bool:
            if _coerce_type(value) is bool:
                return bool(value)  # type: ignore[arg-type]
        elif typ is float:
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                return float(value)
            if _coerce_type(value) in (int, float):
                return float(value)  # type: ignore[arg-type]
        elif typ is int:
            if not isinstance(value, bool) and _coerce_type(value) is int:
                return int(value)  # type: ignore[call-overload]
        raise ScenarioError(
            f"signal {name!r} is declared {_TYPE_NAMES[typ]}; cannot write {value!r} "
            f"({type(value).__name__})"
        )


def _coerce_type(value: object) -> type | None:
    """The plain Python type matching a numpy scalar (np.bool_, np.int64, np.float32, ...)."""
    if isinstance(value, bool):
        return bool
    if isinstance(value, int):
        return int
    if isinstance(value, float):
        return float
    if isinstance(value, str):
        return str
    name = type(value).__name__
    if name in ("bool_", "bool"):
        return bool
    if name.startswith(("int", "uint")):
        return int
    if name.startswith("float"):
        return float
    return None


class RisingEdge:
    """Detects a rising edge (False -> True) of one boolean signal between successive calls.

    Call once per scan: `edge(img)` is True on the first scan that sees the signal True after a
    scan that saw it False.
    """

    __slots__ = ("name", "_last")

    def __init__(self, name: str, initial: bool = False) -> None:
        self.name = name
        self._last = initial

    def __call__(self, image: SignalImage) -> bool:
        now = bool(image[self.name])
        rose = now and not self._last
        self._last = now
        return rose
