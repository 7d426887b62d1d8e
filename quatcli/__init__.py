"""quatcli: convert, compose, interpolate and apply 3D rotations.

The Python API is the core the command line uses, vectorised over arrays of
shape (N, ...). Quaternions are (w, x, y, z), Hamilton, active rotations;
angles in degrees unless ``degrees=False``; see each module's notes.

>>> import numpy as np, quatcli
>>> q = quatcli.quat_from_axis_angle([0, 0, 1], 90)
>>> np.allclose(quatcli.rotate_points(q, [1, 0, 0]), [0, 1, 0])
True
"""

from __future__ import annotations

import sys


def _quiet_interrupt(kind, value, traceback, _previous=sys.excepthook) -> None:
    """A Ctrl-C before quatcli.launcher's handler exists: a new line and
    status 130 (Python's own for an unhandled KeyboardInterrupt), no traceback."""
    if issubclass(kind, KeyboardInterrupt):
        try:
            sys.stderr.write("\n")
        except (OSError, ValueError, AttributeError):
            pass
        return
    _previous(kind, value, traceback)


# Only for the console script (its argv[0] is the quatcli command): a program
# that imports quatcli as a library keeps its own traceback for Ctrl-C.
if sys.argv[:1] and sys.argv[0].replace("\\", "/").rsplit("/", 1)[-1] in ("quatcli", "quatcli.exe"):
    sys.excepthook = _quiet_interrupt

# Nothing else imported here (not even typing, 4 ms): the console script imports
# this package before quatcli.launcher's Ctrl-C handler exists, and a Ctrl-C
# in that window would print a traceback. Type checkers read the constant
# as typing.TYPE_CHECKING (the typing spec's ``TYPE_CHECKING = False`` form).
TYPE_CHECKING = False

__version__ = "0.1.0"

#: Where each public name lives. They are imported on first use (PEP 562),
#: so the console script starts without numpy and a Ctrl-C while numpy
#: loads is caught by quatcli.launcher's handler, not printed as a traceback.
_EXPORTS = {
    "reduce": "groups",
    "rotation_group": "groups",
    "davenport_from_quat": "davenport",
    "quat_from_davenport": "davenport",
    "mrp_from_quat": "axisangle",
    "quat_from_mrp": "axisangle",
    "InvalidRotationError": "quaternion",
    "angle": "quaternion",
    "canonical": "quaternion",
    "check_quat": "quaternion",
    "conjugate": "quaternion",
    "continuous": "quaternion",
    "distance": "quaternion",
    "from_scalar_last": "quaternion",
    "identity": "quaternion",
    "inverse": "quaternion",
    "multiply": "quaternion",
    "normalize": "quaternion",
    "to_scalar_last": "quaternion",
    "Keyframes": "keyframes",
    "interpolate_keyframes": "keyframes",
    "resample": "keyframes",
    "SEQUENCES": "euler",
    "euler_from_quat": "euler",
    "gimbal_margin": "euler",
    "quat_from_euler": "euler",
    "align": "measures",
    "cumulative": "measures",
    "delta": "measures",
    "mean": "measures",
    "random": "measures",
    "spread": "measures",
    "ambiguous": "interpolate",
    "nlerp": "interpolate",
    "opposite": "interpolate",
    "slerp": "interpolate",
    "axis_angle_from_quat": "axisangle",
    "quat_from_axis_angle": "axisangle",
    "quat_from_rotvec": "axisangle",
    "rotvec_from_quat": "axisangle",
    "check_matrix": "matrix",
    "euler_from_matrix": "matrix",
    "matrix_defects": "matrix",
    "matrix_from_euler": "matrix",
    "matrix_from_quat": "matrix",
    "nearest_rotation": "matrix",
    "quat_from_matrix": "matrix",
    "rotate_points": "matrix",
    "compose_poses": "poses",
    "cumulative_poses": "poses",
    "delta_poses": "poses",
    "inverse_pose": "poses",
}

if TYPE_CHECKING:  # what a type checker and an IDE see, eagerly
    from .core import frames as frames  # re-exported: quatcli.frames
    from .core.axisangle import (
        axis_angle_from_quat, mrp_from_quat, quat_from_axis_angle, quat_from_mrp, quat_from_rotvec, rotvec_from_quat,
    )
    from .core.davenport import davenport_from_quat, quat_from_davenport
    from .core.euler import euler_from_quat, gimbal_margin, quat_from_euler, SEQUENCES
    from .core.groups import reduce, rotation_group
    from .core.interpolate import ambiguous, nlerp, opposite, slerp
    from .core.keyframes import interpolate_keyframes, Keyframes, resample
    from .core.matrix import (
        check_matrix, euler_from_matrix, matrix_defects, matrix_from_euler, matrix_from_quat, nearest_rotation,
        quat_from_matrix, rotate_points,
    )
    from .core.measures import align, cumulative, delta, mean, random, spread
    from .core.poses import compose_poses, cumulative_poses, delta_poses, inverse_pose
    from .core.quaternion import (
        angle, canonical, check_quat, conjugate, continuous, distance, from_scalar_last, identity,
        InvalidRotationError, inverse, multiply, normalize, to_scalar_last,
    )

__all__ = [
    "align",
    "ambiguous",
    "angle",
    "axis_angle_from_quat",
    "canonical",
    "check_matrix",
    "check_quat",
    "compose_poses",
    "conjugate",
    "continuous",
    "cumulative",
    "cumulative_poses",
    "davenport_from_quat",
    "delta",
    "delta_poses",
    "distance",
    "euler_from_matrix",
    "euler_from_quat",
    "from_scalar_last",
    "gimbal_margin",
    "identity",
    "interpolate_keyframes",
    "InvalidRotationError",
    "inverse",
    "inverse_pose",
    "Keyframes",
    "matrix_defects",
    "matrix_from_euler",
    "matrix_from_quat",
    "mean",
    "mrp_from_quat",
    "multiply",
    "nearest_rotation",
    "nlerp",
    "normalize",
    "opposite",
    "quat_from_axis_angle",
    "quat_from_davenport",
    "quat_from_euler",
    "quat_from_matrix",
    "quat_from_mrp",
    "quat_from_rotvec",
    "random",
    "reduce",
    "resample",
    "rotate_points",
    "rotation_group",
    "rotvec_from_quat",
    "SEQUENCES",
    "slerp",
    "spread",
    "to_scalar_last",
]



def __getattr__(name: str):
    import importlib

    if name == "frames":  # presets and axes: quatcli.frames.PRESETS, FrameChange
        value = importlib.import_module(".core.frames", __name__)
    elif name in _EXPORTS:
        value = getattr(importlib.import_module(f".core.{_EXPORTS[name]}", __name__), name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # once: later lookups are plain attribute reads
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__, "frames"})
