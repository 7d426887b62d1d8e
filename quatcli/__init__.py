"""quatcli: convert, compose, interpolate and apply 3D rotations.

The Python API is the core the command line uses, vectorised over arrays of
shape (N, ...). Quaternions are (w, x, y, z), Hamilton, active rotations;
angles in degrees unless ``degrees=False``; see each module's notes.

>>> import numpy as np, quatcli
>>> q = quatcli.quat_from_axis_angle([0, 0, 1], 90)
>>> np.allclose(quatcli.rotate_points(q, [1, 0, 0]), [0, 1, 0])
True
"""

__version__ = "0.1.0"

from .core.axisangle import axis_angle_from_quat, quat_from_axis_angle, quat_from_rotvec, rotvec_from_quat
from .core.euler import SEQUENCES, euler_from_quat, gimbal_margin, quat_from_euler
from .core.interpolate import ambiguous, nlerp, opposite, slerp
from .core.keyframes import Keyframes, interpolate_keyframes, resample
from .core import frames  # noqa: E402  presets and axes: quatcli.frames.PRESETS, FrameChange
from .core.measures import align, cumulative, delta, mean, random, spread
from .core.poses import compose_poses, cumulative_poses, delta_poses, inverse_pose
from .core.matrix import (
    check_matrix,
    euler_from_matrix,
    matrix_defects,
    matrix_from_euler,
    matrix_from_quat,
    nearest_rotation,
    quat_from_matrix,
    rotate_points,
)
from .core.quaternion import (
    InvalidRotationError,
    angle,
    canonical,
    check_quat,
    conjugate,
    continuous,
    distance,
    from_scalar_last,
    identity,
    inverse,
    multiply,
    normalize,
    to_scalar_last,
)

__all__ = [
    "InvalidRotationError",
    "Keyframes",
    "SEQUENCES",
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
    "delta",
    "delta_poses",
    "distance",
    "euler_from_matrix",
    "euler_from_quat",
    "from_scalar_last",
    "gimbal_margin",
    "identity",
    "interpolate_keyframes",
    "inverse",
    "inverse_pose",
    "matrix_defects",
    "matrix_from_euler",
    "matrix_from_quat",
    "mean",
    "multiply",
    "nearest_rotation",
    "nlerp",
    "normalize",
    "opposite",
    "quat_from_axis_angle",
    "quat_from_euler",
    "quat_from_matrix",
    "quat_from_rotvec",
    "random",
    "resample",
    "rotate_points",
    "rotvec_from_quat",
    "slerp",
    "spread",
    "to_scalar_last",
]
