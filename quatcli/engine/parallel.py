"""Worker processes for long streams.

Parsing text into floats is most of a stream's cost, even with the block
parser of :mod:`quatcli.io.floats`, and it runs on one core. For stateless commands
quatcli forks workers that each parse, convert and render whole chunks; the
parent only reads stdin, hands chunks out in turn, and writes the rendered
results back in input order, so output, warnings and errors come out exactly
as a single process would write them.

The protocol is a length-prefixed pickle over two pipes per worker, one task
in flight per worker. Workers ignore SIGINT (the parent decides), and leave
with os._exit: a forked child must not flush the parent's buffers or run its
exit handlers.
"""

from __future__ import annotations

import itertools
import os
import pickle
import signal
import struct
import sys
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from contextlib import closing

import numpy as np

from ..io.memory import keep_freed_memory
from ..io.rows import RawRows
from .chunks import evaluate_chunk
from .runtime import DataError
from .where import parse_kept

_HEADER = struct.Struct("<Q")

#: The parent's ends of every live worker's pipes: a new worker closes its copies.
_PARENT_ENDS: set[int] = set()


def workers_wanted() -> int:
    """QUATCLI_WORKERS if set (1 turns workers off), else one per core, at most 2."""
    value = os.environ.get("QUATCLI_WORKERS", "").strip()
    if value.isdigit() and int(value) >= 1:
        return int(value)
    return min(2, os.cpu_count() or 1)


def _widen(fd: int) -> None:
    """Make a pipe hold a whole chunk (Linux): a 1 MB task then crosses in
    one write instead of sixteen context switches."""
    try:
        import fcntl

        fcntl.fcntl(fd, getattr(fcntl, "F_SETPIPE_SZ", 1031), 1 << 20)
    except (OSError, ImportError):
        pass  # the default size works, only slower


class WorkerDied(DataError):
    """A worker process ended before its reply (the OOM killer's SIGKILL, a
    crash): a plain error naming it, exit 1, never the closed pipe's quiet
    141 that ``| head`` gives."""


def _send(fd: int, obj) -> None:
    """Raises BrokenPipeError when the worker is gone. SIGPIPE, at its default
    for stdout's sake (cli.main), is ignored meanwhile: a dead worker's pipe
    must not end the run as a closed stdout would."""
    payload = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    # The header and the payload go out in one writev, not concatenated: a
    # chunk's megabyte is not copied once more on each side of every pipe.
    parts = [memoryview(_HEADER.pack(len(payload))), memoryview(payload)]
    old = signal.signal(signal.SIGPIPE, signal.SIG_IGN) if _main_thread() else None
    try:
        while parts:
            written = os.writev(fd, parts)
            while parts and written >= len(parts[0]):
                written -= len(parts[0])
                parts.pop(0)
            if parts:
                parts[0] = parts[0][written:]
    finally:
        if old is not None:
            signal.signal(signal.SIGPIPE, old)


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _death(pid: int) -> str:
    """How worker ``pid`` ended, in words, reaping it."""
    try:
        _, status = os.waitpid(pid, 0)
    except ChildProcessError:
        return f"a worker process (pid {pid}) ended unexpectedly"
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        try:
            name = signal.Signals(sig).name
        except ValueError:
            name = f"signal {sig}"
        why = " (the system's out-of-memory killer sends it; QUATCLI_WORKERS=1 runs without workers)" \
            if sig == signal.SIGKILL else ""
        return f"a worker process (pid {pid}) was killed by {name}{why}; the output stops before its rows"
    return f"a worker process (pid {pid}) exited with status {os.WEXITSTATUS(status)} before its reply; " \
           "the output stops before its rows"


def _read_exactly(fd: int, n: int) -> bytearray | None:
    """``n`` bytes read straight into one buffer (no parts joined after)."""
    buffer = bytearray(n)
    view, got = memoryview(buffer), 0
    while got < n:
        part = os.readv(fd, [view[got:]])
        if not part:
            return None
        got += part
    return buffer


def _recv(fd: int):
    head = _read_exactly(fd, _HEADER.size)
    if head is None:
        return None
    (size,) = _HEADER.unpack(head)
    body = _read_exactly(fd, size)
    if body is None:
        raise EOFError("a worker process ended in the middle of a reply")
    return pickle.loads(body)


class WorkerPool:
    """``n`` forked workers, each running ``work(task)`` on the tasks sent to it."""

    def __init__(self, n: int, work: Callable):
        self.workers: list[tuple[int, int, int]] = []  # (pid, task fd, result fd)
        for _ in range(n):
            task_read, task_write = os.pipe()
            result_read, result_write = os.pipe()
            for fd in (task_write, result_write):
                _widen(fd)
            pid = os.fork()
            if pid == 0:
                try:
                    os.close(task_write)
                    os.close(result_read)
                    # Every other worker's pipes, of this pool or of another alive at once
                    # (distance parses FILE and the rows in two), are not ours: a copy held
                    # here would keep that worker from ever seeing the end of its tasks.
                    for fd in _PARENT_ENDS:
                        os.close(fd)
                    _serve(task_read, result_write, work)
                finally:  # a forked child never returns into the parent's code (nor its caller's)
                    os._exit(1)
            os.close(task_read)
            os.close(result_write)
            _PARENT_ENDS.update((task_write, result_read))
            self.workers.append((pid, task_write, result_read))

    def submit(self, worker: int, task) -> None:
        try:
            _send(self.workers[worker][1], task)
        except BrokenPipeError:
            raise WorkerDied(_death(self.workers[worker][0])) from None

    def result(self, worker: int):
        try:
            reply = _recv(self.workers[worker][2])
        except EOFError:
            reply = None
        if reply is None:
            raise WorkerDied(_death(self.workers[worker][0]))
        status, value = reply
        if status == "data":
            raise DataError(value)
        if status == "error":
            raise RuntimeError(f"in a worker process: {value}")
        return value

    def close(self, *, kill: bool = False) -> None:
        for pid, task_fd, result_fd in self.workers:
            _PARENT_ENDS.difference_update((task_fd, result_fd))
            os.close(task_fd)  # end of tasks: an idle worker exits
            if kill:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            os.close(result_fd)
        for pid, _, _ in self.workers:
            try:
                os.waitpid(pid, 0)
            except ChildProcessError:
                pass
        self.workers = []


def long_stream(chunks: Iterator) -> tuple[bool, Iterator]:
    """Whether a source is long enough for workers (a second block), and
    its chunks again, the two read ahead first."""
    ahead = list(itertools.islice(chunks, 2))
    return len(ahead) == 2, itertools.chain(ahead, chunks)


def in_order(tasks: Iterable, work: Callable, workers: int) -> Iterator:
    """``work(task)`` for each task, computed on ``workers`` forked processes
    and yielded in task order, each worker kept busy while the caller uses
    the result before. Close the generator (``contextlib.closing``) so that
    the workers are stopped when the caller leaves early."""
    pool = WorkerPool(workers, work)
    finished = False
    try:
        tasks = iter(tasks)
        pending: deque[int] = deque()
        for worker in range(workers):
            task = next(tasks, None)
            if task is None:
                break
            pool.submit(worker, task)
            pending.append(worker)
        while pending:
            worker = pending.popleft()
            value = pool.result(worker)
            task = next(tasks, None)
            if task is not None:
                pool.submit(worker, task)
                pending.append(worker)
            yield value
        finished = True
    finally:
        pool.close(kill=not finished)


def evaluated_in_workers(chunks: Iterable, workers: int, layout, step, strict: bool, on_error: str,
                         render: Callable | None = None, *, attached: bool = False) -> Iterator:
    """Each raw chunk of rows parsed and evaluated through ``step`` (and with
    ``render`` rendered into the result's ``rendered``, its blocks then
    dropped) by ``workers`` forked processes, in chunk order: (rows seen, result).
    ``attached``: each task is (raw chunk or parsed Chunk, values), the
    values (one row per data row) appended to the chunk's before ``step``
    (a FILE's partner poses, paired by position)."""
    def work(task):
        if attached:
            item, extra = task
            chunk = parse_kept(item, layout) if isinstance(item, RawRows) else item
            chunk.values = np.hstack((chunk.values, extra))
        else:
            chunk = parse_kept(task, layout)
        result = evaluate_chunk(chunk, layout, step, strict=strict, on_error=on_error)
        if render is not None:
            result.rendered, result.blocks = render(result.blocks), []
        return len(chunk.lines), result

    sys.stdout.flush()  # nothing buffered here is written twice, or out of order
    sys.stderr.flush()
    with closing(in_order(chunks, work, workers)) as results:
        yield from results


def _serve(task_fd: int, result_fd: int, work: Callable) -> None:
    keep_freed_memory()  # a worker exists only for a long stream
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    code = 0
    try:
        while True:
            task = _recv(task_fd)
            if task is None:
                break
            try:
                reply = ("ok", work(task))
            except DataError as exc:  # the data's fault: the parent says it as it would itself
                reply = ("data", exc.message)
            except Exception as exc:  # sent to the parent, which reports it
                reply = ("error", f"{type(exc).__name__}: {exc}")
            _send(result_fd, reply)
    except BaseException:
        code = 1
    os._exit(code)
