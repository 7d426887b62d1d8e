import click
import numpy as np

from ..core.frames import PRESETS, FrameChange, Preset, bridge, is_right_handed, pair_axes
from ..core.frames import preset as find_preset
from ..io.kinds import Conventions
from ..io.table import FORMATS, Block
from .options import PRESET_CHOICE, QuatcliCommand
from ..engine.runtime import Settings, _no_color


@click.command(cls=QuatcliCommand, short_help="The conventions each ecosystem's presets stand for.", epilog="""\b
Examples:
  quatcli conventions
  quatcli conventions unity
  quatcli conventions gltf unreal
  quatcli convert --in-convention unity --out-convention ros < examples/unity_log.csv
""")
@click.argument("name", required=False, type=PRESET_CHOICE, metavar="[NAME]")
@click.argument("other", required=False, type=PRESET_CHOICE, metavar="[OTHER]")
@click.option("--format", "fmt", type=click.Choice(FORMATS),
              help="Output format of the list [default: table on a terminal, csv otherwise].")
def conventions(name, other, fmt):
    """The conventions of the ecosystems rotations come from: each preset's
    quaternion order, Euler sequence, unit, matrices and axes, and with
    NAME, that preset's settings, the flags they stand for, and sources;
    with NAME OTHER, how a rotation and a position change from one to the
    other, and the published converter the pair follows, if any.

    Use one with --convention NAME (both sides), --in-convention or
    --out-convention; flags beside it win.
    """
    if name and other:
        click.echo(describe_pair(find_preset(name), find_preset(other)), nl=False)
        return
    if name:
        click.echo(describe(find_preset(name)), nl=False)
        return
    names = ["name", "quaternion", "euler", "unit", "matrices", "axes", "what"]
    rows = [[p.name, p.quat_order or "-", p.euler_text() or "-", p.unit or "-",
             "passive" if p.passive else "active", _axes_text(p.axes, p.camera), p.summary] for p in PRESETS]
    settings = Settings(conv=Conventions(), source_kind=None, fmt=fmt, precision=9, header=True, quiet=False,
                        strict=False)
    if settings.output_format == "table":
        _print_presets(names, rows)
        return
    from ..engine.runtime import emit

    emit([Block("text", names, rows)], settings)


def _print_presets(names: list[str], rows: list[list[str]]) -> None:
    """Words, not numbers: a table whose cells wrap, never one record per
    preset. Where a line of all seven columns is wider than the terminal,
    the descriptions follow in a table of their own, so none is dropped."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    console = Console(no_color=_no_color(), highlight=False)
    natural = sum(max(len(n), *(len(r[j]) for r in rows)) for j, n in enumerate(names)) + 2 * (len(names) - 1)
    split = natural > console.width
    for i, columns in enumerate([names[:-1], names[:1] + names[-1:]] if split else [names]):
        table = Table(box=None, header_style="bold", pad_edge=False)
        for column in columns:
            table.add_column(column, overflow="fold")
        for row in rows:
            table.add_row(*(escape(row[names.index(c)]) for c in columns))
        if i:
            console.print()
        console.print(table)


def _axes_text(axes: str | None, camera: bool = False, long: bool = False) -> str:
    if axes is None:
        return "-"
    if camera:
        return axes + (" (the camera's; the world is the other side's)" if long else " (camera)")
    return axes + ("" if is_right_handed(axes.split("/")[0]) else " (left-handed)")


def flags_of(p: Preset) -> list[str]:
    """The flags a preset stands for (what it sets, written as flags)."""
    flags = []
    if p.scalar_last is not None:
        flags.append("--scalar-last" if p.scalar_last else "--scalar-first")
    if p.euler:
        flags.append(f"--seq {p.euler}" + (f" (angles written {','.join(p.angle_order)})" if p.angle_order else ""))
    if p.degrees is not None:
        flags.append("--degrees" if p.degrees else "--radians")
    flags.append("--passive" if p.passive else "--active")
    if p.axes:
        flags.append(f"--in-axes/--out-axes {'WORLD/' if p.camera else ''}{p.axes}")
    if p.time_unit:
        flags.append(f"--time-unit {p.time_unit}")
    return flags


def describe(p: Preset) -> str:
    lines = [f"{p.name}: {p.summary}", ""]
    fields = [("quaternion", p.quat_order or "not fixed (quatcli's w,x,y,z)"),
              ("euler", p.euler_text() or "not fixed (quatcli's ZYX, or --seq)"),
              ("unit", p.unit or "not fixed (degrees)"),
              ("matrices", "passive (transform coordinates: Rᵀ)" if p.passive else "active (rotate points)"),
              ("axes", _axes_text(p.axes, p.camera, long=True) if p.axes else "none: nothing is re-expressed")]
    if p.time_unit:
        fields.append(("time", f"a time column that names no unit is in {p.time_unit}"))
    width = max(len(k) for k, _ in fields)
    lines += [f"  {k.ljust(width)}  {v}" for k, v in fields]
    lines += ["", "  as flags: " + " ".join(flags_of(p)), "", "sources:"]
    lines += [f"  {topic}: {text}" for topic, text in p.sources]
    return "\n".join(lines) + "\n"


def _vector_text(c) -> str:
    """What a signed permutation does to (x, y, z): ``(z, −x, y)``."""
    parts = []
    for row in c:
        j = int(abs(row).argmax())
        parts.append(("−" if row[j] < 0 else "") + "xyz"[j])
    return "(" + ", ".join(parts) + ")"


def describe_pair(a: Preset, b: Preset) -> str:
    source, target = pair_axes(a.name, b.name)
    lines = [f"{a.name} → {b.name}", ""]
    if source is None or target is None:
        lines.append(f"  nothing is re-expressed: {a.name if source is None else b.name} names no axes "
                     "(give them with --in-axes / --out-axes)")
        return "\n".join(lines) + "\n"
    change = FrameChange(source, target)
    world, body = change.world, change.body
    det = round(np.linalg.det(world))  # −1: one side left-handed
    lines += [f"  axes       {source} → {target}",
              f"  position   (x, y, z) ↦ {_vector_text(world)}",
              (f"  quaternion vector (x, y, z) ↦ {_vector_text(det * body)}, w kept"
               f"{' (handedness flips: the vector turns as a pseudovector)' if det < 0 else ''}"
               if world.tolist() == body.tolist() else
               f"  rotation   R ↦ C_w·R·C_bᵀ (world {source.world} → {target.world}, body {source.body} → "
               f"{target.body}: {_vector_text(body)})")]
    b_ = bridge(a.name, b.name)
    if b_ is not None:
        lines += ["", f"  follows {b_.reference}:", f"    {b_.change}"]
        if (str(source), str(target)) != (a.axes, b.axes):
            lines.append(f"    (the presets' own letters, {a.axes} → {b.axes}, would differ)")
    else:
        lines += ["", "  follows the presets' axis letters (no published converter for this pair)"]
    return "\n".join(lines) + "\n"
