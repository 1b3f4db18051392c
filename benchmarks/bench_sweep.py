"""Throughput of the sweep layer (experiments.sweep): units per second, local vs Ray.

    python benchmarks/bench_sweep.py [--policy analytic] [--episodes 64] [--workers 2] [--tiny 2000]

- *episodes*: the same episode units of ``--policy`` (default task, seeds 0..N-1) on the local
  backend with 1 and ``--workers`` processes and on a local Ray with ``--workers`` CPUs;
- *tiny units*: ``--tiny`` units that do almost nothing, to measure the per-unit overhead of each
  backend (scheduling, pickling, result transfer);
- a throughput model for N cores: ``rate(N) = min(N / t_unit, 1 / t_driver)``, with ``t_unit``
  the core-seconds per episode measured on Ray (its overhead included) and ``t_driver`` the
  driver's time per unit (it submits and collects every unit), from the tiny units.
"""

from __future__ import annotations

import argparse
import time

from experiments.evaluation import episode_units, run_episode_unit
from experiments.sweep import run_units


def _tiny(unit: int) -> int:
    """A unit that does nothing: its wall time is the backend's overhead."""
    return unit + 1


def _rate(fn, units, **kw) -> tuple[float, float]:
    """(units per second, seconds) of one sweep."""
    t0 = time.perf_counter()
    run_units(fn, units, progress=False, **kw)
    dt = time.perf_counter() - t0
    return len(units) / dt, dt


def main() -> None:
    """Measure and print the figures and the model."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="analytic", help="a registered policy (default analytic)")
    ap.add_argument("--episodes", type=int, default=64)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--tiny", type=int, default=2000)
    args = ap.parse_args()
    import ray

    units = episode_units(args.policy, {}, range(args.episodes))
    tiny = list(range(args.tiny))
    w = args.workers
    run_episode_unit(units[0])  # warm the driver's caches (the local workers fork from it)
    rows = []
    for label, kw in (
        ("local, 1 process", {"workers": 1}),
        (f"local, {w} processes", {"workers": w}),
    ):
        rows.append((label, *_rate(run_episode_unit, units, **kw), *_rate(_tiny, tiny, **kw)))
    t0 = time.perf_counter()
    ray.init(num_cpus=w, include_dashboard=False, log_to_driver=False)
    init_s = time.perf_counter() - t0
    _rate(_tiny, list(range(4 * w)), backend="ray")  # start the Ray workers
    run_units(run_episode_unit, units[:w], backend="ray", workers=w, progress=False)  # warm
    rows.append(
        (
            f"ray, {w} CPUs",
            *_rate(run_episode_unit, units, backend="ray", workers=w),
            *_rate(_tiny, tiny, backend="ray", workers=w),
        )
    )
    ray.shutdown()
    print(f"{args.episodes} {args.policy} episodes (default task), {args.tiny} tiny units")
    print("| backend | episodes/s | episodes s | tiny units/s | overhead per unit ms |")
    print("|---|---|---|---|---|")
    for label, er, es, tr, ts in rows:
        print(f"| {label} | {er:.2f} | {es:.1f} | {tr:.0f} | {1e3 * ts / args.tiny:.2f} |")
    print(f"ray.init (local, {w} CPUs): {init_s:.1f} s")
    t_unit = w / rows[2][1]  # core-seconds per episode on Ray, its overhead included
    driver_s = rows[2][4] / args.tiny  # the driver's time per unit on Ray (tiny units)
    print(
        f"\nmodel: rate(N cores) = min(N / {t_unit:.3f} s, 1 / {driver_s * 1e3:.2f} ms) "
        "(core-seconds per episode on Ray; the driver's time per unit)"
    )
    for n in (2, 8, 64, 256):
        cores, cap = n / t_unit, 1.0 / driver_s
        print(
            f"  {n:>4} cores: {min(cores, cap):7.1f} episodes/s "
            f"(cores {cores:.1f}, driver {cap:.0f})"
        )


if __name__ == "__main__":
    main()
