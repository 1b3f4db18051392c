"""The arena's statistics (experiments.arena_stats, rliable) on small hand-made arrays, and the
committed performance-profile figure against its JSON."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rliable")

from experiments import arena_stats as A  # noqa: E402
from experiments.report import arena, documents, manifest  # noqa: E402
from experiments.report.tables import Results  # noqa: E402

# ruff: noqa: NPY002  (the global generator is what rliable 1.2 draws from: the point here)

ROOT = manifest.ROOT
ERRORS = np.random.default_rng(3).lognormal(-2.0, 1.0, size=20)  # [m] a made-up cell


def test_iqm_is_the_interquartile_mean_computed_by_hand() -> None:
    errors = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 100.0]
    out = A.iqm(errors, reps=200)
    assert out["point"] == pytest.approx((2 + 3 + 4 + 5) / 4)  # the middle half; mean is 15.1
    # the interval against an independent percentile bootstrap of the 25 % trimmed mean (10^5
    # resamples): within a tenth of its width (rliable's 2000 differ by ~2 %)
    from scipy.stats import trim_mean

    resampled = ERRORS[np.random.default_rng(0).integers(0, len(ERRORS), (100_000, len(ERRORS)))]
    ref = np.percentile(trim_mean(resampled, 0.25, axis=1), [2.5, 97.5])
    got = A.iqm(ERRORS)
    assert got["point"] == pytest.approx(trim_mean(ERRORS, 0.25))
    assert np.abs([got["lo"], got["hi"]] - ref).max() <= 0.1 * (ref[1] - ref[0]), (got, ref)


def test_bootstraps_are_deterministic_and_leave_the_global_generator_alone() -> None:
    np.random.seed(123)
    before = np.random.get_state()[1].copy()
    first = (A.iqm(ERRORS), A.profile(ERRORS), A.improvement(ERRORS, ERRORS + 0.01, reps=300))
    assert np.array_equal(np.random.get_state()[1], before)
    np.random.seed(7)  # another global state: rliable 1.2 draws from it, unless seeded
    again = (A.iqm(ERRORS), A.profile(ERRORS), A.improvement(ERRORS, ERRORS + 0.01, reps=300))
    assert again == first
    assert A.iqm(ERRORS, seed=1) != first[0]  # the seed is what fixes the interval


def _rliable(score_dict: dict, func, reps: int, seed: int) -> tuple:
    """rliable's own stratified bootstrap (``get_interval_estimates``), seeded as A's are."""
    from rliable import library

    with A.seeded(seed):
        return library.get_interval_estimates(
            score_dict, func, method=A.METHOD, reps=reps, confidence_interval_size=A.CONFIDENCE
        )


@pytest.mark.parametrize(("n", "m"), [(20, 20), (7, 13), (60, 20), (1, 3)])
def test_the_vectorized_statistics_are_rliables_bit_for_bit(n: int, m: int) -> None:
    """IQM, profile and probability of improvement computed on every replication at once equal
    rliable's loop over replications exactly, so ``compare``'s intervals are unchanged."""
    from rliable import metrics

    rng = np.random.default_rng(n * m)
    x, y = rng.lognormal(-2.0, 1.0, n).round(3), rng.lognormal(-2.0, 1.0, m).round(3)
    reps, seed = 300, 5
    point, ci = _rliable({"x": x[:, None]}, lambda s: np.array([metrics.aggregate_iqm(s)]),
                         reps, seed)  # fmt: skip
    assert A.iqm(x, reps=reps, seed=seed) == {
        "point": float(point["x"][0]), "lo": float(ci["x"][0, 0]), "hi": float(ci["x"][1, 0])
    }  # fmt: skip
    share = lambda s: np.array([np.mean(s <= t) for t in A.TAUS])  # noqa: E731
    point, ci = _rliable({"x": x[:, None]}, share, reps, seed)
    assert A.profile(x, reps=reps, seed=seed) == {
        "share": point["x"].tolist(), "lo": ci["x"][0].tolist(), "hi": ci["x"][1].tolist()
    }  # fmt: skip
    closer = lambda a, b: np.array([metrics.probability_of_improvement(a, b)])  # noqa: E731
    point, ci = _rliable({"xy": [-x[:, None], -y[:, None]]}, closer, reps, seed)
    assert A.improvement(x, y, reps=reps, seed=seed) == {
        "point": float(point["xy"][0]), "lo": float(ci["xy"][0, 0]), "hi": float(ci["xy"][1, 0])
    }  # fmt: skip


def test_the_profile_is_the_share_within_tau_and_monotone() -> None:
    errors = [0.004, 0.01, 0.1, 2.0]
    out = A.profile(errors, (0.005, 0.05, 1.0, 3.0), reps=200)
    assert out["share"] == [0.25, 0.5, 0.75, 1.0]
    from scipy.stats import binom

    full = A.profile(ERRORS)
    share, lo, hi = (np.asarray(full[k]) for k in ("share", "lo", "hi"))
    assert len(share) == len(A.TAUS) and A.TAUS[0] == 0.005 and A.TAUS[-1] == 1.0
    assert np.all(np.diff(share) >= 0) and np.all(np.diff(lo) >= 0) and np.all(np.diff(hi) >= 0)
    # a bootstrap share of n runs is Binomial(n, share) / n: its percentiles, to one run
    n = len(ERRORS)
    assert np.abs(lo - binom.ppf(0.025, n, share) / n).max() <= 1 / n
    assert np.abs(hi - binom.ppf(0.975, n, share) / n).max() <= 1 / n


def test_probability_of_improvement_means_a_smaller_error() -> None:
    near, far = ERRORS, ERRORS + ERRORS.max()  # every far error exceeds every near one
    assert A.improvement(near, far, reps=100)["point"] == 1.0
    assert A.improvement(far, near, reps=100)["point"] == 0.0
    assert A.improvement(near, near, reps=100)["point"] == 0.5


def test_bad_input_is_a_value_error_naming_it() -> None:
    with pytest.raises(ValueError, match="at least one run"):
        A.iqm([])
    with pytest.raises(ValueError, match="finite"):
        A.profile([0.1, float("nan")])
    with pytest.raises(ValueError, match="reps must be at least 1, got 0"):
        A.iqm(ERRORS, reps=0)


def _row(agent: str, kind: str, errors: np.ndarray, randomize: str = "nominal") -> dict:
    runs = [{"training_seed": 0, "agent": agent}] if kind == "learned" else []
    return {
        "task": "default",
        "observation": "belief",
        "randomize": randomize,
        "physics": "pymunk",
        "agent": agent,
        "kind": kind,
        "training_runs": runs,
        "episodes": len(errors),
        "per_episode": {"final_error_m": list(map(float, errors))},
    }


def test_learned_agents_are_compared_with_the_best_planner_of_their_group() -> None:
    rows = [
        _row("analytic", "planner", ERRORS + 0.5),
        _row("robust", "planner", ERRORS * 0.1),
        _row("learned", "learned", ERRORS),
        _row("analytic", "planner", ERRORS * 0.01, "all"),  # another group: not a rival
    ]
    doc = A.with_statistics(rows, reps=100)
    assert [r["agent"] for r in doc["rows"]] == ["analytic", "robust", "learned", "analytic"]
    (imp,) = doc["improvement"]
    assert (imp["agent"], imp["best_planner"], imp["randomize"]) == ("learned", "robust", "nominal")
    assert imp["training_seeds"] == 1 and imp["probability"]["point"] < 0.5
    assert doc["statistics"]["reps"] == 100 and doc["statistics"]["taus_m"] == list(A.TAUS)
    assert "| learned | 1 seed x 20 ep |" in A.format_iqm(doc).replace("| default | belief", "")


# ----------------------------------------------------------------------- committed figure
def test_the_committed_figure_is_drawn_from_the_committed_json() -> None:
    r = Results(ROOT)
    assert arena.figure_digest(ROOT / arena.FIGURE) == arena.digest(r)


def test_a_changed_profile_makes_the_figure_stale(tmp_path: Path) -> None:
    for folder in ("docs", "studies"):  # the documents, their records and figures
        shutil.copytree(ROOT / folder, tmp_path / folder)
    shutil.copy(ROOT / "README.md", tmp_path / "README.md")
    assert documents.check(tmp_path) == []
    file = tmp_path / manifest.get(arena.ARENA).path
    record = json.loads(file.read_text())
    record["output"]["rows"][0]["profile"]["share"][0] += 0.05
    file.write_text(json.dumps(record))
    assert [p.split(" ")[0] for p in documents.check(tmp_path)] == [arena.FIGURE]
    assert documents.write(tmp_path) == [arena.FIGURE]  # drawn anew, with the new digest
    assert documents.check(tmp_path) == []
