import click

from .options import (ROTATION, QuatcliCommand, continuous_option, inverse_option, shared_options, stream_options,
                      targets_given, to_option)
from ..engine.runtime import Hemisphere, Reporter, wants_stream


@click.command(cls=QuatcliCommand, short_help="Write rotations in other representations.", epilog="""\b
Examples:
  quatcli convert aa:0,0,1,90 --to quat
  quatcli convert e:ZYX:30,0,0 --to matrix,rotvec
  quatcli convert --from quat -0.7071068,-0.7071068,0,0 --to euler --seq xyz
  quatcli convert q:0,0,0,1 --to all
  quatcli convert --to euler < examples/keyframes.csv > angles.csv
  quatcli convert --inverse < examples/images.txt   # COLMAP world-to-camera → camera poses
  quatcli convert --in-format gltf --world examples/arm.gltf   # each node's world pose
""")
@click.argument("rotations", nargs=-1, type=ROTATION)
@to_option("quat")
@inverse_option
@click.option("--world", is_flag=True,
              help="--in-format gltf: each node's world pose (its parents' composed: world = parent_world · local) "
                   "instead of its local one.")
@continuous_option
@stream_options
@shared_options
def convert(rotations, targets, inverse, world, continuous, stream, settings):
    """Write every ROTATION in the asked representation(s).

    A ROTATION is KIND:NUMBERS (quat, matrix, axis-angle, rotvec, euler, or
    their aliases q, m, aa, rv, e; euler:SEQ:NUMBERS names a sequence),
    bare NUMBERS with --from KIND, or identity. Quaternions are w,x,y,z
    (Hamilton, active); angles in degrees. With no ROTATION (or -), rows
    are read from stdin and other columns are passed through. A pose (m:
    of 12 or 16 numbers [R|t], or rows with positions) keeps its position.

    Order of operations (SPEC §16): read → --inverse → axes in → out →
    --scale → --to (--explain prints the steps). --to pose,scale writes a
    pose matrix with a per-axis scale (R·diag(sx, sy, sz)), an argument or
    a row of 12 or 16 numbers, as its pose and sx,sy,sz.
    """
    from ..engine.plan import build_plan

    if "scale" in targets:
        _scaled(rotations, targets, inverse, stream, settings)
        return
    if settings.fmt == "nerf":
        settings, targets, inverse = _nerf(settings, stream, targets, inverse, rotations)
    reporter = Reporter(settings)
    hemisphere = Hemisphere() if continuous else None
    plan = build_plan(settings.conv, targets, inverse=inverse)
    if world:
        if stream.in_format != "gltf":
            raise click.UsageError("--world composes a glTF file's node parents: give --in-format gltf")
        stream.in_format = "gltf-world"
    if wants_stream(rotations, stream):
        from ..engine.rotation_rows import run_rotation_rows  # only streams pay for the reader

        run_rotation_rows(settings, reporter, stream, targets, hemisphere, plan, own_form=not targets_given())
        return
    if not rotations:
        raise click.UsageError("give ROTATIONS as arguments, or pipe rows into stdin")
    from ..engine.arguments import run_arguments

    run_arguments(rotations, plan, targets, settings, reporter, hemisphere, explain=stream.explain)


def _nerf(settings, stream, targets, inverse, rotations):
    """--format nerf writes camera-to-world 4×4s (SPEC §18): --to pose, and
    COLMAP's world-to-camera poses inverted and re-expressed as nerfstudio's
    colmap_to_json does, unless --inverse or axes say otherwise."""
    from dataclasses import replace

    from ..core.frames import FrameChange
    from ..io.formats.nerf import COLMAP_AXES
    from .input_format import source_format

    if not targets_given():
        targets = ("pose",)
    elif tuple(targets) != ("pose",):
        raise click.UsageError(f"--format nerf writes each frame's transform_matrix: --to pose, not --to "
                               f"{','.join(targets)}")
    if not inverse and settings.conv.frame is None and source_format(stream, rotations) in ("colmap", "colmap-bin"):
        settings = replace(settings, conv=replace(settings.conv, frame=FrameChange(*COLMAP_AXES)))
        inverse = True
    return settings, targets, inverse


def _scaled(rotations, targets, inverse, stream, settings):
    """--to pose,scale: matrix arguments or rows as pose and sx,sy,sz (SPEC §18)."""
    if sorted(targets) != ["pose", "scale"]:
        raise click.UsageError(f"--to scale goes with pose alone (--to pose,scale), given --to {','.join(targets)}")
    if inverse or settings.conv.frame is not None:
        raise click.UsageError("--to pose,scale decomposes the matrices as given: --inverse and axis changes do not "
                               "apply to a scaled pose")
    if wants_stream(rotations, stream):
        from ..engine.scaled_poses import run_scaled_rows

        run_scaled_rows(settings, Reporter(settings), stream)
        return
    if not rotations:
        raise click.UsageError("give ROTATIONS as arguments, or pipe rows into stdin")
    from ..engine.scaled_poses import run_scaled

    run_scaled(rotations, settings, Reporter(settings))
