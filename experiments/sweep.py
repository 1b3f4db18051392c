"""One execution layer for every sweep: units of work on local processes or on Ray.

A sweep is a list of *units*: frozen, picklable descriptions of one piece of work (a task's
keywords, a policy name, a seed, ...). ``fn(unit)`` must be a pure function of the unit, so the
results are the same whichever backend and however many workers ran them; they come back in the
units' order::

    from experiments.sweep import run_units

    results = run_units(run_one, units, backend="local", workers=2)   # or backend="ray"

- ``backend="local"``: worker processes (:class:`~concurrent.futures.ProcessPoolExecutor`);
  ``workers=1`` runs in this process.
- ``backend="ray"``: one ``ray.remote`` task per unit, on the cluster at ``address``
  (``ray start --head`` on one machine, ``ray start --address=HEAD:6379`` on the others) or,
  without one, on a local Ray with ``num_cpus=workers`` (needs the ``ray`` extra).

Results stream back under a tqdm bar. A unit that raises is run once more; one that fails
twice is reported by name in :class:`SweepFailed`, raised after every other unit has finished
(its ``results`` keep theirs). On Ctrl-C, :class:`SweepInterrupted` carries the results gathered
so far, so a command can still write them. ``fn`` must be importable by the workers (a module
level function of an installed module).
"""

from __future__ import annotations

import importlib.util
import traceback
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

__all__ = [
    "BACKENDS",
    "RAY_EXTRA",
    "SweepFailed",
    "SweepInterrupted",
    "iter_units",
    "ray_installed",
    "run_units",
    "unit_name",
]

BACKENDS = ("local", "ray")
RAY_EXTRA = "ray"  # the pip extra that installs Ray (pyproject.toml)
ATTEMPTS = 2  # a failed unit is run once more, then reported


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a sweep: ``results`` has one entry per unit, None where it had not
    finished; ``done`` the indices of the finished units."""

    def __init__(self, results: list[Any], done: set[int]) -> None:
        super().__init__(f"sweep interrupted after {len(done)} of {len(results)} units")
        self.results = results
        self.done = done


class SweepFailed(RuntimeError):
    """Units that failed twice: ``failures`` maps each one's name to its last error;
    ``results`` holds every unit's result (None for the failed ones)."""

    def __init__(self, failures: dict[str, str], results: list[Any]) -> None:
        lines = "\n".join(
            f"  {name}: {err.strip().splitlines()[-1]}" for name, err in failures.items()
        )
        super().__init__(f"{len(failures)} of {len(results)} units failed twice:\n{lines}")
        self.failures = failures
        self.results = results


def unit_name(unit: Any) -> str:
    """How a unit is named in errors: its ``name`` attribute, or its repr."""
    name = getattr(unit, "name", None)
    return name if isinstance(name, str) else repr(unit)


def ray_installed() -> bool:
    """Whether Ray is importable (the ``ray`` extra), without importing it."""
    return importlib.util.find_spec("ray") is not None


def _attempt(fn: Callable[[Any], Any], unit: Any) -> tuple[bool, Any]:
    """``(True, fn(unit))``, or ``(False, traceback text)`` if it raised an Exception."""
    try:
        return True, fn(unit)
    except Exception:  # a unit's failure is data; KeyboardInterrupt is not caught
        return False, traceback.format_exc()


class _Serial:
    """In this process, in the units' order."""

    in_flight = 1  # units submitted ahead of the results (bounds the driver's bookkeeping)

    def __init__(self, fn: Callable) -> None:
        self.fn = fn
        self.queue: deque[tuple[int, Any]] = deque()

    def submit(self, i: int, unit: Any) -> None:
        self.queue.append((i, unit))

    def pending(self) -> int:
        return len(self.queue)

    def finished(self) -> list[tuple[int, bool, Any]]:
        i, unit = self.queue.popleft()
        return [(i, *_attempt(self.fn, unit))]

    def close(self) -> None:
        self.queue.clear()


class _Pool(_Serial):
    """Worker processes of a :class:`ProcessPoolExecutor`."""

    def __init__(self, fn: Callable, workers: int) -> None:
        self.fn = fn
        self.pool = ProcessPoolExecutor(max_workers=workers)
        self.futures: dict[Future, int] = {}
        self.in_flight = 4 * workers

    def submit(self, i: int, unit: Any) -> None:
        self.futures[self.pool.submit(_attempt, self.fn, unit)] = i

    def pending(self) -> int:
        return len(self.futures)

    def finished(self) -> list[tuple[int, bool, Any]]:
        done, _ = wait(self.futures, return_when=FIRST_COMPLETED)
        return [(self.futures.pop(f), *f.result()) for f in done]

    def close(self) -> None:
        self.pool.shutdown(wait=not self.futures, cancel_futures=True)


class _Ray(_Serial):
    """One ``ray.remote`` task per unit, on the cluster at ``address`` or a local Ray."""

    def __init__(self, fn: Callable, workers: int, address: str | None) -> None:
        import ray

        if not ray.is_initialized():
            if address is not None:
                ray.init(address=address, log_to_driver=False)
            else:
                ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
        self.ray = ray
        self.fn = fn
        # max_retries: a task whose worker process died runs again (exceptions are ours)
        self.remote = ray.remote(_attempt).options(max_retries=1)
        self.refs: dict[Any, int] = {}
        self.in_flight = 4 * max(int(ray.cluster_resources().get("CPU", workers)), 1)

    def submit(self, i: int, unit: Any) -> None:
        self.refs[self.remote.remote(self.fn, unit)] = i

    def pending(self) -> int:
        return len(self.refs)

    def finished(self) -> list[tuple[int, bool, Any]]:
        ray = self.ray
        ready, _ = ray.wait(list(self.refs), num_returns=1)
        more, _ = ray.wait(list(self.refs), num_returns=len(self.refs), timeout=0)
        out = []
        for ref in dict.fromkeys([*ready, *more]):
            i = self.refs.pop(ref)
            try:
                out.append((i, *ray.get(ref)))
            except Exception:  # the task itself was lost (its worker died twice)
                out.append((i, False, traceback.format_exc()))
        return out

    def close(self) -> None:
        for ref in self.refs:
            self.ray.cancel(ref, force=True)
        self.refs.clear()


def iter_units(
    fn: Callable[[Any], Any],
    units: Sequence[Any],
    *,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
) -> Iterator[tuple[int, Any]]:
    """``(index, result)`` of each unit as it finishes (in any order). A unit that raised runs
    once more; the units that failed twice yield nothing and are named by the
    :class:`SweepFailed` raised once every other unit has finished."""
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {list(BACKENDS)}, got {backend!r}")
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    if backend == "local" and address is not None:
        raise ValueError("address is for backend='ray' (an existing Ray cluster)")
    units = list(units)
    if backend == "ray":
        runner: _Serial = _Ray(fn, workers, address)
    else:
        runner = _Serial(fn) if workers == 1 else _Pool(fn, workers)
    attempts = [0] * len(units)
    failures: dict[int, str] = {}
    todo = deque(range(len(units)))  # submitted a window at a time; a retry goes first
    try:
        while todo or runner.pending():
            while todo and runner.pending() < runner.in_flight:
                i = todo.popleft()
                runner.submit(i, units[i])
            for i, ok, out in runner.finished():
                attempts[i] += 1
                if ok:
                    yield i, out
                elif attempts[i] < ATTEMPTS:
                    todo.appendleft(i)
                else:
                    failures[i] = out
    finally:
        runner.close()
    if failures:
        named = {unit_name(units[i]): failures[i] for i in sorted(failures)}
        raise SweepFailed(named, [None] * len(units))


def run_units(
    fn: Callable[[Any], Any],
    units: Sequence[Any],
    *,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
    progress: bool = True,
    desc: str = "units",
) -> list[Any]:
    """``[fn(u) for u in units]`` on ``backend`` with ``workers`` (see the module docstring),
    with a progress bar. :class:`SweepFailed` names the units that failed twice (after the
    others finished); :class:`SweepInterrupted` carries the partial results on Ctrl-C."""
    from tqdm.auto import tqdm

    units = list(units)
    results: list[Any] = [None] * len(units)
    done: set[int] = set()
    bar = tqdm(total=len(units), desc=desc, unit="unit", disable=not progress, leave=False)
    try:
        for i, out in iter_units(fn, units, backend=backend, workers=workers, address=address):
            results[i] = out
            done.add(i)
            bar.update()
    except SweepFailed as exc:
        exc.results = results
        raise
    except KeyboardInterrupt as exc:
        raise SweepInterrupted(results, done) from exc
    finally:
        bar.close()
    return results
