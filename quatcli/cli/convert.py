import click

from .options import QuatcliCommand, shared_options, to_option
from .runtime import Reporter, emit_rotations, read_rotations


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli convert aa:0,0,1,90 --to quat
  quatcli convert e:ZYX:30,0,0 --to matrix,rotvec
  quatcli convert --from quat -0.5,0.5,0.5,0.5 --to euler --seq xyz
  quatcli convert q:0,0,0,1 --to all
""")
@click.argument("rotations", nargs=-1, required=True)
@to_option("quat")
@shared_options
def convert(rotations, targets, settings):
    """Write every ROTATION in the asked representation(s).

    A ROTATION is KIND:NUMBERS (quat, matrix, axis-angle, rotvec, euler, or
    their aliases q, m, aa, rv, e; euler:SEQ:NUMBERS names a sequence),
    bare NUMBERS with --from KIND, or identity. Quaternions are w,x,y,z
    (Hamilton, active); angles in degrees.
    """
    reporter = Reporter(settings)
    emit_rotations(read_rotations(rotations, settings, reporter), targets, settings)
