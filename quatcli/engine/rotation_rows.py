"""The stream form of convert and compose: rows of rotations (or poses)
through one plan of operations (SPEC §16), each rotation group with its
own copy of the plan, written in the asked representations or, with no
--to, in the form a JSON document stored them (SPEC §18)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..core.quaternion import FloatArray
from ..io import kinds
from ..io.layout import Layout
from ..io.table import Block
from .output import keep_stored_form
from .runtime import Reporter, Settings, StreamOptions, representation_blocks
from .streaming import group_name, output_columns, quats_of, run_rows, translation_anchor, translation_of, \
    wanted_translation
from .trajectories import check_trajectory_targets

if TYPE_CHECKING:
    from .plan import Plan


def run_rotation_rows(settings: Settings, reporter: Reporter, options: StreamOptions, targets, hemisphere,
                      plan: "Plan", own_form: bool = False) -> None:
    """Rows of rotations (or poses) in, each through ``plan`` (SPEC §16's
    order of operations), out in the asked representations: the stream
    form of convert and compose. Rows are read in the input's axes; the
    plan's own steps change them. Each group of --group all runs its own
    copy of the plan (a --cumulative series per group). ``own_form`` (no
    --to given): a JSON document's rotation stored as a nested matrix is
    written back as one (SPEC §18: JSON out in the input's shape)."""
    from .plan import reading
    from .association import file_partners

    if settings.fmt == "kitti" and tuple(targets) == ("quat",):
        targets = plan.writes = ("pose",)  # KITTI is [R|t]
    targets = list(targets)  # the step and the names read it as each source opens
    if own_form:
        keep_stored_form(settings, options, targets, plan)
    check_trajectory_targets(settings, targets)
    options.targets = tuple(targets)
    options.wants_translation = wanted_translation(targets, settings.conv, plan.moves_poses)
    options.plan = plan
    read_in = reading(settings.conv)
    plans = GroupPlans(plan)
    files = plan.files
    prepare, partners_of = file_partners(files)

    def step(layout, values):
        blocks, warnings = [], []
        partners, left_out = partners_of(values)
        for k, group in enumerate([layout, *layout.subs]):
            q, notes = quats_of(group, values, read_in)
            translation = translation_of(group, values, read_in)
            q, translation = plans(k)(q, translation, partners)
            out, more = group_blocks(group, k, q, translation, targets, settings.conv, hemisphere)
            blocks += out
            warnings += notes + more
        return (blocks, warnings) if left_out is None else (blocks, warnings, left_out)

    run_rows(settings, reporter, options, role="rotation",
             names_for=lambda layout: output_columns(layout, targets, settings.conv), step=step,
             stateless=plan.stateless and hemisphere is None, prepare=prepare)
    for file_step in files:
        file_step.join.finish(reporter)



class GroupPlans:
    """One copy of a plan per rotation group (--group all), each with its
    own state: a later group's copy is taken before any group has run, so
    b's --cumulative chain never starts from a's last row."""

    def __init__(self, plan: "Plan"):
        self.first, self.pristine = plan, plan.fresh()
        self.copies: dict[int, "Plan"] = {}

    def __call__(self, k: int) -> "Plan":
        return self.copies.setdefault(k, self.first if k == 0 else self.pristine.fresh())


def group_blocks(group: Layout, k: int, q: FloatArray, translation: FloatArray | None, targets, conv,
                 hemisphere=None) -> tuple[list[Block], kinds.Warnings]:
    """The output blocks of the ``k``-th group's rows, named with its prefix
    and, after the first group, standing where its own columns stood."""
    out, notes = representation_blocks(q, targets, conv, hemisphere, translation,
                                       translation_names=group.translation_names,
                                       translation_anchor=translation_anchor(group))
    for block in out:
        if block.kind != "translation":
            block.group = group_name(group)
            if k:
                block.anchor = group.default_anchor
    return out, notes
