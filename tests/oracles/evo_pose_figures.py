"""evo's APE and RPE in every pose relation, with and without alignment, on
the files of ``tests/trajectory_files.py``: the figures stored in
``tests/test_pose_metrics.py`` (SPEC §16), printed as a Python literal.

evo is GPL-3 and used as an oracle only, never imported by quatcli:

    pip install evo    # into the venv of the tests, or one of its own
    PYTHONPATH=. python tests/oracles/evo_pose_figures.py

Each case is the call ``evo_ape``/``evo_rpe`` make for their flags
(``evo.main_ape.ape``, ``evo.main_rpe.rpe``, evo 1.38.1), associating
stamps with ``--t_max_diff 0.01``.
"""

from __future__ import annotations

import copy
import pprint
import tempfile
from pathlib import Path

STATISTICS = ("rmse", "mean", "median", "std", "min", "max", "sse")
RELATIONS = {"angle": "rotation_angle_deg", "trans": "translation_part", "full": "full_transformation",
             "rot": "rotation_part", "point": "point_distance"}

#: name: (pair, evo's keyword arguments; "delta" makes it RPE). The quatcli
#: arguments for each are in tests/test_pose_metrics.py.
CASES = {
    "tum ape": ("tum", {}),
    "tum ape align": ("tum", {"align": True}),
    "tum ape align scale": ("tum", {"align": True, "correct_scale": True}),
    "tum ape scale": ("tum", {"correct_scale": True}),
    "tum ape origin": ("tum", {"align_origin": True}),
    "tum ape scale origin": ("tum", {"correct_scale": True, "align_origin": True}),
    "tum ape align 40": ("tum", {"align": True, "correct_scale": True, "n_to_align": 40}),
    "tum rpe 1": ("tum", {"delta": 1}),
    "tum rpe 5 all align scale": ("tum", {"delta": 5, "all_pairs": True, "align": True, "correct_scale": True}),
    "tum rpe 0.2m": ("tum", {"delta": 0.2, "delta_unit": "meters"}),
    "tum rpe 0.2m all": ("tum", {"delta": 0.2, "delta_unit": "meters", "all_pairs": True}),
    "tum rpe 0.2m reference": ("tum", {"delta": 0.2, "delta_unit": "meters", "pairs_from_reference": True}),
    "euroc ape align scale": ("euroc", {"align": True, "correct_scale": True}),
    "euroc rpe 1": ("euroc", {"delta": 1}),
    "kitti ape": ("kitti", {}),
    "kitti ape align": ("kitti", {"align": True}),
    "kitti rpe 10": ("kitti", {"delta": 10}),
}


def read(kind: str, directory: Path):
    from evo.core import sync
    from evo.tools import file_interface

    from tests.trajectory_files import euroc_pair, kitti_pair, tum_pair

    if kind == "kitti":
        ref, est = kitti_pair(directory)
        return file_interface.read_kitti_poses_file(ref), file_interface.read_kitti_poses_file(est)
    if kind == "tum":
        ref, est = tum_pair(directory)
        ref, est = file_interface.read_tum_trajectory_file(ref), file_interface.read_tum_trajectory_file(est)
    else:
        ref, est = euroc_pair(directory)
        ref, est = file_interface.read_euroc_csv_trajectory(ref), file_interface.read_tum_trajectory_file(est)
    return sync.associate_trajectories(ref, est, max_diff=0.01)


def figures(ref, est, relation: str, options: dict) -> dict:
    """n and every statistic of one evo call, as evo computes them."""
    from evo.core import metrics
    from evo.main_ape import ape
    from evo.main_rpe import rpe

    ref, est = copy.deepcopy(ref), copy.deepcopy(est)
    kind = getattr(metrics.PoseRelation, RELATIONS[relation])
    options = dict(options)
    if "delta" in options:
        unit = getattr(metrics.Unit, options.pop("delta_unit", "frames"))
        result = rpe(ref, est, kind, delta_unit=unit, **options)
    else:
        result = ape(ref, est, kind, **options)
    return {"n": len(result.np_arrays["error_array"]), **{k: float(result.stats[k]) for k in STATISTICS}}


def all_figures() -> dict:
    out = {}
    with tempfile.TemporaryDirectory() as name:
        for case, (kind, options) in CASES.items():
            ref, est = read(kind, Path(name))
            out[case] = {relation: figures(ref, est, relation, options) for relation in RELATIONS}
    return out


if __name__ == "__main__":
    import evo

    print(f"# evo {evo.__version__}")
    pprint.pprint(all_figures(), sort_dicts=False, width=120)
