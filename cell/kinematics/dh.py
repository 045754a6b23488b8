"""Serial chains in standard Denavit-Hartenberg form: forward kinematics and the Jacobian.

A_i = Rz(theta_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i)  (lecture notes, "Denavit-Hartenberg
parameters"); for a revolute joint the variable is theta_i, for a prismatic one d_i.
world_T_tool = base @ A_1 ... A_n @ tool (notes, procedure step 10: T_e^b = T_0^b T_n^0 T_e^n).

fk and jacobian run in the robot controller at the path-update rate (250 Hz default), so the
constants of the table are stored as arrays once and each call fills a preallocated stack of
link transforms (a DHRobot is therefore not safe to share between threads). The dynamics
(rne, inertia, gravload, coriolis_centrifugal) are in newton_euler, called from the methods here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from cell.kinematics.payload import Payload

# Default threshold of `is_singular` on `singularity_measure` (dimensionless smallest singular
# value of the length-scaled Jacobian): 1e-3 means a Cartesian speed of 1 length-scale per second
# would need up to 1000 rad/s at some joint.
SINGULAR_THRESHOLD = 1e-3


Vector3 = tuple[float, float, float]
Matrix3 = tuple[Vector3, Vector3, Vector3]
_ZERO3: Vector3 = (0.0, 0.0, 0.0)
_ZERO33: Matrix3 = (_ZERO3, _ZERO3, _ZERO3)


@dataclass(frozen=True)
class DHLink:
    """One standard DH link: d (m), a (m), alpha (rad), offset (rad) added to theta.

    Revolute: theta = q + offset, d fixed. Prismatic: d_total = d + q, theta = offset fixed.
    Dynamic parameters (standard DH, the link that joint i moves, expressed in DH frame i):
    m the mass (kg), r the centre of mass (m, in frame i), I the 3x3 inertia about the centre
    of mass (kg m^2, axes of frame i). The defaults are a massless link. r and I are stored as
    tuples so the link stays hashable; `r_vec` and `I_mat` give them as arrays.
    """

    d: float
    a: float
    alpha: float
    offset: float = 0.0
    prismatic: bool = False
    m: float = 0.0
    r: Vector3 = _ZERO3
    I: Matrix3 = _ZERO33  # noqa: E741 (the inertia tensor's usual name; part of the public API)

    def __post_init__(self) -> None:
        m = float(self.m)
        r = np.asarray(self.r, dtype=float)
        inertia = np.asarray(self.I, dtype=float)
        if not np.isfinite(m) or m < 0.0:
            raise ValueError(f"DHLink.m: expected a mass >= 0 kg, got {self.m!r}")
        if r.shape != (3,) or not np.all(np.isfinite(r)):
            raise ValueError(f"DHLink.r: expected a finite 3-vector (m), got {self.r!r}")
        if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
            raise ValueError(f"DHLink.I: expected a finite 3x3 matrix (kg m^2), got {self.I!r}")
        if not np.allclose(inertia, inertia.T, rtol=0.0, atol=1e-12 * max(1.0, np.abs(inertia).max())):
            raise ValueError(f"DHLink.I: the inertia tensor must be symmetric, got {inertia.tolist()}")
        object.__setattr__(self, "m", m)
        object.__setattr__(self, "r", tuple(float(v) for v in r))
        object.__setattr__(self, "I", tuple(tuple(float(v) for v in row) for row in inertia))

    @property
    def r_vec(self) -> NDArray[np.float64]:
        """Centre of mass (3,) in DH frame i, m."""
        return np.array(self.r)

    @property
    def I_mat(self) -> NDArray[np.float64]:  # noqa: N802 (I is the inertia tensor)
        """Inertia (3, 3) about the centre of mass, axes of DH frame i, kg m^2."""
        return np.array(self.I)

    @property
    def has_mass(self) -> bool:
        """True when the link carries mass or rotational inertia."""
        return self.m > 0.0 or any(v != 0.0 for row in self.I for v in row)

    def transform(self, q: float) -> NDArray[np.float64]:
        """A_i(q) = Rz(theta) Tz(d) Tx(a) Rx(alpha) as a (4, 4) array (the notes' A_i^{i-1})."""
        if self.prismatic:
            theta, d = self.offset, self.d + q
        else:
            theta, d = q + self.offset, self.d
        ct, st = np.cos(theta), np.sin(theta)
        ca, sa = np.cos(self.alpha), np.sin(self.alpha)
        return np.array(
            [
                [ct, -st * ca, st * sa, self.a * ct],
                [st, ct * ca, -ct * sa, self.a * st],
                [0.0, sa, ca, d],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )


class DHRobot:
    """A serial chain of DH links with a base (world_T_frame0) and a tool (frame_n_T_tool).

    q is in rad for revolute joints and m for prismatic ones; qlim is an (n, 2) array of
    [lower, upper] or None (no limits).
    """

    def __init__(
        self,
        links: Sequence[DHLink],
        base: ArrayLike = np.eye(4),
        tool: ArrayLike = np.eye(4),
        qlim: ArrayLike | None = None,
        name: str = "robot",
    ) -> None:
        self.links: tuple[DHLink, ...] = tuple(links)
        if not self.links:
            raise ValueError("DHRobot needs at least one link")
        self.n: int = len(self.links)
        self.base: NDArray[np.float64] = np.array(base, dtype=float)
        self.tool: NDArray[np.float64] = np.array(tool, dtype=float)
        if self.base.shape != (4, 4) or self.tool.shape != (4, 4):
            raise ValueError(f"base and tool must be (4, 4), got {self.base.shape}, {self.tool.shape}")
        self.qlim: NDArray[np.float64] | None = None
        if qlim is not None:
            lim = np.array(qlim, dtype=float)
            if lim.shape != (self.n, 2) or np.any(lim[:, 0] > lim[:, 1]):
                raise ValueError(f"qlim must be ({self.n}, 2) with lower <= upper, got {lim.tolist()}")
            self.qlim = lim
        self.name = name
        self._prismatic = np.array([lk.prismatic for lk in self.links])
        self._revolute_f = (~self._prismatic).astype(float)
        self._prismatic_f = self._prismatic.astype(float)
        self._any_prismatic = bool(self._prismatic.any())
        # theta = offset + q (revolute) or offset (prismatic); d = d + q (prismatic) or d.
        self._theta0 = np.array([lk.offset for lk in self.links])
        self._d0 = np.array([lk.d for lk in self.links])
        self._a = np.array([lk.a for lk in self.links])
        alpha = np.array([lk.alpha for lk in self.links])
        self._ca, self._sa = np.cos(alpha), np.sin(alpha)
        # Stack of link transforms; rows 2 and 3 hold constants except A[2, 3] = d.
        self._A = np.zeros((self.n, 4, 4))
        self._A[:, 2, 1] = self._sa
        self._A[:, 2, 2] = self._ca
        self._A[:, 3, 3] = 1.0
        # Rows 0-1 of A_i = cos(theta) P_i + sin(theta) Q_i with K0 = [1, 0, 0, a], K1 = [0, -ca, sa, 0]:
        # row 0 = ct K0 + st K1, row 1 = st K0 - ct K1.
        k0 = np.zeros((self.n, 4))
        k0[:, 0] = 1.0
        k0[:, 3] = self._a
        k1 = np.zeros((self.n, 4))
        k1[:, 1] = -self._ca
        k1[:, 2] = self._sa
        self._P = np.stack([k0, -k1], axis=1)
        self._Q = np.stack([k1, k0], axis=1)
        self._length_scale = self._characteristic_length()

    def axis_reach_bound_m(self, offsets: ArrayLike) -> NDArray[np.float64]:
        """Per joint i, an upper bound R_i on how far any of the points `offsets` (k, 3) given in
        frame n (e.g. the flange origin and the TCPs) moves per unit of joint i, any configuration.

        A revolute axis i is z of frame i-1 through that frame's origin; links i..n and the
        offset lead from there to the point, each link displacing by sqrt(a^2 + d^2) <= |a| + |d|
        (a prismatic link by at most |a| + max |d + q| over its joint limits), so
        R_i = sum_{j >= i} (|a_j| + |d_j|) + max |offset|, m per rad. A prismatic joint moves every
        point by its own travel: R_i = 1, m per m. A point then moves at most sum_i |dq_i| R_i
        when the joints move by dq. A prismatic joint without limits has no bound: ValueError.
        """
        pts = np.asarray(offsets, dtype=float).reshape(-1, 3)
        tool = float(np.max(np.linalg.norm(pts, axis=1))) if len(pts) else 0.0
        lengths = np.empty(self.n)
        for i, lk in enumerate(self.links):
            if not lk.prismatic:
                lengths[i] = abs(lk.a) + abs(lk.d)
                continue
            if self.qlim is None or not np.all(np.isfinite(self.qlim[i])):
                raise ValueError(f"{self.name}: prismatic joint {i + 1} has no limits, so no "
                                 "reach bound")
            lengths[i] = abs(lk.a) + float(np.max(np.abs(lk.d + self.qlim[i])))
        R = np.cumsum(lengths[::-1])[::-1] + tool
        R[self._prismatic] = 1.0
        return R

    # ----------------------------------------------------------------------------- copies
    def with_tool(self, tool: ArrayLike) -> DHRobot:
        """A copy with another tool transform (frame_n_T_tool)."""
        return DHRobot(self.links, self.base, tool, self.qlim, self.name)

    def with_base(self, base: ArrayLike) -> DHRobot:
        """A copy with another base transform (world_T_frame0)."""
        return DHRobot(self.links, base, self.tool, self.qlim, self.name)

    def with_qlim(self, qlim: ArrayLike | None) -> DHRobot:
        """A copy with other joint limits ((n, 2) or None)."""
        return DHRobot(self.links, self.base, self.tool, qlim, self.name)

    def __repr__(self) -> str:
        kinds = "".join("P" if p else "R" for p in self._prismatic)
        return f"DHRobot(name={self.name!r}, n={self.n}, joints={kinds})"

    # ----------------------------------------------------------------------------- kinematics
    def _fill_links(self, q: ArrayLike) -> NDArray[np.float64]:
        q = np.asarray(q, dtype=float)
        if q.shape != (self.n,):
            raise ValueError(f"{self.name}: q must have shape ({self.n},), got {q.shape}")
        theta = self._theta0 + self._revolute_f * q
        A = self._A
        A[:, :2, :] = np.cos(theta)[:, None, None] * self._P + np.sin(theta)[:, None, None] * self._Q
        A[:, 2, 3] = self._d0 + self._prismatic_f * q
        return A

    def link_transforms(self, q: ArrayLike) -> NDArray[np.float64]:
        """(n, 4, 4) stack of A_i(q_i), i = 1..n (a copy)."""
        return self._fill_links(q).copy()

    def fk(self, q: ArrayLike) -> NDArray[np.float64]:
        """world_T_tool = base @ A_1 ... A_n @ tool, (4, 4)."""
        A = self._fill_links(q)
        T = self.base @ A[0]
        for i in range(1, self.n):
            T = T @ A[i]
        return T @ self.tool

    def fk_all(self, q: ArrayLike) -> NDArray[np.float64]:
        """(n+1, 4, 4) world_T_frame_i for i = 0..n; frame 0 is the base, the tool is NOT applied.

        Frame n is the last DH frame (for arm6 the flange); world_T_tool = fk_all(q)[-1] @ tool.
        """
        A = self._fill_links(q)
        frames = np.empty((self.n + 1, 4, 4))
        frames[0] = self.base
        for i in range(self.n):
            np.matmul(frames[i], A[i], out=frames[i + 1])
        return frames

    def _links_many(self, qs: ArrayLike) -> NDArray[np.float64]:
        qs = np.asarray(qs, dtype=float)
        if qs.ndim != 2 or qs.shape[1] != self.n:
            raise ValueError(f"{self.name}: qs must have shape (m, {self.n}), got {qs.shape}")
        theta = self._theta0 + self._revolute_f * qs  # (m, n)
        A = np.broadcast_to(self._A, (qs.shape[0], self.n, 4, 4)).copy()
        A[:, :, :2, :] = np.cos(theta)[..., None, None] * self._P + np.sin(theta)[..., None, None] * self._Q
        A[:, :, 2, 3] = self._d0 + self._prismatic_f * qs
        return A

    def fk_many(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(m, 4, 4) world_T_tool for each row of qs (m, n), vectorised over the rows.

        For traces of sampled trajectories (TCP paths, recordings) instead of m calls of fk.
        """
        A = self._links_many(qs)
        T = np.broadcast_to(self.base, (A.shape[0], 4, 4)).copy()
        for i in range(self.n):
            T = T @ A[:, i]
        return T @ self.tool

    def fk_all_many(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(m, n+1, 4, 4) world_T_frame_i, i = 0..n, for each row of qs (m, n) (no tool)."""
        A = self._links_many(qs)
        frames = np.empty((A.shape[0], self.n + 1, 4, 4))
        frames[:, 0] = self.base
        for i in range(self.n):
            np.matmul(frames[:, i], A[:, i], out=frames[:, i + 1])
        return frames

    def fk_jacobian(self, q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(world_T_tool, J) from one pass over the chain; see `jacobian`."""
        frames = self.fk_all(q)
        T = frames[-1] @ self.tool
        z = frames[:-1, :3, 2]
        o = frames[:-1, :3, 3]
        r = (T[:3, 3] - o).T
        zt = z.T
        J = np.empty((6, self.n))
        # Revolute: [z x (p - o); z]; prismatic: [z; 0] (Siciliano et al., Robotics, eq. 3.30).
        J[0] = zt[1] * r[2] - zt[2] * r[1]
        J[1] = zt[2] * r[0] - zt[0] * r[2]
        J[2] = zt[0] * r[1] - zt[1] * r[0]
        J[3:] = zt
        if self._any_prismatic:
            J[:3, self._prismatic] = zt[:, self._prismatic]
            J[3:, self._prismatic] = 0.0
        return T, J

    def fk_jacobian_many(self, qs: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(world_T_tool (m, 4, 4), J (m, 6, n)) for each row of qs (m, n): `fk_jacobian`
        vectorised over the rows, with the same products (for path points and samples)."""
        frames = self.fk_all_many(qs)
        T = frames[:, -1] @ self.tool
        z = frames[:, :-1, :3, 2]                       # (m, n, 3)
        r = T[:, None, :3, 3] - frames[:, :-1, :3, 3]
        J = np.empty((frames.shape[0], 6, self.n))
        J[:, 0] = z[..., 1] * r[..., 2] - z[..., 2] * r[..., 1]
        J[:, 1] = z[..., 2] * r[..., 0] - z[..., 0] * r[..., 2]
        J[:, 2] = z[..., 0] * r[..., 1] - z[..., 1] * r[..., 0]
        J[:, 3:] = np.swapaxes(z, 1, 2)
        if self._any_prismatic:
            J[:, :3, self._prismatic] = J[:, 3:, self._prismatic]
            J[:, 3:, self._prismatic] = 0.0
        return T, J

    def jacobian(self, q: ArrayLike) -> NDArray[np.float64]:
        """Geometric Jacobian (6, n) in the world frame at the tool point, rows [v; w].

        [v; w] = J(q) qdot, v the linear velocity (m/s) of the tool origin, w the angular
        velocity (rad/s), both expressed in the world frame.
        """
        return self.fk_jacobian(q)[1]

    # ----------------------------------------------------------------------------- limits
    def within_limits(self, q: ArrayLike, tol: float = 0.0) -> bool:
        """True when lower - tol <= q <= upper + tol for every joint (always true without qlim)."""
        if self.qlim is None:
            return True
        q = np.asarray(q, dtype=float)
        return bool(np.all(q >= self.qlim[:, 0] - tol) and np.all(q <= self.qlim[:, 1] + tol))

    def clip_to_limits(self, q: ArrayLike) -> NDArray[np.float64]:
        """q clamped into qlim (a copy; unchanged without qlim)."""
        q = np.array(q, dtype=float)
        if self.qlim is None:
            return q
        return np.clip(q, self.qlim[:, 0], self.qlim[:, 1])

    # ----------------------------------------------------------------------------- singularity
    def _characteristic_length(self) -> float:
        """Length (m) that makes linear and angular Jacobian rows comparable: sum of link lengths."""
        length = sum(float(np.hypot(lk.a, lk.d)) for lk in self.links if not lk.prismatic)
        length += sum(abs(lk.a) for lk in self.links if lk.prismatic)
        if self.qlim is not None:
            length += float(np.sum(np.abs(self.qlim[self._prismatic]).max(axis=1, initial=0.0)))
        length += float(np.linalg.norm(self.tool[:3, 3]))
        return length if length > 0.0 else 1.0

    @property
    def length_scale(self) -> float:
        """Characteristic length (m) used by `singularity_measure`."""
        return self._length_scale

    def manipulability(self, q: ArrayLike, axes: Sequence[int] | None = None) -> float:
        """Yoshikawa's measure w = sqrt(det(J J^T)) of the rows `axes` of J (default all 6).

        Computed as the product of the singular values of J[axes], which equals sqrt(det(J J^T))
        when len(axes) <= n (and sqrt(det(J^T J)) otherwise). For a 2-link planar arm with
        axes=(0, 1): w = |L1 L2 sin(theta2)|.
        """
        J = self.jacobian(q)
        if axes is not None:
            J = J[list(axes)]
        return float(np.prod(np.linalg.svd(J, compute_uv=False)))

    def singularity_measure(self, q: ArrayLike) -> float:
        """Distance to a singularity: smallest singular value of diag(1/L, 1/L, 1/L, 1, 1, 1) J.

        L = `length_scale` (m) makes it dimensionless; 1/measure bounds the joint speed (rad/s)
        needed per unit of scaled Cartesian speed (L/s or rad/s), so straight-line motion refuses
        a path point where it falls below a threshold. Only min(6, n) singular values count.
        """
        J = self.jacobian(q)
        J[:3] /= self._length_scale
        return float(np.linalg.svd(J, compute_uv=False)[-1])

    def is_singular(self, q: ArrayLike, threshold: float = SINGULAR_THRESHOLD) -> bool:
        """True when `singularity_measure(q)` < threshold (default SINGULAR_THRESHOLD)."""
        return self.singularity_measure(q) < threshold

    # ----------------------------------------------------------------------------- dynamics
    def rne(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        gravity: ArrayLike = (0.0, 0.0, -9.81),
        payload: Payload | None = None,
    ) -> NDArray[np.float64]:
        """Joint torques (N m; N for prismatic joints), (n,), by recursive Newton-Euler.

        tau = D(q) qdd + h(q, qd) + c(q) for the links' m, r, I; gravity is the gravitational
        acceleration (m/s^2) in the base frame (the frame `base` is given in); payload is a
        rigid body at the tool. Rows of (m, n) arrays give (m, n) torques; see newton_euler.
        """
        from cell.kinematics.newton_euler import rne

        return rne(self, q, qd, qdd, gravity, payload)

    def inertia(self, q: ArrayLike, payload: Payload | None = None) -> NDArray[np.float64]:
        """Joint-space mass matrix D(q), (n, n), kg m^2 (kg for prismatic rows and columns)."""
        from cell.kinematics.newton_euler import inertia

        return inertia(self, q, payload)

    def gravload(
        self, q: ArrayLike, gravity: ArrayLike = (0.0, 0.0, -9.81), payload: Payload | None = None
    ) -> NDArray[np.float64]:
        """Gravity torques c(q), (n,): what holds the arm still at q."""
        zero = np.zeros(self.n)
        return self.rne(q, zero, zero, gravity, payload)

    def coriolis_centrifugal(
        self, q: ArrayLike, qd: ArrayLike, payload: Payload | None = None
    ) -> NDArray[np.float64]:
        """Coriolis and centrifugal torques h(q, qd), (n,) (no gravity, no acceleration)."""
        return self.rne(q, qd, np.zeros(self.n), (0.0, 0.0, 0.0), payload)

    # ----------------------------------------------------------------------------- inverse
    def ik(self, T: ArrayLike, q_near: ArrayLike | None = None) -> list[NDArray[np.float64]]:
        """Every closed-form solution for world_T_tool = T: Pieper's case for six revolute joints
        (ik_pieper), kinematic decoupling with prismatic joints (ik_decoupled)."""
        from cell.kinematics.ik_decoupled import ik_closed_form

        return ik_closed_form(self, T, q_near)

    def ik_numeric(
        self,
        T: ArrayLike,
        q0: ArrayLike,
        mask: ArrayLike | None = None,
        tol: float = 1e-10,
        max_iter: int = 200,
    ) -> NDArray[np.float64]:
        """Damped least squares IK from q0; see ik_numeric.ik_numeric."""
        from cell.kinematics.ik_numeric import ik_numeric

        return ik_numeric(self, T, q0, mask=mask, tol=tol, max_iter=max_iter)
