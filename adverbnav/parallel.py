"""One executor for the package's sweeps: local worker processes or a Ray cluster.

    results = run(fn, items, workers=4, executor="local", on_result=report)

``fn(item)`` runs in a worker (``workers == 1``: in this process) and must be a module-level
function, ``items`` may be a lazy iterator (at most two items per worker are in flight), and
the results come back in the order of ``items`` while ``on_result(item, result)`` is called
as each one finishes. ``setup(*setup_args)`` runs once in every worker before its first item
(load a model once per process); ``teardown()`` runs after the last item when the work ran
in this process. Used by the closed-loop studies, ``eval-seg`` and training-data rendering.
"""

from __future__ import annotations

import os
import sys
import uuid
from collections.abc import Callable, Iterable
from typing import Any

from adverbnav.errors import ConfigError, DependencyNotInstalled

__all__ = ["EXECUTORS", "run"]

EXECUTORS = ("local", "ray")

Setup = Callable[..., None]


def run(
    fn: Callable[[Any], Any],
    items: Iterable[Any],
    *,
    workers: int = 1,
    executor: str = "local",
    setup: Setup | None = None,
    setup_args: tuple = (),
    teardown: Callable[[], None] | None = None,
    on_result: Callable[[Any, Any], None] = lambda item, result: None,
) -> list[Any]:
    """``[fn(item) for item in items]`` on ``workers`` local processes or Ray workers.

    Ray: ``workers <= 0`` uses every CPU of the cluster (``RAY_ADDRESS``, else a local one).
    """
    if executor not in EXECUTORS:
        raise ConfigError(f"Unknown executor '{executor}'; use one of: {', '.join(EXECUTORS)}.")
    if executor == "ray":
        return _run_ray(fn, items, workers, setup, setup_args, on_result)
    if workers < 1:
        raise ConfigError(f"--workers must be a positive number, not {workers}.")
    if workers == 1:
        return _run_inline(fn, items, setup, setup_args, teardown, on_result)
    return _run_processes(fn, items, workers, setup, setup_args, on_result)


def _run_inline(fn, items, setup, setup_args, teardown, on_result) -> list[Any]:
    if setup is not None:
        setup(*setup_args)
    try:
        results = []
        for item in items:
            result = fn(item)
            on_result(item, result)
            results.append(result)
        return results
    finally:
        if teardown is not None:
            teardown()


def _init_process(setup: Setup | None, setup_args: tuple, threads: int) -> None:
    """Worker start: a fair share of the CPU threads each, then the caller's setup."""
    os.environ.setdefault("OMP_NUM_THREADS", str(threads))
    if "torch" in sys.modules:
        import torch

        torch.set_num_threads(threads)
    if setup is not None:
        setup(*setup_args)


def _run_processes(fn, items, workers, setup, setup_args, on_result) -> list[Any]:
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    threads = max(1, (os.cpu_count() or 1) // workers)
    pool = ProcessPoolExecutor(
        max_workers=workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_init_process,
        initargs=(setup, setup_args, threads),
    )
    try:
        return _window(
            items,
            2 * workers,
            lambda item: pool.submit(fn, item),
            lambda pending: wait(pending, return_when=FIRST_COMPLETED)[0],
            lambda future: future.result(),
            on_result,
        )
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _window(
    items: Iterable[Any],
    limit: int,
    submit: Callable[[Any], Any],
    wait_some: Callable[[list], Iterable[Any]],
    result_of: Callable[[Any], Any],
    on_result: Callable[[Any, Any], None],
) -> list[Any]:
    """Keep at most ``limit`` items in flight; the results in the order of ``items``."""
    results: dict[int, Any] = {}
    source = enumerate(items)
    in_flight: dict = {}
    exhausted = False
    while True:
        while not exhausted and len(in_flight) < limit:
            nxt = next(source, None)
            if nxt is None:
                exhausted = True
                break
            in_flight[submit(nxt[1])] = nxt
        if not in_flight:
            break
        for handle in wait_some(list(in_flight)):
            index, item = in_flight.pop(handle)
            results[index] = result_of(handle)
            on_result(item, results[index])
    return [results[i] for i in sorted(results)]


_SET_UP: set[str] = set()


def _ray_call(fn: Callable, setup: Setup | None, setup_args: tuple, token: str, item: Any) -> Any:
    """Run ``setup`` once per Ray worker process and ``run`` call (``token``), then ``fn(item)``."""
    if setup is not None and token not in _SET_UP:
        _init_process(setup, setup_args, 1)
        _SET_UP.add(token)
    return fn(item)


def _run_ray(fn, items, workers, setup, setup_args, on_result) -> list[Any]:
    try:
        import ray
    except ModuleNotFoundError:
        raise DependencyNotInstalled("ray", "ray") from None
    started = not ray.is_initialized()
    if started:
        ray.init(
            address=os.environ.get("RAY_ADDRESS"),
            include_dashboard=False,
            log_to_driver=False,
            logging_level="WARNING",
        )
    try:
        if workers <= 0:
            workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        remote = ray.remote(num_cpus=1)(_ray_call)
        token = uuid.uuid4().hex
        return _window(
            items,
            2 * workers,
            lambda item: remote.remote(fn, setup, setup_args, token, item),
            lambda pending: ray.wait(pending, num_returns=1)[0],
            ray.get,
            on_result,
        )
    finally:
        if started:
            ray.shutdown()
