"""The seed blocks (experiments/seeds.py): disjoint, documented, the reporting block refused in
one line, and resumed sessions seeded by SeedSequence.spawn outside the reporting block."""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest

from push_env import seeds as S


def _number(n: int) -> str:
    return f"2**{n.bit_length() - 1}" if n >= 2**20 and n & (n - 1) == 0 else str(n)


def _last(block: range) -> str:
    return (
        f"{_number(block.stop)} - 1"
        if _number(block.stop) != str(block.stop)
        else str(block.stop - 1)
    )


def _documented() -> dict[str, str]:
    """Block name -> the seeds column of the module docstring's table."""
    rows = (re.match(r"(\w+)\s{2,}(\S.*?)\s{2,}", line) for line in S.__doc__.splitlines())
    return {m[1]: m[2] for m in rows if m and m[1] in S.BLOCKS}


def test_the_blocks_are_disjoint_and_documented():
    for (a, ra), (b, rb) in itertools.combinations(S.BLOCKS.items(), 2):
        assert ra.stop <= rb.start or rb.stop <= ra.start, (a, b)
    for name, block in S.BLOCKS.items():
        assert S.block_of(block.start) == S.block_of(block.stop - 1) == name
        assert S.block_of(block.stop) != name
        assert _documented()[name] == f"{_number(block.start)} - {_last(block)}", name
    # the seeds the reports and the training callback use today
    assert {S.block_of(s) for s in range(1000, 1020)} == {"reporting"}
    assert {S.block_of(s) for s in range(10_000, 10_020)} == {"validation"}
    assert {S.block_of(s) for s in range(50)} == {"tuning"}
    assert S.block_of(5000) is None


def test_reporting_seeds_are_refused_in_one_line_naming_them_and_the_entry_point():
    S.check_not_reporting(range(0, 1000), "search")
    S.check_not_reporting([999, 2000, 10_000], "search")
    with pytest.raises(ValueError) as err:
        S.check_not_reporting([3, *range(1000, 1020), 1500], "train.py --seed")
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith("train.py --seed: seeds 1000-1019, 1500 are reporting seeds")
    assert "1000-1999" in msg and " 3," not in msg
    with pytest.raises(ValueError, match="^tune: seeds 1999 "):
        S.check_not_reporting(np.array([1999]), "tune")


def test_command_seeds():
    assert S.command_seeds(
        "sensorless-push evaluate --policy robust --episodes 20 --json"
    ) == range(20)
    assert S.command_seeds("x --seed 1000 --episodes 5") == range(1000, 1005)
    with pytest.raises(ValueError, match="no --episodes"):
        S.command_seeds("sensorless-push evaluate --policy robust")


def test_describe_compresses_runs():
    assert S.describe([5, 1, 2, 3, 3, 9]) == "1-3, 5, 9"
    assert S.describe([]) == ""


@pytest.mark.parametrize("seed", [0, 1, 2, 7, 500])
def test_resumed_sessions_draw_spawned_seeds_outside_the_reporting_block(seed):
    assert S.resumed_seeds(seed, 0, n_envs=4) == [seed, seed + 1, seed + 2, seed + 3]
    firsts = []
    for session in range(1, 40):
        got = S.resumed_seeds(seed, session, n_envs=8)
        assert got == list(range(got[0], got[0] + 8))
        assert {S.block_of(s) for s in got} == {"resumed"}
        # independently: child session-1 of the run's SeedSequence, as numpy defines spawn
        child = np.random.SeedSequence(seed, spawn_key=(session - 1,))
        span = len(S.RESUMED) - S.MAX_ENVS
        assert got[0] == S.RESUMED.start + int(child.generate_state(1, np.uint64)[0] % span)
        assert S.resumed_seeds(seed, session, n_envs=8) == got  # deterministic
        firsts.append(got[0])
    assert len(set(firsts)) == len(firsts)  # no two sessions share a stream's start
    # what the old rule (seed + 1000 * sessions) did: the first resumed session's seed
    assert S.block_of(seed + 1000 * 1) == "reporting"


def test_resumed_seeds_bad_input():
    with pytest.raises(ValueError, match="reporting seeds"):
        S.resumed_seeds(998, 0, n_envs=4)  # 998..1001 reaches the reporting block
    for kwargs in ({"seed": -1, "session": 1}, {"seed": 0, "session": 1.5},
                   {"seed": 0, "session": True}, {"seed": 0, "session": 1, "n_envs": 0},
                   {"seed": 0, "session": 1, "n_envs": S.MAX_ENVS + 1}):  # fmt: skip
        with pytest.raises(ValueError, match="must be an integer"):
            S.resumed_seeds(**kwargs)


def _train(tmp_path):
    from agents.training import main

    out = tmp_path / "run"
    code = main(["--algo", "ppo", "--seed", "1000", "--timesteps", "8", "--out", str(out)])
    assert not out.exists()  # refused before anything is written
    return code


def _trials(tmp_path):
    from experiments.trials import main

    return main(["--algo", "ppo", "--seeds", "0,1003", "--timesteps", "8", "--out", str(tmp_path)])


def _search(tmp_path):
    from experiments.search import run_search

    run_search([], {}, 1, [1000], tmp_path, progress=False)


def _callback(tmp_path):
    from agents.callbacks import PlannerEvalCallback

    PlannerEvalCallback([], shapes=("box",), out=tmp_path, seed=995, episodes=10)


def _tune_robust(tmp_path):
    from studies.tune_robust.study import study

    study(n=1, seeds=(1000,), progress=False)


def _end_bias(tmp_path):
    from studies.end_bias.study import study

    study(seeds=(1019,), progress=False)


def _contact_study(tmp_path):
    from studies.contact_study.study import open_loop

    open_loop(seeds=(0, 1000))


@pytest.mark.parametrize(
    "entry",
    [_train, _trials, _search, _callback, _tune_robust, _end_bias, _contact_study],
    ids=lambda f: f.__name__.strip("_"),
)
def test_every_tuning_search_and_training_entry_point_refuses_reporting_seeds(
    entry, tmp_path, capsys
):
    """Each entry point that tunes, searches or trains is driven with a reporting seed: a CLI
    (train.py, its trials) exits 2 with one line naming the seed, a function raises the same
    ValueError."""
    if entry in (_train, _trials):
        assert entry(tmp_path) == 2
        message = capsys.readouterr().err.strip()
    else:
        with pytest.raises(ValueError) as exc:
            entry(tmp_path)
        message = str(exc.value)
    assert "\n" not in message and "reporting seeds" in message
    assert any(str(s) in message for s in (1000, 1003, 995, 1019)), message
