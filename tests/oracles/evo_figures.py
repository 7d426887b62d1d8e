"""The figures evo gives on the files of ``tests/trajectory_files.py``,
printed as the Python literal stored in ``tests/test_evaluation.py``.

evo is GPL-3 and not a dependency, not even a test one: run this by hand in
a venv of its own, then paste its output over ``EVO_FIGURES``:

    python -m venv /tmp/evoenv && /tmp/evoenv/bin/pip install evo numpy
    PYTHONPATH=. /tmp/evoenv/bin/python tests/oracles/evo_figures.py

Each figure is what ``evo_ape``/``evo_rpe`` print with ``--pose_relation
angle_deg`` (and ``--delta 1 --delta_unit f`` for RPE), associating TUM and
EuRoC stamps with ``--t_max_diff 0.01``: the same calls those commands make.
"""

import pprint
import tempfile
from pathlib import Path

import evo
from evo.core import metrics, sync
from evo.tools import file_interface

from tests.trajectory_files import euroc_pair, kitti_pair, tum_pair

STATISTICS = ("rmse", "mean", "median", "std", "min", "max")


def figures(ref, est, *, associate: bool, delta: int | None, all_pairs: bool = False, offset: float = 0.0):
    if associate:
        ref, est = sync.associate_trajectories(ref, est, max_diff=0.01, offset_2=offset)
    if delta is None:
        metric = metrics.APE(metrics.PoseRelation.rotation_angle_deg)
    else:
        metric = metrics.RPE(metrics.PoseRelation.rotation_angle_deg, delta, metrics.Unit.frames,
                             all_pairs=all_pairs)
    metric.process_data((ref, est))
    stats = metric.get_all_statistics()
    return {"n": len(metric.error), **{k: float(stats[k]) for k in STATISTICS}}


def main() -> None:
    out = {"evo": evo.__version__}
    with tempfile.TemporaryDirectory() as name:
        directory = Path(name)
        ref, est = tum_pair(directory)
        tum = file_interface.read_tum_trajectory_file
        out["tum ape"] = figures(tum(ref), tum(est), associate=True, delta=None)
        out["tum ape offset"] = figures(tum(ref), tum(est), associate=True, delta=None, offset=-0.003)
        out["tum rpe 1"] = figures(tum(ref), tum(est), associate=True, delta=1)
        out["tum rpe 5 all"] = figures(tum(ref), tum(est), associate=True, delta=5, all_pairs=True)
        # The estimate as the reference: the file with fewer rows is now the second.
        out["tum ape swapped"] = figures(tum(est), tum(ref), associate=True, delta=None)
        ref, est = kitti_pair(directory)
        kitti = file_interface.read_kitti_poses_file
        out["kitti ape"] = figures(kitti(ref), kitti(est), associate=False, delta=None)
        out["kitti rpe 1"] = figures(kitti(ref), kitti(est), associate=False, delta=1)
        out["kitti rpe 10"] = figures(kitti(ref), kitti(est), associate=False, delta=10)
        ref, est = euroc_pair(directory)
        euroc = file_interface.read_euroc_csv_trajectory
        out["euroc ape"] = figures(euroc(ref), tum(est), associate=True, delta=None)
        out["euroc rpe 1"] = figures(euroc(ref), tum(est), associate=True, delta=1)
    pprint.pprint(out, sort_dicts=False, width=120)


if __name__ == "__main__":
    main()
