"""URDF joint origins as poses (SPEC §18): ``--in-format urdf robot.urdf``
gives one row a joint, ``joint,type,parent,child,tx,ty,tz,qw,qx,qy,qz``:
the joint's ``<origin xyz rpy>``, the child link's frame in the parent's.
URDF's rpy are radians about the parent's fixed axes, roll about x first,
then pitch about y, then yaw about z: R = Rz(yaw)·Ry(pitch)·Rx(roll), as
urdfdom and tf2's ``Quaternion::setRPY`` read them (extrinsic xyz). A
missing origin, xyz or rpy is zero (the URDF spec's default).

A xacro file (``xmlns:xacro``, ``<xacro:…>``, ``${…}``) is not URDF: it is
refused with the command that expands it.
"""

from __future__ import annotations

import csv
import io
import re
import xml.etree.ElementTree as ET

import numpy as np

from ..lines import BYTES_KEPT
from ..rows import Peeked
from . import Format, register

NAMES = ("joint", "type", "parent", "child", "tx", "ty", "tz", "qw", "qx", "qy", "qz")
_ROBOT = re.compile(rb"^\s*(<\?xml[^>]*>\s*)?(<!--.*?-->\s*)*<robot[\s>]", re.DOTALL)


def looks_like_urdf(head: bytes) -> bool:
    """An XML document whose root element is ``<robot>``."""
    return bool(_ROBOT.match(head.lstrip(b"\xef\xbb\xbf")))


def _triple(text: str | None, what: str, joint: str) -> list[float]:
    if text is None:
        return [0.0, 0.0, 0.0]
    parts = text.split()
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != 3 or not np.isfinite(values).all():
        raise ValueError(f"URDF: joint {joint!r}: origin {what} must be three numbers, found {text!r}")
    return values


def joint_rows(data: bytes) -> list[list[str]]:
    """The robot's joints as rows of NAMES, in the file's order."""
    from ...core.euler import quat_from_euler

    if re.search(rb"xmlns:xacro|<xacro:|\$\{", data):
        raise ValueError("URDF: this is a xacro file, not URDF: expand it first (ros2 run xacro xacro FILE > "
                         "robot.urdf, or xacro FILE > robot.urdf)")
    try:
        root = ET.fromstring(data)
    except ET.ParseError as exc:
        raise ValueError(f"URDF: not XML: {exc}") from None
    if root.tag != "robot":
        raise ValueError(f"URDF: the root element must be <robot>, found <{root.tag}>")
    rows, rpys = [], []
    for k, joint in enumerate(root.findall("joint")):
        name = joint.get("name", str(k))
        links = []
        for side in ("parent", "child"):
            link = joint.find(side)
            if link is None or link.get("link") is None:
                raise ValueError(f"URDF: joint {name!r} names no {side} link (<{side} link=\"…\"/>)")
            links.append(link.get("link"))
        origin = joint.find("origin")
        xyz = _triple(None if origin is None else origin.get("xyz"), "xyz", name)
        rpys.append(_triple(None if origin is None else origin.get("rpy"), "rpy", name))
        rows.append([name, joint.get("type", ""), *links, *(repr(v) for v in xyz)])
    if not rows:
        raise ValueError("URDF: the robot has no <joint> elements")
    q = quat_from_euler(np.array(rpys), seq="xyz", degrees=False)  # extrinsic x, y, z: Rz·Ry·Rx
    return [row + [repr(float(v)) for v in qr] for row, qr in zip(rows, q)]


def as_rows(stream) -> Peeked:
    """The URDF's joints as delimited rows with a header, for the row reader."""
    rows = joint_rows(stream.read())
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(NAMES)
    writer.writerows(rows)
    return Peeked(io.BytesIO(b""), out.getvalue().encode("utf-8", BYTES_KEPT))


register(Format("urdf", looks_like_urdf, rewrite=as_rows))
