import click
import numpy as np

from ..euler import SEQUENCES, euler_from_quat, gimbal_margin, is_proper
from ..literal import parse_rotation
from ..table import Block
from .options import QuatcliCommand, shared_options, to_option
from .runtime import Reporter, argument_label, emit, emit_rotations, read_rotations


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli euler q:0.5,0.5,0.5,0.5
  quatcli euler e:XYZ:10,20,30 --seq ZYX        # sequence to sequence
  quatcli euler aa:0,1,0,89.5 --gimbal-tol 1    # warns: near gimbal lock
  quatcli euler m:0,-1,0,1,0,0,0,0,1 --all-seqs
""")
@click.argument("rotations", nargs=-1, required=True)
@click.option("--all-seqs", is_flag=True, help="List the angles in all 24 conventions.")
@click.option("--gimbal-tol", type=click.FloatRange(min=0), default=1.0, show_default=True,
              help="Warn when the middle angle is within this many degrees of gimbal lock.")
@to_option("euler")
@shared_options
def euler(rotations, all_seqs, gimbal_tol, targets, settings):
    """Euler angles of any ROTATIONS, in --seq (default ZYX: yaw, pitch, roll).

    Ranges: first and third angle in (−180°, 180°]; middle in [−90°, 90°]
    (Tait–Bryan) or [0°, 180°] (proper Euler). Near gimbal lock (middle
    ±90°, or 0°/180° for proper Euler) a warning names the middle angle; at
    exact lock the third angle is set to 0.
    """
    reporter = Reporter(settings)
    q = read_rotations(rotations, settings, reporter)
    conv = settings.conv
    tol = gimbal_tol if conv.degrees else np.radians(gimbal_tol)
    for i, text in enumerate(rotations):
        lit = parse_rotation(text)
        seq = lit.seq or conv.input_seq
        # In the output's own sequence the result's warning says the same.
        if (lit.kind or settings.source_kind) == "euler" and (all_seqs or seq != conv.seq):
            _warn_gimbal(reporter, f"{argument_label(i)} (input, {seq})", np.array(lit.numbers), seq, tol,
                         False, conv.degrees)
    seqs = SEQUENCES if all_seqs else (conv.seq,)
    results = {}
    for seq in seqs:
        angles, degenerate = euler_from_quat(q, seq=seq, degrees=conv.degrees, return_degenerate=True)
        results[seq] = angles
        for i in range(len(q)):
            _warn_gimbal(reporter, argument_label(i) + (f" ({seq})" if all_seqs else ""), angles[i], seq, tol,
                         bool(degenerate[i]), conv.degrees)
    if all_seqs:
        rows = [[seq] for _ in range(len(q)) for seq in seqs]
        stacked = np.array([results[seq][i] for i in range(len(q)) for seq in seqs])
        emit([Block("text", ["seq"], rows), Block("angles", ["angle1", "angle2", "angle3"], stacked)], settings)
    else:
        emit_rotations(q, targets, settings)


def _warn_gimbal(reporter: Reporter, label: str, angles, seq: str, tol: float, degenerate: bool, degrees: bool) -> None:
    margin = float(gimbal_margin(angles, seq=seq, degrees=degrees))
    if margin > tol and not degenerate:
        return
    unit = "°" if degrees else " rad"
    lock = "0° or 180°" if is_proper(seq) else "±90°"
    message = (f"{label}: near gimbal lock: middle angle {seq[1]}2 = {float(angles[1]):.6g}{unit}, "
               f"{margin:.3g}{unit} from {lock}; the first and third angles are nearly one axis")
    if degenerate:
        message += "; at lock only their sum is defined, so the third angle is set to 0"
    reporter.warn(message)
