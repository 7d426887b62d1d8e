import click
import numpy as np

from ..interpolate import ambiguous, slerp as slerp_core
from ..table import Block
from .options import QuatcliCommand, shared_options, to_option
from .runtime import Reporter, emit_rotations, read_rotations


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli slerp identity aa:0,0,1,90 --t 0.5
  quatcli slerp identity aa:0,0,1,90 --steps 5 --to euler
  quatcli slerp q:1,0,0,0 aa:0,0,1,270 --steps 3 --long
""")
@click.argument("start")
@click.argument("end")
@click.option("--t", "ts", type=float, multiple=True, help="Fraction of the way from START (0) to END (1); repeatable.")
@click.option("--steps", type=click.IntRange(min=1), help="N evenly spaced samples, both ends included.")
@click.option("--long", "long_path", is_flag=True, help="Keep the given signs instead of the shortest path.")
@to_option("quat")
@shared_options
def slerp(start, end, ts, steps, long_path, targets, settings):
    """Spherical linear interpolation from START to END.

    Constant angular speed along the shortest path (at most 180°) unless
    --long. Output starts with a t column. Two rotations 180° apart have no
    unique shortest path: a warning says so.
    """
    if bool(ts) == bool(steps):
        raise click.UsageError("give the fractions with --t T (repeatable) or --steps N, one of the two")
    reporter = Reporter(settings)
    q = read_rotations([start, end], settings, reporter)
    t = np.array(ts, dtype=np.float64) if ts else np.linspace(0.0, 1.0, steps) if steps > 1 else np.zeros(1)
    if not long_path and ambiguous(q[0], q[1]):
        reporter.warn("the two rotations are 180° apart: no unique shortest path, took the one their signs give")
    out = slerp_core(q[0], q[1], t, shortest=not long_path)
    emit_rotations(out, targets, settings, leading=[Block("t", ["t"], t[:, None])])
