import click
import numpy as np

from ..core import measures
from .options import QuatcliCommand, shared_options, to_option
from ..engine.runtime import Reporter, representation_blocks, representation_names

#: Rotations made and written at once: any -n streams in flat memory.
BLOCK = 65536


@click.command(cls=QuatcliCommand, short_help="Rotations drawn uniformly over SO(3).", epilog="""\b
Examples:
  quatcli random
  quatcli random -n 1000 --seed 42 > test_rotations.csv
  quatcli random -n 3 --seed 1 --to euler --header
""")
@click.option("-n", "count", type=click.IntRange(min=0), default=1, show_default=True, help="How many rotations.")
@click.option("--seed", type=click.IntRange(min=0), help="Make the rotations reproducible [default: fresh ones].")
@to_option("quat")
@shared_options
def random(count, seed, targets, settings):
    """N rotations uniform over SO(3): normalised Gaussian 4-vectors, the
    first k of N the same for any larger N with the same --seed."""
    from ..io.writer import Writer

    reporter = Reporter(settings)
    conv = settings.conv
    if "pose" in targets:
        raise click.UsageError("--to pose needs a translation; random rotations have none")
    rng = np.random.default_rng(seed)
    writer = Writer(settings.output_format, settings.precision, representation_names(targets, conv), with_header=settings.header, flush_each=False)
    try:
        for first in range(0, count, BLOCK):
            q = measures.random(min(BLOCK, count - first), seed=rng)
            blocks, notes = representation_blocks(q, targets, conv)
            for note in notes:
                reporter.note(f"rotation {first + note.row + 1}", note)
            writer.write(blocks)
    finally:
        writer.close()
