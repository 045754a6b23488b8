"""Where the runs of a sweep or a comparison execute: a local process pool, or Ray.

`run_tasks(fn, tasks, workers, backend, address)` calls `fn(task)` for every task and yields the
results as they finish (in whatever order the workers finish them; the callers sort). `fn` must
be a module-level function so a worker can import it by name.

- `local`: `workers` processes of a `concurrent.futures` pool (fork where the platform has it,
  so the workers start with the modules the parent imported at no cost), or the calling process
  alone with one worker. A worker that dies (killed by the system for memory, a crash) is
  `WorkerLost`, one line, not a pool waiting for ever on a task nobody runs.
- `ray`: one Ray task per call. With `address` it joins a running cluster (`ray start --head`
  on one machine, `ray start --address=...` on the others; every node needs workcell installed);
  without, it starts a local Ray with `workers` CPUs and no dashboard, and stops it afterwards. A
  Ray already started in this process (`ray.init` by the caller) is used as it is. A task whose
  worker or node died after Ray's own retries is `WorkerLost` too. Ray is an optional
  dependency: `pip install -e '.[ray]'`.

Each call builds its own model from its scenario, so nothing is shared between runs and both
backends give the same result for the same task.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing as mp
import signal
import socket
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Callable, Iterator, Sequence

from cell.errors import CellError, ScenarioError

BACKENDS = ("local", "ray")
RAY_INSTALL = "pip install 'workcell[ray]' (or pip install -e '.[ray]' in a checkout)"
# Ray's shared-memory object store for a local Ray, bytes: the results are reports of a few
# hundred kB; Ray's floor is 75 MB and its default (30 % of RAM) would take memory others need.
RAY_OBJECT_STORE_BYTES = 150 * 1024 * 1024
# How long to try a TCP connection to --address before saying it cannot be reached, s (Ray's own
# client keeps retrying for minutes).
CONNECT_TIMEOUT_S = 5.0
# The signals that stop a batch: blocked while the local pool's workers fork, each worker's own.
STOP_SIGNALS = frozenset({signal.SIGTERM, signal.SIGINT})
# How long to wait for a worker process told to stop (SIGTERM) to exit, s.
WORKER_JOIN_TIMEOUT_S = 5.0


class WorkerLost(CellError):
    """A worker died while running a task (killed by the system, e.g. out of memory, or crashed):
    the tasks not finished have no result."""


def check_backend(backend: str, address: str | None) -> None:
    """CellError for an unknown backend, an --address without Ray or that cannot be reached, or
    Ray not installed."""
    if backend not in BACKENDS:
        raise ScenarioError(f"--backend {backend}: expected one of {', '.join(BACKENDS)}")
    if address is not None and backend != "ray":
        raise ScenarioError(f"--address {address}: expected --backend ray with it (a Ray "
                            "cluster's address)")
    if backend == "ray":
        _ray()
        if address is not None:
            check_address(address)


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ScenarioError(f"--backend ray: Ray is not installed; install it with "
                            f"{RAY_INSTALL}") from None
    return ray


def run_tasks(fn: Callable[[Any], Any], tasks: Sequence[Any], workers: int, *,
              backend: str = "local", address: str | None = None) -> Iterator[Any]:
    """`fn(task)` of every task, yielded as each finishes."""
    if workers < 1:
        raise ScenarioError(f"--workers: expected 1 or more worker processes, got {workers}")
    check_backend(backend, address)
    if not tasks:
        return iter(())
    if backend == "ray":
        return _ray_map(fn, tasks, workers, address)
    return _local_map(fn, tasks, min(workers, len(tasks)))


def _local_map(fn: Callable[[Any], Any], tasks: Sequence[Any], workers: int) -> Iterator[Any]:
    if workers <= 1:
        for t in tasks:
            yield fn(t)
        return
    ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")
    # The workers fork in `submit`, with SIGTERM and SIGINT blocked: one that came before a
    # worker's initializer set its own handlers would find the parent's (a KeyboardInterrupt).
    # The parent takes a signal that came meanwhile when its mask is restored.
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    try:
        pool = cf.ProcessPoolExecutor(workers, mp_context=ctx, initializer=_worker_signals)
        futures = [pool.submit(fn, t) for t in tasks]
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
    try:
        for done, future in enumerate(cf.as_completed(futures)):
            try:
                result = future.result()
            except BrokenProcessPool:
                raise WorkerLost(f"a worker process died (killed by the system, e.g. out of "
                                 f"memory, or crashed) with {len(tasks) - done} of {len(tasks)} "
                                 "runs unfinished") from None
            yield result
    except BaseException:   # also Ctrl-C, or a caller that stops early: no worker goes on
        procs = list((getattr(pool, "_processes", None) or {}).values())   # shutdown drops it
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in procs:
            proc.terminate()
        for proc in procs:
            proc.join(WORKER_JOIN_TIMEOUT_S)
            if proc.is_alive():   # deaf to SIGTERM or slow on a loaded machine
                proc.kill()
                proc.join()
        raise
    pool.shutdown(wait=True)


def _worker_signals() -> None:
    """A pool worker's signals: SIGTERM stops it (a forked worker inherits the sweep's handler,
    which turns SIGTERM into KeyboardInterrupt: the pool's task loop would catch that as the task's
    error and the worker would live on), and Ctrl-C, which the terminal sends to the whole process
    group, is left to the parent, which stops the workers itself."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)


def _ray_map(fn: Callable[[Any], Any], tasks: Sequence[Any], workers: int,
             address: str | None) -> Iterator[Any]:
    ray = _ray()
    started = False
    if not ray.is_initialized():
        _ray_init(ray, workers, address)
        started = True
    pending: list[Any] = []
    try:
        remote = ray.remote(num_cpus=1)(fn)
        pending = [remote.remote(t) for t in tasks]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield _ray_result(ray, done[0])
    finally:
        if started:
            ray.shutdown()
        else:   # a cluster's or the caller's Ray: leave no task of ours running on it
            for ref in pending:
                ray.cancel(ref, force=True)


def _ray_init(ray: Any, workers: int, address: str | None) -> None:
    """Join the cluster at `address`, or start a local Ray of `workers` CPUs."""
    common = {"include_dashboard": False, "log_to_driver": False, "configure_logging": False}
    try:
        if address:
            ray.init(address=address, **common)
        else:
            # "local": a new Ray of its own, even where `ray start` left a cluster running here
            ray.init(address="local", num_cpus=workers,
                     object_store_memory=RAY_OBJECT_STORE_BYTES, **common)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        where = f"--address {address}" if address else "--backend ray"
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise CellError(f"{where}: cannot start or join Ray: {first}") from None


def check_address(address: str) -> None:
    """CellError unless a TCP connection to `host:port` (or `ray://host:port`) opens; other
    forms (`auto`, `local`) are Ray's to resolve."""
    hostport = address.removeprefix("ray://")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit():
        if address in ("auto", "local"):
            return
        raise CellError(f"--address {address}: expected HOST:PORT of a Ray cluster's head "
                        "(e.g. 10.0.0.5:6379), ray://HOST:PORT, or auto")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        raise CellError(f"--address {address}: cannot reach a Ray cluster there "
                        f"({exc.strerror or exc}); start one with `ray start --head`") from None


def _ray_result(ray: Any, ref: Any) -> Any:
    """The task's value; a CellError the task raised is raised here as itself (one line)."""
    try:
        return ray.get(ref)
    except ray.exceptions.RayTaskError as exc:
        cause = getattr(exc, "cause", None)
        if isinstance(cause, CellError):
            raise type(cause)(str(cause)) from None
        raise
    except ray.exceptions.RayError as exc:   # the worker or its node died, not the task's code
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise WorkerLost(f"a Ray worker died ({type(exc).__name__}: {first})") from None
