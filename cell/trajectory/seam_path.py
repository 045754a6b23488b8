"""A seam: a process path of straight lines and circular arcs, parametrised by arc length.

Built from a start point and segments (line to `to`; arc through `via` to `to`), all in one frame
(the part's). A line from a to b: p(s) = a + s (b - a) / |b - a|. An arc through p0, via, p1 has
the circumcentre c of the three points, radius R = |p0 - c|, axis n = (via - p0) x (p1 - p0)
normalised (the turning sense p0 -> via -> p1), and p(s) = c + R (cos(s / R) u + sin(s / R) v)
with u = (p0 - c) / R, v = n x u, swept from 0 to the angle of p1 (so its length is R times that
angle). `deviation` gives each point's distance to the nearest point of the path: the
perpendicular distance to a line or an arc where the foot falls on it, else to the nearer end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class _Line:
    a: np.ndarray
    b: np.ndarray

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.b - self.a))

    def at(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points and unit tangents at arc lengths s (m,) from the segment's start."""
        t = (self.b - self.a) / self.length
        return self.a + s[:, None] * t, np.broadcast_to(t, (s.size, 3)).copy()

    def distance(self, p: np.ndarray) -> np.ndarray:
        d = self.b - self.a
        u = np.clip(((p - self.a) @ d) / (d @ d), 0.0, 1.0)
        return np.linalg.norm(p - (self.a + u[:, None] * d), axis=1)


@dataclass(frozen=True)
class _Arc:
    centre: np.ndarray
    radius: float
    u: np.ndarray
    v: np.ndarray
    n: np.ndarray
    sweep_rad: float

    @classmethod
    def through(cls, p0: np.ndarray, via: np.ndarray, p1: np.ndarray) -> "_Arc":
        """The arc from p0 through via to p1 (circumcircle of the triangle)."""
        a, b = via - p0, p1 - p0
        axb = np.cross(a, b)
        centre = p0 + (np.cross(axb, a) * (b @ b) + np.cross(b, axb) * (a @ a)) / (2.0 * (axb @ axb))
        radius = float(np.linalg.norm(p0 - centre))
        n = axb / np.linalg.norm(axb)
        u = (p0 - centre) / radius
        v = np.cross(n, u)
        w = p1 - centre
        sweep = float(np.arctan2(w @ v, w @ u)) % TWO_PI
        return cls(centre, radius, u, v, n, sweep)

    @property
    def length(self) -> float:
        return self.radius * self.sweep_rad

    def at(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        th = s / self.radius
        c, sn = np.cos(th)[:, None], np.sin(th)[:, None]
        return (self.centre + self.radius * (c * self.u + sn * self.v),
                -sn * self.u + c * self.v)

    def distance(self, p: np.ndarray) -> np.ndarray:
        r = p - self.centre
        h = r @ self.n
        x, y = r @ self.u, r @ self.v
        angle = np.arctan2(y, x) % TWO_PI
        on_arc = angle <= self.sweep_rad
        radial = np.sqrt(h * h + (np.hypot(x, y) - self.radius) ** 2)
        ends = self.at(np.array([0.0, self.length]))[0]
        to_end = np.minimum(np.linalg.norm(p - ends[0], axis=1), np.linalg.norm(p - ends[1], axis=1))
        return np.where(on_arc, radial, to_end)


class SeamPath:
    """Lines and arcs from `start`; see the module docstring. Units: m."""

    def __init__(self, start: object, segments: list[tuple[str, object, object | None]]) -> None:
        """`segments`: (kind, to, via) with kind "line" (via None) or "arc"."""
        p = np.asarray(start, dtype=float)
        self.start = p.copy()
        self.pieces: list[_Line | _Arc] = []
        for kind, to, via in segments:
            q = np.asarray(to, dtype=float)
            if kind == "line":
                self.pieces.append(_Line(p, q))
            else:
                self.pieces.append(_Arc.through(p, np.asarray(via, dtype=float), q))
            p = q
        self.end = p.copy()
        lengths = np.array([pc.length for pc in self.pieces])
        self.bounds = np.concatenate([[0.0], np.cumsum(lengths)])

    @property
    def length(self) -> float:
        """Total arc length, m."""
        return float(self.bounds[-1])

    def at(self, s: object) -> tuple[np.ndarray, np.ndarray]:
        """Points (m, 3) and unit tangents (m, 3) at arc lengths s (clamped to [0, length])."""
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.length)
        idx = np.clip(np.searchsorted(self.bounds, s, side="right") - 1, 0, len(self.pieces) - 1)
        pts, tan = np.empty((s.size, 3)), np.empty((s.size, 3))
        for k, piece in enumerate(self.pieces):
            sel = idx == k
            if sel.any():
                pts[sel], tan[sel] = piece.at(s[sel] - self.bounds[k])
        return pts, tan

    def deviation(self, points: object) -> np.ndarray:
        """Distance (m) of each point (m, 3) to the nearest point of the path."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        return np.min([piece.distance(p) for piece in self.pieces], axis=0)

    def samples(self, step_m: float) -> np.ndarray:
        """Points along the path at most `step_m` apart, both ends included."""
        n = max(1, int(np.ceil(self.length / step_m)))
        return self.at(np.linspace(0.0, self.length, n + 1))[0]
