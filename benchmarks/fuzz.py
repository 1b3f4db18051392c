"""The long fuzz of SensorlessPush-v0: random polygons, paths, options and actions.

    python benchmarks/fuzz.py [--pushes 100000] [--seed 0] [--workers 2] [--json FILE]
    python benchmarks/fuzz.py --units 0:10 --json a.json; ... --units 10:20 --json b.json
    python benchmarks/fuzz.py --merge a.json b.json [--json all.json]
    python benchmarks/fuzz.py --physics quasistatic --pushes 2000 --push-timeout 60

The run is cut into units of ``--chunk`` pushes, unit k fuzzing with seed ``seed + k``, so a long
run can be made in pieces (``--units FIRST:STOP``, e.g. one session each) and merged after:
the merged figures are those of the whole run (wall time summed).

Prints pushes, exceptions (with their tracebacks), non-finite values, observations outside the
space, the largest overlap of the pusher with the object after a push, and pushes per second.
Exits 1 if anything went wrong. The checks are those of :func:`push_env.fuzz.fuzz`; each worker
process fuzzes its own share with its own seed (``seed + worker``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from experiments.provenance import KEYS, provenance, stamp
from push_env.fuzz import MAX_OVERLAP, FuzzReport, fuzz

REPO = Path(__file__).resolve().parents[1]


def _one(args: tuple[int, int, str, float | None]) -> FuzzReport:
    pushes, seed, physics, push_timeout = args
    return fuzz(pushes, seed=seed, physics=physics, push_timeout=push_timeout)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--pushes", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--chunk", type=int, default=5_000, help="pushes per work unit")
    ap.add_argument("--json", default=None, help="write the figures to this file")
    ap.add_argument("--units", default=None, help="FIRST:STOP: only these units of the run")
    ap.add_argument("--merge", nargs="+", default=None, help="JSON files of pieces of one run")
    ap.add_argument("--physics", choices=("pymunk", "quasistatic"), default="pymunk")
    ap.add_argument(
        "--push-timeout", type=float, default=None, help="[s] a longer push is a failure (a hang)"
    )
    args = ap.parse_args(argv)
    if args.merge:
        return _merge(args.merge, args.json)
    units = []
    left, k = args.pushes, 0
    while left > 0:
        units.append((min(args.chunk, left), args.seed + k, args.physics, args.push_timeout))
        left -= args.chunk
        k += 1
    if args.units:
        try:
            first, stop = (int(v) for v in args.units.split(":"))
        except ValueError:
            ap.error(f"--units must be FIRST:STOP, got {args.units!r}")
        if not 0 <= first < stop <= len(units):
            ap.error(f"--units {args.units!r}: the run has units 0:{len(units)}")
        units = units[first:stop]
        args.pushes = sum(u[0] for u in units)
    t0 = time.perf_counter()
    total = FuzzReport()
    from tqdm import tqdm

    with ProcessPoolExecutor(args.workers) as pool, tqdm(total=args.pushes, unit="push") as bar:
        for rep in pool.map(_one, units):
            total.pushes += rep.pushes
            total.episodes += rep.episodes
            total.rejected_tasks += rep.rejected_tasks
            total.exceptions += rep.exceptions
            total.non_finite += rep.non_finite
            total.outside_space += rep.outside_space
            if rep.max_overlap > total.max_overlap:
                total.max_overlap, total.deepest = rep.max_overlap, rep.deepest
            bar.update(rep.pushes)
    total.wall_s = time.perf_counter() - t0
    for exc in total.exceptions[:5]:
        print(exc, file=sys.stderr)
    print(f"fuzz (seed {args.seed}, {args.workers} workers, {args.physics}): {total.summary()}")
    print(f"overlap bound {1e3 * MAX_OVERLAP:.1f} mm: {'ok' if total.ok else 'FAILED'}")
    if args.json:
        figures = {
            "pushes": total.pushes,
            "episodes": total.episodes,
            "rejected_tasks": total.rejected_tasks,
            "exceptions": len(total.exceptions),
            "non_finite": total.non_finite,
            "outside_space": total.outside_space,
            "max_overlap_m": total.max_overlap,
            "wall_s": total.wall_s,
            "pushes_per_s": total.pushes_per_s,
            "workers": args.workers,
            "seed": args.seed,
            "units": units,
            "deepest": total.deepest,
            "command": " ".join(
                ["python benchmarks/fuzz.py", *(argv if argv is not None else sys.argv[1:])]
            ),
        }
        figures = stamp(figures, provenance(REPO))  # the tree that ran it
        with open(args.json, "w") as fh:
            json.dump(figures, fh, indent=1)
            fh.write("\n")
    return 0 if total.ok else 1


def _merge(files: list[str], out: str | None) -> int:
    """Figures of one run from the JSON of its pieces (units must not repeat)."""
    docs = [json.loads(open(f).read()) for f in files]
    units = [tuple(u) for d in docs for u in d["units"]]
    if len(set(units)) != len(units):
        print(f"--merge: the pieces repeat units: {sorted(units)}", file=sys.stderr)
        return 2
    trees = {json.dumps({k: d.get(k) for k in KEYS}, sort_keys=True) for d in docs}
    if len(trees) != 1:
        print("--merge: the pieces come from different trees (commit, dirty, versions)",
              file=sys.stderr)  # fmt: skip
        return 2
    total: dict = {"units": sorted(units, key=lambda u: u[1]), "pieces": files}
    total["command"] = " ".join(["python benchmarks/fuzz.py --merge", *files]
                                + (["--json", out] if out else []))  # fmt: skip
    for key in ("pushes", "episodes", "rejected_tasks", "exceptions", "non_finite"):
        total[key] = sum(d[key] for d in docs)
    total["outside_space"] = sum(d["outside_space"] for d in docs)
    total["wall_s"] = sum(d["wall_s"] for d in docs)
    deepest = max(docs, key=lambda d: d["max_overlap_m"])
    total["max_overlap_m"] = deepest["max_overlap_m"]
    total["deepest"] = deepest["deepest"]
    ok = (
        total["exceptions"] == 0
        and total["non_finite"] == 0
        and total["outside_space"] == 0
        and total["max_overlap_m"] <= MAX_OVERLAP
    )
    print(
        f"fuzz, {len(files)} pieces: {total['pushes']} pushes in {total['episodes']} episodes, "
        f"{total['exceptions']} exceptions, {total['non_finite']} non-finite, "
        f"{total['outside_space']} outside the space, max overlap "
        f"{1e3 * total['max_overlap_m']:.3f} mm; overlap bound {1e3 * MAX_OVERLAP:.1f} mm: "
        f"{'ok' if ok else 'FAILED'}"
    )
    if out:
        found = {k: docs[0][k] for k in KEYS if k in docs[0]}
        total = stamp(total, found) if found else total  # the pieces' tree, which they share
        with open(out, "w") as fh:
            json.dump(total, fh, indent=1)
            fh.write("\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
