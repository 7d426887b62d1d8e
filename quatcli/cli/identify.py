import re

import click
import numpy as np

from ..io.kinds import Conventions
from ..io.literal import LiteralError, parse_numbers
from ..io.table import FORMATS, Block
from .options import QuatcliCommand
from ..engine.runtime import DataError, Settings, emit

_BRACKETS = str.maketrans({c: " " for c in "[](){}"})
_NUMBER = r"([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
#: Unreal's FRotator::ToString, "P=10.000000 Y=20.000000 R=30.000000": the letters say which angle is which.
_FROTATOR = re.compile(rf"^\s*P\s*=\s*{_NUMBER}[\s,]+Y\s*=\s*{_NUMBER}[\s,]+R\s*=\s*{_NUMBER}\s*$", re.IGNORECASE)


def labelled(text: str) -> tuple[str, str | None]:
    """A text's numbers as bare text, and the preset its labels name for
    sure (``P=10 Y=20 R=30`` is Unreal's FRotator, pitch, yaw, roll), or None.

    >>> labelled("P=10.5 Y=-20 R=30")
    ('10.5 -20 30', 'unreal')
    """
    m = _FROTATOR.match(text)
    return (" ".join(m.groups()), "unreal") if m else (text, None)


#: Numbers written without decimals ("90", scipy's "1.") are taken as this
#: precise: a person who types 90 means 90, and a program that prints floats
#: prints decimals where it has them.
WHOLE_NUMBER_DECIMALS = 6


def printed_digits(text: str) -> tuple[list[int], int]:
    """Each number's decimals (``1.5e-3`` has 4), and the most significant
    digits any shows: the precision the writer printed at, number by number
    (a paste mixes 0.7071068 and 0). A whole number (``90``, scipy's ``1.``)
    counts as :data:`WHOLE_NUMBER_DECIMALS`, unless its neighbours show more."""
    decimals, significant = [], 0
    for field in re.split(r"[\s,]+", text.translate(_BRACKETS).strip(" ,")):
        mantissa, _, exponent = field.lower().partition("e")
        count = len(mantissa.partition(".")[2])
        try:
            count -= int(exponent) if exponent else 0
        except ValueError:
            pass
        decimals.append(count)
        significant = max(significant, len(mantissa.lstrip("+-").replace(".", "").lstrip("0")))
    most = max(decimals, default=0)
    whole = most if most > 0 else WHOLE_NUMBER_DECIMALS
    return [d if d > 0 else whole for d in decimals], significant


@click.command(cls=QuatcliCommand, short_help="Which conventions make numbers the same rotation.", epilog="""\b
Examples:
  quatcli identify "0 0 0.7071068 0.7071068" "0,0,90"
  quatcli identify "[0.3536, 0.1464, 0.3536, 0.8536]" "45, 0, 45" "0.7854 0 0.7854"
  quatcli identify 1,0,0,0,0,-1,0,1,0 "90 0 0" --tol 0.01
""")
@click.argument("texts", nargs=-1, required=True, metavar="TEXT TEXT…")
@click.option("--tol", type=click.FloatRange(min=0), metavar="ANGLE",
              help="Readings agree within this angle (degrees, radians with --radians) [default: what the "
                   "printed digits allow].")
@click.option("--radians", is_flag=True, help="--tol and the residuals in radians.")
@click.option("--format", "fmt", type=click.Choice(FORMATS),
              help="Output format [default: table on a terminal, csv otherwise].")
def identify(texts, tol, radians, fmt):
    """Which conventions make TEXTs the same rotation.

    Each TEXT is bare numbers as some program printed them (or Unreal's
    FRotator printout, P=… Y=… R=…, read as FRotator only): 4 a quaternion
    (w,x,y,z or x,y,z,w), 3 Euler angles (any of the 24 conventions, degrees
    or radians, or a preset's written order such as Unity's) or a rotation
    vector, 9 a matrix (active or passive). Prints every reading under which
    they all agree, best first, with the largest angle between them and the
    presets that read each text that way. Exit 1 when none does.
    """
    from ..core.identify import MATCH_LIMIT, count_matches
    from ..core.identify import identify as find

    if len(texts) < 2:
        raise click.UsageError("identify compares two or more TEXTs: the same rotation written different ways")
    parsed = []
    fixed = {}
    for n, text in enumerate(texts, start=1):
        text, named = labelled(text)
        if named:
            fixed[n - 1] = named
        try:
            numbers = parse_numbers(text)
        except LiteralError as exc:
            raise click.BadParameter(str(exc), param_hint=f"TEXT {n}") from None
        if len(numbers) not in (3, 4, 9):
            raise click.BadParameter(f"expected 3, 4 or 9 numbers, found {len(numbers)} in {text.strip()!r}",
                                     param_hint=f"TEXT {n}")
        if not np.isfinite(numbers).all():
            raise click.BadParameter(f"expected finite numbers, found {text.strip()!r}", param_hint=f"TEXT {n}")
        parsed.append((numbers, *printed_digits(text)))
    limit = None if tol is None else (tol if radians else np.radians(tol))
    matches = find(parsed, tol=limit, fixed=fixed)
    if not matches:
        raise DataError("no reading makes these the same rotation"
                        + ("" if tol is not None else " within what their digits allow (--tol widens it)"))
    if len(matches) >= MATCH_LIMIT:
        total = count_matches(parsed, tol=limit, fixed=fixed)
        click.echo(f"quatcli: note: {total:,} readings agree; the best {len(matches):,} are listed (a rotation many "
                   "conventions write alike, such as the identity or a turn about one axis)", err=True)
    residual = np.array([[m.residual] for m in matches])
    names = ["rank", "residual" if not radians else "residual[rad]"]
    for n in range(1, len(texts) + 1):
        names += [f"reading {n}", f"presets {n}"]
    rows = [[str(i)] for i in range(1, len(matches) + 1)]
    readings = [sum(([_label(m, i), " ".join(m.presets_of(i)) or "-"] for i in range(len(m.readings))), [])
                for m in matches]
    settings = Settings(conv=Conventions(), source_kind=None, fmt=fmt, precision=6, header=True, quiet=False,
                        strict=False)
    if settings.output_format == "table":
        # Words more than numbers: one wrapped line a match, never a record each.
        from rich.console import Console
        from rich.markup import escape
        from rich.table import Table

        from ..engine.runtime import _no_color

        unit = " rad" if radians else "°"
        table = Table(box=None, header_style="bold", pad_edge=False)
        table.add_column("#", justify="right")
        table.add_column("residual", justify="right")
        for n in range(1, len(texts) + 1):
            table.add_column(f"text {n} read as", overflow="fold")
        for i, m in enumerate(matches, start=1):
            value = m.residual if radians else np.degrees(m.residual)
            table.add_row(str(i), f"{value:.3g}{unit}",
                          *(escape(_label(m, i) + (f" [{' '.join(m.presets_of(i))}]" if m.presets_of(i) else ""))
                            for i in range(len(m.readings))))
        Console(no_color=_no_color(), highlight=False).print(table)
        return
    emit([Block("text", names[:1], rows), Block("residual", names[1:2], residual if radians else np.degrees(residual)),
          Block("text", names[2:], readings)], settings)


def _label(match, i: int) -> str:
    """A reading's words, and for a later text of a mirror-image row what it is."""
    label = match.readings[i].label
    if match.mirror_images and i > 0:
        label += ", mirror image (the same numbers from a program of the other handedness)"
    return label
