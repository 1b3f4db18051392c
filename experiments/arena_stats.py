"""The arena's statistics, computed with rliable (the ``arena`` extra) from the per-episode
final errors that ``compare`` keeps: IQM with stratified-bootstrap intervals, performance
profiles, probability of improvement.

rliable's scores are "higher is better"; ours are final errors [m], lower is better. Each
statistic handles the direction as follows:

- **IQM** (``rliable.metrics.aggregate_iqm``, the 25 % trimmed mean) is computed on the
  errors directly: trimming is symmetric, so IQM(-e) = -IQM(e) and nothing needs negating;
- **performance profiles** are tau-profiles on the error directly: the share of runs whose
  final error is <= tau (``rliable.library.create_performance_profile`` with a custom profile
  function), tau log-spaced from 5 mm to 1 m;
- **probability of improvement** (``rliable.metrics.probability_of_improvement``) is given
  the *negated* errors, so that P(X > Y) reads P(X's final error < Y's), ties counted 1/2.

The score matrices are (runs x 1): one task per cell. For a planner the runs are its episodes;
for a learned agent every (training seed, episode) pair is a run, so several model zips of an
agent (several training seeds) pool into one matrix.

rliable 1.2 draws its bootstrap indices from numpy's *global* generator (``np.random.choice``)
and ignores the ``random_state`` it takes, so every bootstrap here runs inside :func:`seeded`:
the global generator is seeded with ``seed`` and restored afterwards. The intervals are then a
function of the errors, ``reps`` and ``seed`` only, bit for bit.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np

ARENA_EXTRA = "arena"  # the pip extra that installs rliable
TAUS = tuple(float(t) for t in np.geomspace(0.005, 1.0, 24))  # [m] profile thresholds
REPS = 2000  # bootstrap replications of every interval (rliable's default for profiles)
SEED = 0  # seed of numpy's global generator during each bootstrap
CONFIDENCE = 0.95  # [-] coverage of every interval
METHOD = "percentile"  # rliable's interval method
PROFILE = "share of runs with final error <= tau (errors used directly)"
IMPROVEMENT = "P(X's final error < Y's), ties 1/2 (rliable on negated errors)"


def installed() -> bool:
    """Whether rliable (and its bootstrap, arch) can be imported here."""
    try:
        import rliable.library  # noqa: F401
        import rliable.metrics  # noqa: F401
    except ImportError:
        return False
    return True


@contextmanager
def seeded(seed: int) -> Iterator[None]:
    """numpy's global generator seeded with ``seed`` inside, its old state restored after."""
    state = np.random.get_state()  # noqa: NPY002  (rliable draws from the global one)
    np.random.seed(seed)  # noqa: NPY002
    try:
        yield
    finally:
        np.random.set_state(state)  # noqa: NPY002


def score_matrix(errors: Sequence[float] | np.ndarray) -> np.ndarray:
    """The (runs x 1) matrix rliable takes; ValueError for no runs or a non-finite error."""
    x = np.asarray(errors, dtype=float).reshape(-1, 1)
    if x.size == 0:
        raise ValueError("errors must hold at least one run, got none")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"errors must be finite, got {x[~np.isfinite(x)].tolist()}")
    return x


def _check(reps: int) -> None:
    if reps < 1:
        raise ValueError(f"reps must be at least 1, got {reps}")


def _draws(sizes: Sequence[int], reps: int, seed: int) -> list[np.ndarray]:
    """The bootstrap indices rliable draws for samples of ``sizes`` (one ``(reps, n)`` array
    each): every replication draws ``np.random.choice(n, (n, 1))`` for each sample in turn from
    the global generator seeded with ``seed``, exactly as ``rliable.library``'s stratified
    bootstraps do, so the intervals below are rliable's bit for bit."""
    with seeded(seed):
        if len(set(sizes)) == 1:  # the same draws, all in one call
            n = sizes[0]
            both = np.random.choice(n, (reps, len(sizes), n), replace=True)  # noqa: NPY002
            return [both[:, i] for i in range(len(sizes))]
        out = [np.empty((reps, n), dtype=np.int64) for n in sizes]
        for r in range(reps):
            for a, n in zip(out, sizes, strict=True):
                a[r] = np.random.choice(n, (n, 1), replace=True)[:, 0]  # noqa: NPY002
    return out


def _interval(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The :data:`CONFIDENCE` percentile interval of the replications ``values`` (reps, k), as
    ``arch``'s ``conf_int(method="percentile")`` takes it (column by column)."""
    alpha = 100 * (1.0 - CONFIDENCE) / 2
    bounds = [np.percentile(values[:, i], [alpha, 100 - alpha]) for i in range(values.shape[1])]
    lo, hi = np.array(bounds).T
    return lo, hi


def _trimmed_mean(samples: np.ndarray) -> np.ndarray:
    """rliable's IQM (``scipy.stats.trim_mean``, 25 %) of each row of ``samples``."""
    from scipy.stats import trim_mean

    return trim_mean(samples, 0.25, axis=1)


def iqm(
    errors: Sequence[float] | np.ndarray, *, reps: int = REPS, seed: int = SEED
) -> dict[str, float]:
    """IQM of ``errors`` and its stratified-bootstrap interval: ``point``, ``lo``, ``hi``
    (``rliable.library.get_interval_estimates`` with ``rliable.metrics.aggregate_iqm``,
    computed on all replications at once)."""
    _check(reps)
    x = score_matrix(errors)[:, 0]
    (idx,) = _draws([len(x)], reps, seed)
    lo, hi = _interval(_trimmed_mean(x[idx])[:, None])
    return {"point": float(_trimmed_mean(x[None])[0]), "lo": float(lo[0]), "hi": float(hi[0])}


def _share_within(scores: np.ndarray, taus: Sequence[float]) -> np.ndarray:
    """The share of each row of ``scores`` (reps, n) that is <= each tau: (reps, len(taus))."""
    return (scores[:, :, None] <= np.asarray(taus, dtype=float)).mean(axis=1)


def profile(
    errors: Sequence[float] | np.ndarray,
    taus: Sequence[float] = TAUS,
    *,
    reps: int = REPS,
    seed: int = SEED,
) -> dict[str, list[float]]:
    """The share of runs with final error <= tau for every tau, and its bootstrap interval:
    ``share``, ``lo``, ``hi`` (one value per tau; ``rliable.library.create_performance_profile``
    with this profile function, computed on all replications at once)."""
    _check(reps)
    x = score_matrix(errors)[:, 0]
    (idx,) = _draws([len(x)], reps, seed)
    lo, hi = _interval(_share_within(x[idx], taus))
    share = _share_within(x[None], taus)[0]
    return {
        "share": [float(v) for v in share],
        "lo": [float(v) for v in lo],
        "hi": [float(v) for v in hi],
    }


def _p_closer(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """P(X > Y) of each row pair of scores x (reps, nx), y (reps, ny), ties 1/2: the
    Mann-Whitney U over nx * ny that ``rliable.metrics.probability_of_improvement`` takes."""
    above = (x[:, :, None] > y[:, None, :]).sum(axis=(1, 2))
    ties = (x[:, :, None] == y[:, None, :]).sum(axis=(1, 2))
    return (above + 0.5 * ties) / (x.shape[1] * y.shape[1])


def improvement(
    errors_x: Sequence[float] | np.ndarray,
    errors_y: Sequence[float] | np.ndarray,
    *,
    reps: int = REPS,
    seed: int = SEED,
) -> dict[str, float]:
    """Probability that X ends closer than Y (:data:`IMPROVEMENT`) and its interval (X and Y
    resampled independently, stratified): ``point``, ``lo``, ``hi`` (rliable's, computed on
    all replications at once)."""
    _check(reps)
    x, y = -score_matrix(errors_x)[:, 0], -score_matrix(errors_y)[:, 0]
    ix, iy = _draws([len(x), len(y)], reps, seed)
    lo, hi = _interval(_p_closer(x[ix], y[iy])[:, None])
    point = 0.5 if np.array_equal(x, y) else float(_p_closer(x[None], y[None])[0])
    return {"point": point, "lo": float(lo[0]), "hi": float(hi[0])}


def settings(reps: int = REPS, seed: int = SEED) -> dict[str, Any]:
    """What the statistics of a document were made with (stored beside them)."""
    from importlib import metadata

    return {
        "library": f"rliable {metadata.version('rliable')}",
        "reps": reps,
        "seed": seed,
        "method": METHOD,
        "confidence": CONFIDENCE,
        "aggregate": "IQM of final error [m] (25 % trimmed mean, rliable.metrics.aggregate_iqm)",
        "profile": PROFILE,
        "improvement": IMPROVEMENT,
        "taus_m": list(TAUS),
        "runs": "planners: episodes; learned agents: training seeds x episodes",
    }


GROUP = ("task", "observation", "randomize", "physics")  # rows run on the same episodes


def group_key(row: dict[str, Any]) -> tuple[Any, ...]:
    """The rows that ran on the same episodes: :data:`GROUP` of the row."""
    return tuple(row.get(k) for k in GROUP)


def with_statistics(
    rows: Sequence[dict[str, Any]],
    *,
    reps: int = REPS,
    seed: int = SEED,
    progress: bool = False,
) -> dict[str, Any]:
    """The arena document of ``rows`` (``compare``'s): each row with ``iqm`` (of the final
    error) and ``profile``; ``improvement``: for each learned row, the probability that it
    ends closer than the best planner of its group (the planner of lowest IQM, ``random``
    included); ``statistics``: :func:`settings`. Every bootstrap uses ``seed`` afresh, so a
    row's numbers do not depend on the other rows."""
    from tqdm.auto import tqdm

    out = []
    for row in tqdm(rows, desc="statistics", disable=not progress, leave=False):
        errors = row["per_episode"]["final_error_m"]
        stats = {
            "iqm": {"final_error_m": iqm(errors, reps=reps, seed=seed)},
            "profile": profile(errors, reps=reps, seed=seed),
        }
        if len(row.get("training_runs", [])) > 1:
            stats["iqm_per_seed"] = per_seed(row, reps=reps, seed=seed)
        out.append({**row, **stats})
    best: dict[tuple[Any, ...], dict[str, Any]] = {}
    for row in out:
        key = group_key(row)
        if row["kind"] == "planner" and (
            key not in best
            or row["iqm"]["final_error_m"]["point"] < best[key]["iqm"]["final_error_m"]["point"]
        ):
            best[key] = row
    improvements = []
    for row in out:
        planner = best.get(group_key(row))
        if row["kind"] != "learned" or planner is None:
            continue
        p = improvement(
            row["per_episode"]["final_error_m"],
            planner["per_episode"]["final_error_m"],
            reps=reps,
            seed=seed,
        )
        improvements.append(
            {
                **dict(zip(GROUP, group_key(row), strict=True)),
                "agent": row["agent"],
                "training_seeds": len(row["training_runs"]),
                "best_planner": planner["agent"],
                "probability": p,
            }
        )
    return {"rows": out, "improvement": improvements, "statistics": settings(reps, seed)}


def per_seed(row: dict[str, Any], *, reps: int = REPS, seed: int = SEED) -> list[dict[str, Any]]:
    """The IQM of each training seed's episodes of a pooled row (the spread between training
    runs, which the pooled interval mixes with the spread between episodes)."""
    errors = np.asarray(row["per_episode"]["final_error_m"], dtype=float)
    seeds = row["per_episode"]["training_seed"]
    out = []
    for run in row["training_runs"]:
        mask = np.array([s == run["training_seed"] for s in seeds])
        out.append(
            {
                "training_seed": run["training_seed"],
                "agent": run["agent"],
                "final_error_m": iqm(errors[mask], reps=reps, seed=seed),
            }
        )
    return out


def format_iqm(doc: dict[str, Any]) -> str:
    """The document's statistics as a Markdown table: IQM of the final error [95% bootstrap
    interval] per row, the runs it is over, and a learned row's probability of ending closer
    than the best planner of its group."""
    p_of = {
        (*(i[k] for k in GROUP), i["agent"]): i["probability"] for i in doc.get("improvement", [])
    }
    lines = [
        "| task | obs | randomize | physics | policy | runs | IQM final error m | "
        "P(closer than best planner) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in doc["rows"]:
        q = r["iqm"]["final_error_m"]
        n = len(r["training_runs"])
        runs = f"{n} seed{'s' * (n != 1)} x {r['episodes']} ep" if n else f"{r['episodes']} ep"
        p = p_of.get((*group_key(r), r["agent"]))
        pi = "" if p is None else f"{p['point']:.2f} [{p['lo']:.2f}, {p['hi']:.2f}]"
        lines.append(
            f"| {r['task']} | {r['observation']} | {r.get('randomize')} | {r.get('physics')} | "
            f"{r['agent']} | {runs} | {q['point']:.3f} [{q['lo']:.3f}, {q['hi']:.3f}] | {pi} |"
        )
    return "\n".join(lines)
