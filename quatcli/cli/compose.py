import click

from ..quaternion import multiply, normalize
from .options import QuatcliCommand, shared_options, to_option
from .runtime import Reporter, emit_rotations, read_rotations


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli compose aa:0,0,1,90 aa:1,0,0,90          # z first, then world x
  quatcli compose aa:0,0,1,90 aa:1,0,0,90 --body   # z first, then body x
  quatcli compose e:ZYX:30,0,0 e:ZYX:0,10,0 --to euler
""")
@click.argument("rotations", nargs=-1, required=True)
@click.option("--body", is_flag=True, help="Each next rotation is about the moving (body) axes: A·B·C.")
@to_option("quat")
@shared_options
def compose(rotations, body, targets, settings):
    """Compose ROTATIONS into one.

    compose A B C applies A first, then B, then C, each about the fixed
    (world) axes: the result is C·B·A. With --body each next rotation turns
    about the axes as already rotated: A·B·C.
    """
    q = read_rotations(rotations, settings, Reporter(settings))
    result = q[:1]
    for nxt in q[1:]:
        result = multiply(result, nxt) if body else multiply(nxt, result)
    # Renormalising keeps a long chain from drifting off unit length.
    emit_rotations(normalize(result), targets, settings)
