"""Commands over stdin rows: one driver reads chunks, converts the good rows
through the same core calls the argument path uses, and writes them; bad
rows are errors (``--on-error fail``: stop after the good rows before it)
or warnings (``skip``), always with their line numbers."""

from __future__ import annotations

import sys
from collections.abc import Callable
from contextlib import closing, nullcontext
from dataclasses import replace

import click

from ..io import arrowparse, kinds
from ..core.quaternion import FloatArray
from ..io.decimal import with_decimal
from ..io.layout import Layout, make_layout
from ..io.columns import resolve_columns
from ..io.lines import StreamError, delimiter_option, is_number, sheet_hint
from ..io.reader import RowReader, open_reader
from ..io.rows import Chunk, Prompt
from ..io.table import Block
from ..io.writer import STATELESS_FORMATS, Writer
from .accounting import RowAccounting
from .output import output_delimiter, output_names, stream_output_format
from .chunks import ChunkResult, evaluate_chunk
from .where import bind, inverts, parse_kept
from .trajectories import picker, trajectory_for
from . import runtime
from .runtime import DataError, Reporter, Settings, StreamOptions, check_pose_target

#: What a row-wise step returns for the n good rows it was given: the output
#: blocks, and warnings (:class:`~quatcli.io.kinds.Note`, by row index).
Processed = tuple[list[Block], kinds.Warnings]


def open_stream(settings: Settings, options: StreamOptions, role: str, stream=None,
                where: Callable[[int], str] = lambda line: f"line {line}") -> tuple[RowReader, Layout | None]:
    """A reader on ``stream`` (stdin by default) and the layout its header
    and first row decide; no layout when it has no data rows."""
    try:
        stream, delimiter = with_decimal(stream or sys.stdin.buffer, options.decimal,
                                         delimiter_option(options.delimiter), no_header=options.no_header)
        arrowparse.choice()  # QUATCLI_READER, said before any row is read
    except StreamError as exc:
        raise click.UsageError(str(exc)) from None
    try:
        reader = open_reader(stream, line_buffered=options.line_buffered,
                             no_header=options.no_header, delimiter=delimiter, scalar_last=settings.conv.inp.scalar_last,
                             in_format=options.in_format, records=options.records)
        first = reader.start()
    except ValueError as exc:  # JSON that is no array or lines of objects
        raise DataError(f"{where(1).rsplit('line', 1)[0]}{exc}") from None
    if first is None:
        return reader, None
    try:
        layout = layout_of(first, reader, settings, options, role)
    except StreamError as exc:
        if exc.usage:
            raise click.UsageError(str(exc)) from None
        raise DataError(f"{where(reader.first_line)}: {exc}{sheet_hint(first, reader.delimiter)}") from None
    return reader, layout


def layout_of(first: list[str], reader: RowReader, settings: Settings, options: StreamOptions, role: str) -> Layout:
    """The layout of a reader's rows under this invocation's flags."""
    positions = None
    if options.position_columns:
        positions = resolve_columns(options.position_columns, reader.header, len(reader.header or first),
                                    "--position-columns")
        if len(positions) != 3:
            raise StreamError(f"--position-columns: a position needs 3 columns x,y,z, given {len(positions)}",
                              usage=True)
    layout = make_layout(first, reader.header, reader.delimiter, role=role, conv=settings.conv,
                         source_kind=settings.source_kind, columns=options.columns, time_column=options.time_column,
                         wants_translation=options.wants_translation or trajectory_for(settings, reader, options) is not None,
                         extra="time" if options.extra_time else options.extra_column,
                         trailer=getattr(reader, "trailer", None), group=options.group, time_unit=options.time_unit,
                         positions=positions)
    layout.where = bind(list(options.where), layout, inverts=inverts(options.plan))
    if positions is not None and set(positions) & set(layout.value_columns[:layout.rotation_at + layout.rotation_width]):
        raise StreamError(f"--position-columns: {', '.join(str(c + 1) for c in positions)} overlap the columns "
                          f"read as the rotation or time ({', '.join(str(c + 1) for c in layout.rotation_columns)})",
                          usage=True)
    if options.wants_translation and options.plan is not None and layout.translation_at is None:
        if note := positions_left(layout, first, options.plan):
            layout.warnings.append(note)
    return layout


def positions_left(layout: Layout, first: list[str], plan) -> str | None:
    """A plan that moves poses, on headerless rows whose position it cannot
    find: the numbers it leaves as they are (SPEC §16), said once."""
    if layout.header is not None or not plan.moves_poses:
        return None
    numbers = [c for c in layout.shown if c < len(first) and is_number(first[c])]
    if len(numbers) < 3:
        return None
    listed = ", ".join(str(c + 1) for c in numbers)
    return (f"the steps ({plan.explain()}) move poses, but these rows name no position: columns {listed} pass "
            "through unchanged; name the position's x,y,z with --position-columns")


def header_only_names(reader: RowReader, settings: Settings, options: StreamOptions, role: str,
                      names_for: Callable[[Layout], list[str]]) -> list[str]:
    """A header and no rows: the header the output would have had."""
    try:
        layout = layout_of(reader.header, reader, settings, options, role)
        return output_names(layout, names_for(layout))
    except StreamError:
        return reader.header


def open_sources(settings: Settings, reporter: Reporter, options: StreamOptions, role: str,
                 names_for: Callable[[Layout], list[str]], *, writes_rows: bool = True):
    """Each source in turn (stdin, or the files named, each with its own
    header) that has data rows, as (reader, layout, writer, accounting):
    one writer and one accounting for all, the output header from the
    first. A later file whose output columns differ from the first's is an
    error. Files that are empty, or a header alone, add nothing; if no
    source has rows, the output is the header the first would have had.
    ``writes_rows=False`` (a one-row summary of all rows): no writer is
    made, the command writes its row itself at the end."""
    accounting = RowAccounting(reporter, options.on_error)
    writer: Writer | None = None
    first_plain: list[str] | None = None

    def plain(layout: Layout) -> list[str]:
        # The columns under quatcli's names (qw…): files whose quaternions are
        # spelled apart (qw…, x,y,z,w) still go out under the first's header.
        unnamed = replace(layout, quat_names=None, subs=[replace(s, quat_names=None) for s in layout.subs])
        return output_names(unnamed, names_for(unnamed))

    header_only: tuple[RowReader, list[str]] | None = None
    try:
        for path in options.sources or [None]:
            label = "" if path is None else f"{path}: "
            accounting.prefix = label
            if path is None and runtime.STDIN_CLOSED:
                raise DataError("standard input is closed (<&-): give the rows in a file, or rotations as arguments")
            with (open(path, "rb") if path is not None else nullcontext(sys.stdin.buffer)) as stream:
                if path is None and not options.line_buffered and sys.stdin.isatty():
                    # Rows typed at a terminal: read a line at a time, so one Ctrl-D ends them
                    # (a block read would wait for a second) and each result shows as typed.
                    options = replace(options, line_buffered=True)
                # --explain reads only the head it needs: a live pipe's header and first row are
                # enough (a block read waits for a whole block or the end).
                reader, layout = open_stream(settings, options, role, Prompt(stream) if options.explain else stream,
                                             accounting.where)
                if layout is None:
                    if reader.header is not None and header_only is None and writer is None:
                        header_only = reader, header_only_names(reader, settings, options, role, names_for)
                    continue
                for message in layout.warnings:
                    reporter.warn(f"{label}{message}")
                if options.on_open is not None:
                    options.on_open(reader, layout)
                if options.explain:
                    from .explain import explain

                    explain(layout, label, options.plan)
                    continue
                if not writes_rows:
                    yield reader, layout, None, accounting
                    continue
                names = output_names(layout, names_for(layout))
                trajectory = trajectory_for(settings, reader, options)
                if trajectory is not None:
                    names = list(trajectory.names)
                if writer is None and trajectory is not None:
                    writer = Writer("csv", settings.precision, names, with_header=trajectory.header_prefix is not None,
                                    flush_each=options.line_buffered, delimiter=trajectory.delimiter,
                                    header_prefix=trajectory.header_prefix or "", select=picker(trajectory, layout))
                elif writer is None:
                    first_plain = plain(layout)
                    writer = Writer(stream_output_format(settings, reader), settings.precision, names, with_header=settings.header or layout.header is not None,
                                    flush_each=options.line_buffered, delimiter=output_delimiter(settings, reader),
                                    header_prefix=reader.header_prefix,
                                    header_lines=getattr(reader, "header_lines", None), decimal=options.decimal,
                                    panels=options.targets == runtime.KINDS)
                elif names != writer.names and plain(layout) != first_plain:
                    raise DataError(f"{label}its rows give the columns {','.join(names)}, but the first "
                                    f"file's gave {','.join(writer.names)}: convert them separately")
                elif trajectory is not None:
                    writer.select = picker(trajectory, layout)  # each file's columns, by its own names
                yield reader, layout, writer, accounting
        if writer is None and writes_rows and not options.explain:
            if header_only is not None:
                reader, names = header_only
                Writer(settings.output_format, settings.precision, names, with_header=True, flush_each=False,
                       delimiter=output_delimiter(settings, reader), header_prefix=reader.header_prefix).close()
            elif settings.output_format == "json":  # no rows is still a JSON array
                Writer(settings.output_format, settings.precision, [], with_header=False, flush_each=False).close()
    finally:
        if writer is not None:
            writer.close()


def run_rows(
    settings: Settings,
    reporter: Reporter,
    options: StreamOptions,
    *,
    role: str,
    names_for: Callable[[Layout], list[str]],
    step: Callable[[Layout, FloatArray], Processed],
    stateless: bool = False,
    prepare: Callable | None = None,
) -> None:
    """Read rows, and for each chunk call ``step(layout, values)`` on the good
    rows; write what it returns; account for every row. A ``stateless`` step
    (each row's output depends on that row alone) may run in worker
    processes when the stream is long."""
    accounting = None
    with closing(open_sources(settings, reporter, options, role, names_for)) as sources:
        for reader, layout, writer, accounting in sources:
            _run_source(reader, layout, writer, accounting, settings, options, step, stateless, prepare)
    if accounting is not None:
        accounting.finish()


def rows_of(settings: Settings, reporter: Reporter, options: StreamOptions, role: str, step, kind: str):
    """The values of the ``kind`` block ``step`` makes of each chunk's good
    rows, from every source in turn, for commands that fold rows into one
    result (a mean, an alignment): bad rows are reported after the good ones
    before them, and the accounting finished when the rows are used up."""
    accounting = None
    with closing(open_sources(settings, reporter, options, role, lambda _: [], writes_rows=False)) as sources:
        for reader, layout, _, accounting in sources:
            for result in evaluated(reader, layout, accounting, step, settings):
                if result.rows:
                    yield next(b for b in result.blocks if b.kind == kind).values
                accounting.report_bad(result)
    if accounting is not None:
        accounting.finish()


def evaluated(reader: RowReader, layout: Layout, accounting: RowAccounting, step, settings: Settings, *,
              prepare: Callable[[Chunk], None] | None = None, on_error: str | None = None, helper: bool = False,
              attach: Callable[[int], FloatArray] | None = None, render: Callable | None = None):
    """Each chunk of a source parsed, counted and evaluated through ``step``,
    with its warnings reported: for commands that use the rows themselves
    (a mean, keyframes) rather than write one row per row. The caller uses
    each result's rows, then calls ``accounting.report_bad(result)``.
    ``prepare`` may add values to a chunk before it is evaluated. ``helper``:
    a forked process parses and evaluates the chunks while this one works
    on its own (distance parses FILE so, beside the rows); ``step`` then
    keeps no state, and there is no ``prepare``. ``attach(n)`` gives the
    values appended to the next ``n`` data rows (FILE's next partners, by
    position): the rows are then parsed and evaluated by worker processes,
    each chunk sent with its partners, while this one reads FILE; there
    ``render`` (a writer's) renders the rows too (the result's ``rendered``)."""
    on_error = on_error or accounting.on_error
    chunks = reader.chunks()
    if attach is not None:
        from .row_partners import in_workers, partners_appended

        results, chunks = in_workers(chunks, reader, layout, accounting, step, settings, on_error, attach, render)
        if results is not None:
            yield from results
            return
        prepare = partners_appended(attach)
    elif helper and prepare is None and not getattr(reader, "line_buffered", False):
        from .parallel import evaluated_in_workers, workers_wanted

        if workers_wanted() > 1:
            for seen, result in evaluated_in_workers(chunks, 1, layout, step, settings.strict, on_error):
                accounting.seen += seen
                accounting.say_notes(result)
                yield result
            return
    for raw in chunks:
        chunk = parse_kept(raw, layout)
        accounting.seen += len(chunk.lines)
        if prepare is not None:
            prepare(chunk)
        result = evaluate_chunk(chunk, layout, step, strict=settings.strict, on_error=on_error)
        accounting.say_notes(result)
        yield result


def _run_source(reader, layout, writer, accounting, settings, options, step, stateless, prepare=None) -> None:
    """One source's chunks through ``step``: in worker processes when the
    step is stateless and the source is long (a second block). ``prepare(chunk,
    layout)`` may add values to each chunk first (a FILE's partner poses)."""
    chunks = reader.chunks()
    if prepare is not None:
        prepare(None, layout)  # the source's layout, once
        stateless = False
    if stateless and not options.line_buffered and writer.fmt in STATELESS_FORMATS:
        from .parallel import long_stream, workers_wanted

        long, chunks = long_stream(chunks)
        workers = workers_wanted()
        if long and workers > 1:
            _run_parallel(chunks, workers, layout, step, settings, writer, accounting)
            return
    for raw in chunks:
        chunk = parse_kept(raw, layout)
        accounting.seen += len(chunk.lines)
        if prepare is not None:
            prepare(chunk, layout)
        _process_chunk(chunk, layout, step, settings, writer, accounting)


def wanted_translation(targets, conv: kinds.Conventions, moves_poses: bool = False) -> bool:
    """Whether rows' positions are read (not passed through as text): for a
    pose (--to pose), for a command that moves poses, and whenever axes
    change, when positions turn with the rotation (SPEC §9, §11)."""
    return moves_poses or conv.frame is not None or "pose" in targets


def translation_of(layout: Layout, values: FloatArray, conv: kinds.Conventions) -> FloatArray | None:
    """The rows' translations, when the layout has one, in the output's axes."""
    if layout.translation_at is None:
        return None
    return kinds.reframe_points(values[:, layout.translation_at], conv)


def output_columns(layout: Layout, targets, conv: kinds.Conventions) -> list[tuple[int | None, list[str]]]:
    """The output's own parts for rows read with ``layout``: (anchor, names)
    of the rotation (named with its group's prefix: ``a.Z1``) and of a
    translation (a pose's position stays in its place, under its own names)."""
    check_pose_target(targets, layout.translation_at is not None)
    parts: list[tuple[int | None, list[str]]] = []
    for k, group in enumerate([layout, *layout.subs]):
        names = group.output_names(targets, conv)
        if group.translation_at is not None and "pose" not in targets:
            parts.append((translation_anchor(group), group.translation_names or kinds.TRANSLATION_NAMES))
        parts.append((group.default_anchor if k else None, names))
    return parts


def group_name(layout: Layout) -> str:
    """The name JSON nests a prefixed group's keys under (``Chest``), or ""."""
    return (layout.prefix.strip().rstrip("._/ ").strip() + layout.suffix) if layout.prefix or layout.suffix else ""


def translation_anchor(layout: Layout) -> int | None:
    """Where a translation goes: in its columns' place when it was read from
    named ones, before the rotation otherwise (a KITTI row's tx, ty, tz)."""
    return min(layout.position) if layout.translation_names and layout.position else None


def _run_parallel(chunks, workers: int, layout: Layout, step, settings: Settings, writer: Writer,
                  accounting: RowAccounting) -> None:
    from .parallel import evaluated_in_workers

    writer.out.flush()
    for seen, result in evaluated_in_workers(chunks, workers, layout, step, settings.strict, accounting.on_error,
                                             writer.render):
        accounting.seen += seen
        apply_result(result, writer, accounting)


def apply_result(result: ChunkResult, writer: Writer, accounting: RowAccounting) -> None:
    """Report a chunk's warnings, write its rows, then account for its bad rows
    (which stops the stream under --on-error fail; under skip they were
    said among the warnings, in line order)."""
    accounting.say_notes(result)
    if result.rendered is not None:
        writer.write_rendered(result.rendered)
    elif result.rows:
        writer.write(result.blocks)
    accounting.report_bad(result)


def _process_chunk(chunk: Chunk, layout: Layout, step, settings: Settings, writer: Writer,
                   accounting: RowAccounting) -> None:
    result = evaluate_chunk(chunk, layout, step, strict=settings.strict, on_error=accounting.on_error)
    apply_result(result, writer, accounting)


def quats_of(layout: Layout, values: FloatArray, conv: kinds.Conventions) -> tuple[FloatArray, kinds.Warnings]:
    """The rotation columns of good rows as unit quaternions, through the
    same conversion the argument path uses."""
    rotation = values[:, layout.rotation_at:layout.rotation_at + layout.rotation_width]
    reading = conv.inp
    if layout.degrees is not None and layout.degrees != reading.degrees:
        reading = replace(reading, degrees=layout.degrees)  # the header names the unit (Z1[rad])
    if layout.in_sequence_order and reading.angle_order:
        reading = replace(reading, angle_order=None)  # named columns came in the sequence's order
    if reading is not conv.inp:
        conv = replace(conv, reading=replace(reading, reading=None, frame=None))
    return kinds.to_quat(layout.kind, rotation, conv, seq=layout.seq)
