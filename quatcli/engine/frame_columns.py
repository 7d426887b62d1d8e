"""The text columns that name a transform's frames (SPEC §17): ``frame_id``
and ``child_frame_id`` in any of their ROS spellings (``header.frame_id``,
``field.header.frame_id``, ``field.transforms0.child_frame_id``,
``transforms.0.child_frame_id``…). Two keys of different frames are two
transforms, never one to blend; and a pose inverted runs from its child to
its parent, so the two names swap."""

from __future__ import annotations

import re

from .runtime import DataError

#: A name's last part, after a ROS separator (``.``, ``/``, ``:``).
_LAST = re.compile(r"(?:^|[./:])(child_frame_id|frame_id)$")


def frame_role(name: str) -> str | None:
    """``"child"`` or ``"parent"`` for a frame column's name, else None."""
    found = _LAST.search(name)
    if found is None:
        return None
    return "child" if found.group(1) == "child_frame_id" else "parent"


def frame_slots(names: list[str]) -> list[int]:
    """The places among ``names`` of the frame columns."""
    return [i for i, n in enumerate(names) if frame_role(n) is not None]


def swapped_pairs(names: list[str]) -> list[tuple[int, int]]:
    """(parent, child) places of each transform that names both frames:
    a child ``P.child_frame_id`` pairs with ``P.header.frame_id`` (ROS 1
    and 2) or ``P.frame_id``."""
    pairs = []
    for c, name in enumerate(names):
        if frame_role(name) != "child":
            continue
        stem = name[:-len("child_frame_id")]
        for parent_name in (stem + "header.frame_id", stem + "frame_id", stem + "header/frame_id"):
            if parent_name in names:
                pairs.append((names.index(parent_name), c))
                break
    return pairs


def check_one_frame(text: list[list[str]], lines, names: list[str], slots: list[int], prefix: str = "") -> None:
    """Keys to blend must name the same frames: the first two rows that do
    not are an error naming them, their frames and the columns."""
    if not slots or len(text) < 2:
        return
    first = [text[0][s] for s in slots]
    for k in range(1, len(text)):
        here = [text[k][s] for s in slots]
        if here != first:
            differ = [i for i, (a, b) in enumerate(zip(first, here)) if a != b]
            columns = ", ".join(names[slots[i]] for i in differ)
            was = ", ".join(first[i] for i in differ)
            now = ", ".join(here[i] for i in differ)
            # Suggest the child's frame: a tf export's rows are told apart by it.
            pick = next((i for i in differ if frame_role(names[slots[i]]) == "child"), differ[0])
            column = _LAST.search(names[slots[pick]]).group(1)
            raise DataError(
                f"{prefix}lines {int(lines[k - 1])} and {int(lines[k])} are keys of "
                f"different frames ({columns}: {was} then {now}): blending them would mix two transforms; "
                f"keep one with --where, e.g. --where {column}={first[pick]}")
