"""Independent formulas the tests check quatcli against, written once:
the elementary rotation matrices, and nerfstudio's COLMAP conversion."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def rx(a):
    """Active rotation by ``a`` radians about x."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    """Active rotation by ``a`` radians about y."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    """Active rotation by ``a`` radians about z."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def nerfstudio_c2w(qvec_wxyz: np.ndarray, tvec: np.ndarray) -> np.ndarray:
    """nerfstudio's colmap_to_json (process_data/colmap_utils.py), step for
    step: w2c = [R(qvec) | tvec], c2w = inv(w2c), camera OpenCV → OpenGL
    (columns 1, 2 negated), world rows reordered (0, 2, 1) and row 2 negated."""
    w2c = np.eye(4)
    w2c[:3, :3] = Rotation.from_quat(qvec_wxyz, scalar_first=True).as_matrix()
    w2c[:3, 3] = tvec
    c2w = np.linalg.inv(w2c)
    c2w[0:3, 1:3] *= -1
    c2w = c2w[np.array([0, 2, 1, 3]), :]
    c2w[2, :] *= -1
    return c2w
