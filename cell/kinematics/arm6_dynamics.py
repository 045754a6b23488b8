"""arm6's link dynamics (mass, centre of mass, inertia) in DH frames, read from models/arm6/arm6.xml.

dh.toml holds arm6's kinematics and limits and no masses; the one source of the masses is each
body's `<inertial>` in arm6.xml. Body link<i> there is DH frame i-1 turned by the joint
(Rz(q_i)), and DH frame i sits in it at A_i(0) = Rz(offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), so an
inertial (pos p, rotation R_b, principal moments diag) converts to DH frame i as
    r_i = A_i(0)^-1 p,   I_i = R_0^T (R_b diag R_b^T) R_0     (R_0 the rotation of A_i(0)).
Read with the XML parser (no MuJoCo import); tests compare rne on the result with mj_inverse on
arm6.xml itself.
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import ModelError
from cell.kinematics.arm6 import DH_TOML, arm6_robot
from cell.kinematics.dh import DHLink, DHRobot
from cell.kinematics.transforms import inv_transform

ARM6_XML: Path = DH_TOML.parent / "arm6.xml"


def _floats(text: str | None, count: int, where: str) -> NDArray[np.float64]:
    try:
        values = np.array([float(v) for v in (text or "").split()])
    except ValueError as exc:
        raise ModelError(f"{where}: expected {count} numbers, got {text!r}") from exc
    if values.shape != (count,):
        raise ModelError(f"{where}: expected {count} numbers, got {text!r}")
    return values


def _quat_to_matrix(wxyz: NDArray[np.float64]) -> NDArray[np.float64]:
    w, x, y, z = wxyz / np.linalg.norm(wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _inertial(body: ET.Element, where: str) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
    """(mass kg, centre of mass (3,), inertia about it (3, 3)) in the body frame."""
    el = body.find("inertial")
    if el is None:
        raise ModelError(f"{where}: no <inertial> (arm6.xml gives every link an explicit inertial)")
    unknown = sorted(set(el.attrib) - {"pos", "quat", "mass", "diaginertia", "fullinertia"})
    if unknown:
        raise ModelError(
            f"{where}: <inertial> attributes {unknown} not read; "
            "use pos, quat, mass, diaginertia or fullinertia"
        )
    mass = float(_floats(el.get("mass"), 1, f"{where}.mass")[0])
    pos = _floats(el.get("pos"), 3, f"{where}.pos")
    if "fullinertia" in el.attrib:
        xx, yy, zz, xy, xz, yz = _floats(el.get("fullinertia"), 6, f"{where}.fullinertia")
        inertia = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    else:
        inertia = np.diag(_floats(el.get("diaginertia"), 3, f"{where}.diaginertia"))
    if "quat" in el.attrib:
        R = _quat_to_matrix(_floats(el.get("quat"), 4, f"{where}.quat"))
        inertia = R @ inertia @ R.T
    return mass, pos, inertia


@lru_cache(maxsize=4)
def arm6_link_dynamics(xml_path: Path | str | None = None) -> tuple[DHLink, ...]:
    """arm6's six DH links (dh.toml) with m, r, I from the inertials of link1..link6 in arm6.xml."""
    path = Path(xml_path) if xml_path is not None else ARM6_XML
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ModelError(f"{path}: cannot read the arm6 model: {exc}") from exc
    kinematic = arm6_robot()
    A0 = kinematic.link_transforms(np.zeros(kinematic.n))
    links = []
    for i, link in enumerate(kinematic.links):
        name = f"link{i + 1}"
        body = root.find(f".//body[@name='{name}']")
        if body is None:
            raise ModelError(f"{path}: body {name!r} not found")
        mass, pos, inertia = _inertial(body, f"{path}: body {name}")
        frame_i_T_body = inv_transform(A0[i])
        R = frame_i_T_body[:3, :3]
        r = R @ pos + frame_i_T_body[:3, 3]
        links.append(dataclasses.replace(link, m=mass, r=tuple(r), I=R @ inertia @ R.T))
    return tuple(links)


def arm6_dynamic_robot(base: ArrayLike = np.eye(4), tool: ArrayLike = np.eye(4)) -> DHRobot:
    """arm6_robot(base, tool) whose links carry arm6.xml's masses and inertias (DH frames)."""
    kinematic = arm6_robot(base=base, tool=tool)
    return DHRobot(arm6_link_dynamics(), kinematic.base, kinematic.tool, kinematic.qlim, kinematic.name)
