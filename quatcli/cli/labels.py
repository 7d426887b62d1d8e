"""How messages name what the user wrote (SPEC §6): each text argument by
its place on the command line (``argument 2``), each rotation option by its
name (``--after``), given once here as the command line is parsed, so that
a command may split or group its values as it likes (a rotation and its
points, an option's rotation read alone) and still have them named right."""

from __future__ import annotations

import click

from ..io.arguments import Labelled


def label_values(params, values: dict, rotation_type: type) -> None:
    """Replace, in ``values`` (a click context's params), each string argument
    with a :class:`Labelled` one naming its place, and each option value of
    ``rotation_type`` with one naming the option."""
    place = 0
    for param in params:
        value = values.get(param.name)
        if isinstance(param, click.Argument):
            if not isinstance(param.type, (rotation_type, click.types.StringParamType)):
                place += 1 if isinstance(value, str) else len(value or ())
                continue
            if isinstance(value, str):
                place += 1
                values[param.name] = Labelled(value, f"argument {place}")
            elif isinstance(value, tuple):
                values[param.name] = tuple(Labelled(v, f"argument {place + k + 1}") for k, v in enumerate(value))
                place += len(value)
        elif isinstance(param.type, rotation_type) and isinstance(value, str):
            values[param.name] = Labelled(value, max(param.opts, key=len))
