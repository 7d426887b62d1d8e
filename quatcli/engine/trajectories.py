"""Which trajectory format a stream is written in (SPEC §12): the one
--format names, or TUM when TUM came in and quaternions go out; and what
the format takes from each row, checked once per stream."""

from __future__ import annotations

import click

from ..io import kinds
from ..io.layout import Layout
from ..io.trajectory import TRAJECTORIES, Picker, Trajectory, is_tum
from .runtime import Settings, StreamOptions


def trajectory_for(settings: Settings, reader, options: StreamOptions) -> Trajectory | None:
    """The trajectory format the rows are written in: ``--format tum|kitti|
    euroc``, or TUM when TUM came in and a quaternion goes out (SPEC §12: a
    TUM file in is a TUM file out, so evo reads it as it read the original)."""
    if settings.fmt in TRAJECTORIES:
        return TRAJECTORIES[settings.fmt]
    if settings.fmt is None and settings.output_format == "csv" and tuple(options.targets or ()) == ("quat",) \
            and is_tum(reader.header, getattr(reader, "header_prefix", "")):
        return TRAJECTORIES["tum"]
    return None


def picker(trajectory: Trajectory, layout: Layout) -> Picker:
    """What a trajectory format takes from each row's blocks, by name."""
    schema = layout.schema
    names = layout.header or [f"column{c + 1}" for c in range(layout.n_fields)]
    time = names[schema.time] if schema is not None and schema.time is not None else None
    if layout.translation_at is not None:
        position = layout.translation_names or kinds.TRANSLATION_NAMES
    else:
        position = [names[c] for c in layout.position] if layout.position is not None else None
    pick = Picker(trajectory, time, position, layout.time_unit)
    missing = pick.missing()
    if missing is not None:
        raise click.UsageError(f"--format {trajectory.name} writes a time, a position and a rotation by position; "
                               f"the rows have no {missing}")
    return pick


def check_trajectory_targets(settings: Settings, targets) -> None:
    """A trajectory format writes its own representation: a quaternion (TUM,
    EuRoC) or [R|t] (KITTI)."""
    trajectory = TRAJECTORIES.get(settings.fmt)
    if trajectory is not None and tuple(targets) != (trajectory.kind,):
        raise click.UsageError(f"--format {trajectory.name} writes {'[R|t]' if trajectory.kind == 'pose' else 'quaternions'}"
                               f" by position: drop --to {','.join(targets)}")


def refuse_trajectory_format(settings: Settings, command: str, writes: str) -> None:
    """``--format tum|kitti|euroc`` writes poses (a time, a position and a
    rotation by position): a usage error for a command whose rows are
    something else (``distance``'s angles, ``euler``'s Euler angles)."""
    trajectory = TRAJECTORIES.get(settings.fmt)
    if trajectory is not None:
        what = "[R|t], 12 numbers a row" if trajectory.kind == "pose" else "a time, a position and a quaternion"
        raise click.UsageError(f"--format {trajectory.name} writes poses ({what}); {command} writes {writes}: "
                               "--format csv, tsv, plain, json or jsonl")
