"""Generated sections of ``docs/robust.md`` and the README's robust-planning paragraph: every
planner of the registry on the default task, other tasks, the tail over 200 seeds, the levers."""

from __future__ import annotations

from fractions import Fraction

from baselines import registry
from experiments.report.manifest import DEFAULT_PLANNERS, HELD_OUT_SEED, TAIL_EPISODES
from experiments.report.tables import (
    SUCCESS_M,
    Evaluation,
    Results,
    bold,
    m,
    ms,
    seeds_text,
    share,
    table,
    wrap,
)
from experiments.targets import PLANNER_SHAPE_MEDIAN_M, PLANNER_TARGETS

BEST = "robust"  # the best sensorless planner of the registry (bold in every table)
MODEL_BOUND = "world-model"  # the modelling bound: best, but ~0.5 s per decision
#: What the rows of the default-task table differ in (the planners' settings, not results).
DESIGN = {
    "analytic": ("`analytic` (paper)", "point", "1 step", "paper Eq. 1/2"),
    "analytic-ls": ("`analytic-ls`", "point", "1 step", "limit surface"),
    "calibrated": ("`calibrated`", "point", "1 step", "calibrated"),
    "particles-point": ("`particles-point`", "point", "1 step", "calibrated"),
    "particles": ("`particles`", "64 particles", "1 step", "calibrated"),
    "robust-point": ("`robust-point`", "point", "1/2 step", "calibrated"),
    "robust-nominal": ("`robust-nominal`", "64 particles", "1/2 step", "calibrated"),
    "robust": (
        "`robust`",
        f"{registry.ROBUST_SETTINGS.n_particles} particles x {registry.PRIOR.n_variants} worlds",
        f"{Fraction(registry.ROBUST_SETTINGS.lookahead_steps)} step",
        "calibrated + physics prior",
    ),
    "robust-parametric": ("`robust-parametric`", "64 particles", "1/2 step", "fitted, no residual"),
    "world-model": ("`world-model`", "8 particles", "1/2 step", "cloned pymunk worlds"),
}
README_ROWS = {  # the README's short table: policy -> label
    "analytic": "analytic (the paper)",
    "calibrated": "calibrated (paper planner + calibrated model)",
    "particles": "particles (+ 64-particle belief)",
    "robust-nominal": "robust-nominal (+ half-step target)",
    "robust": "robust (+ a prior over the physics it cannot measure)",
    "world-model": "world-model (cloned pymunk worlds, the modelling bound)",
}


def targets(r: Results) -> str:
    """The planners' first targets on the default task (:data:`PLANNER_TARGETS`), inline."""
    t = PLANNER_TARGETS
    return (
        f"median <= {t['median_m']:.2f} m, p90 <= {t['p90_m']:.2f} m, mean lateral <= "
        f"{t['mean_lateral_m']:.2f} m, decision < {t['decision_ms']:g} ms"
    )


def shape_target(r: Results) -> str:
    """The planners' first median target on the other shapes [m], inline."""
    return f"{PLANNER_SHAPE_MEDIAN_M:.2f}"


def _held_out(r: Results) -> Evaluation:
    return r.ev(BEST, "belief", f"seed{HELD_OUT_SEED}")


def summary(r: Results) -> str:
    """robust.md's opening paragraphs: from the paper's planner to ``robust``, and the check on
    seeds never used for tuning."""
    a, b, h = r.ev("analytic"), r.ev(BEST), _held_out(r)
    lo, hi = b.seeds
    return (
        "A calibrated push model and a particle belief over the start pose (and over the "
        "physics the robot cannot measure) take the paper's "
        "sensorless task (0.7 m box, 4 m S-curve, 0.18 m pushes, start noise 1 cm / 1 deg, no "
        f"sensing) from a median final error of {m(a.median)} m to {m(b.median)} m "
        f"({seeds_text(lo, hi)}, the seeds the planner was tuned on). The worst of "
        f"{len(b.final)} seeds ends {m(b.worst)} m from the path's end; the paper's robot got "
        "within 0.5 m. A push "
        f"decision took {ms(b.ms)} ms on average in that run (the machine shared with other "
        "jobs: the benchmark's figures are under *Decision times*). The planner is "
        "`sensorless-push evaluate --policy robust`.\n\n"
        f"Held-out check ({seeds_text(*h.seeds)}, never used for tuning): `{h.command}` gives "
        f"median {m(h.median)} m, p90 {m(h.p90)} m, mean lateral {m(h.lateral)} m, "
        f"{ms(h.ms)} ms per decision."
    )


def default_table(r: Results) -> str:
    """Every planner on the default task, sensorless, 20 seeds."""
    rows = []
    for name in (*DEFAULT_PLANNERS, MODEL_BOUND):
        e = r.ev(name)
        label, belief, target, model = DESIGN[name]
        hot = name == BEST
        rows.append(
            [
                bold(label, hot),
                belief,
                target,
                model,
                *(bold(m(v), hot) for v in (e.median, e.p90, e.mean, e.lateral)),
                f"{e.pushes:.0f}",
                ms(e.ms),
            ]
        )
    head = (
        "policy",
        "belief",
        "target",
        "model",
        "final median m",
        "p90 m",
        "mean m",
        "mean lateral m",
        "pushes",
        "ms / decision",
    )
    return table(head, rows)


TASK_ROWS = (  # label, evaluate observation and variant, policies of the row
    ("triangle, S-curve", "belief", "triangle", ("analytic-ls", "calibrated", "particles")),
    ("Z shape, S-curve", "belief", "z_shape", ("analytic-ls", "calibrated", "particles")),
    ("box, straight 4 m", "belief", "straight", ()),
    ("box, quarter arc", "belief", "arc", ()),
    ("box, step 0.1 m", "belief", "step0.1", ()),
    ("box, closed loop (`--observation true`)", "true", "", ("analytic-ls",)),
)
TASK_COLUMNS = ("analytic-ls", "calibrated", "particles")


def tasks_table(r: Results) -> str:
    """``analytic``, the other planners where they were run, and ``robust`` on other tasks."""
    rows = []
    for label, obs, variant, others in TASK_ROWS:
        runs = {p: r.ev(p, obs, variant) for p in ("analytic", *others, BEST)}
        best = min(runs, key=lambda p: runs[p].median)
        cells = [label]
        for p in ("analytic", *TASK_COLUMNS):
            e = runs.get(p)
            cells.append("" if e is None else bold(f"{m(e.median)} / {m(e.p90)}", p == best))
        b = runs[BEST]
        cells += [bold(f"{m(b.median)} / {m(b.p90)} / {m(b.lateral)}", best == BEST), ms(b.ms)]
        rows.append(cells)
    head = (
        "task",
        "`analytic` median / p90 m",
        "`analytic-ls`",
        "`calibrated`",
        "`particles`",
        "`robust` median / p90 / lateral m",
        "`robust` ms",
    )
    return table(head, rows)


TAIL_ROWS = (
    ("`robust`, box", BEST, f"{TAIL_EPISODES}ep"),
    ("`robust-point`, box", "robust-point", f"{TAIL_EPISODES}ep"),
    ("`robust`, triangle", BEST, f"triangle_{TAIL_EPISODES}ep"),
    ("`robust`, Z shape", BEST, f"z_shape_{TAIL_EPISODES}ep"),
)


def tail_table(r: Results) -> str:
    """The tail over 200 seeds."""
    rows = []
    for label, policy, variant in TAIL_ROWS:
        e = r.ev(policy, "belief", variant)
        rows.append([label, m(e.median), m(e.p90), m(e.worst), share(e.share_over)])
    first, last = r.ev(*TAIL_ROWS[0][1:2], "belief", TAIL_ROWS[0][2]).seeds
    head = (
        "policy, task",
        "median m",
        "p90 m",
        f"worst of {last - first + 1} m",
        f"share > {SUCCESS_M:g} m",
    )
    return f"With `--episodes {TAIL_EPISODES}` ({seeds_text(first, last)}):\n\n" + table(head, rows)


LEVERS = (  # lever, (policy, observation) before, after
    ("sensing the pose (closed loop)", ("analytic", "belief"), ("analytic", "true")),
    ("calibrated model alone", ("analytic", "belief"), ("calibrated", "belief")),
    ("particle belief", ("particles-point", "belief"), ("particles", "belief")),
    ("half-step target", ("particles", "belief"), ("robust-nominal", "belief")),
    (
        "point belief at the half-step target",
        ("robust-nominal", "belief"),
        ("robust-point", "belief"),
    ),
    ("residual table", ("robust-parametric", "belief"), ("robust-nominal", "belief")),
    (
        "cloned pymunk worlds (modelling bound)",
        ("robust-nominal", "belief"),
        ("world-model", "belief"),
    ),
    (
        "physics prior (robustness/README.md)",
        ("robust-nominal", "belief"),
        ("robust", "belief"),
    ),
)


def levers_table(r: Results) -> str:
    """What each lever changes, default task, 20 seeds: one policy against another."""
    rows = []
    for lever, before, after in LEVERS:
        x, y = r.ev(*before), r.ev(*after)
        name = (
            f"`{before[0]}` -> `{after[0]}`"
            if before[0] != after[0]
            else f"`{before[0]}`, {before[1]} -> {after[1]}"
        )
        rows.append(
            [
                lever,
                name,
                f"{m(x.median)} -> {m(y.median)}",
                f"{m(x.p90)} -> {m(y.p90)}",
                f"{m(x.lateral)} -> {m(y.lateral)}",
            ]
        )
    return table(("lever", "policies", "median m", "p90 m", "mean lateral m"), rows)


def readme(r: Results) -> str:
    """The README's robust paragraph end and its short table."""
    h = _held_out(r)
    rows = []
    for name, label in README_ROWS.items():
        e = r.ev(name)
        hot = name == BEST
        rows.append(
            [
                bold(label, hot),
                *(bold(m(v), hot) for v in (e.median, e.p90, e.lateral)),
                f"{e.pushes:.0f}",
                ms(e.ms),
            ]
        )
    first, last = r.ev(BEST).seeds
    head = ("policy", "final error median [m]", "p90 [m]", "mean lateral [m]", "pushes")
    return (
        f"Default task, {seeds_text(first, last)} (the tuning seeds; "
        "[robust.md](robust.md) has every lever's share, other shapes and paths, and "
        f"the caveats). On the reporting seeds never used for tuning, {seeds_text(*h.seeds)} "
        f"(`--seed {HELD_OUT_SEED} --episodes {len(h.final)}`), the median is {m(h.median)} m "
        f"and p90 {m(h.p90)} m:\n\n" + table((*head, "ms / decision"), rows)
    )


#: every model's held-out one-push errors of the shipped calibration (benchmarks/held_out.py)
CALIBRATION = "docs/calibration/held_out.json"
CALIBRATION_SHAPES = (("box", "box"), ("triangle", "triangle"), ("z_shape", "Z"))
CALIBRATION_MODELS = {  # calibrate.report's row names -> the table's
    "paper (point contact)": "paper Eq. 1/2 (point contact)",
    "limit_surface (point contact)": "limit surface (point contact)",
    "disc, uncalibrated": "disc model, textbook parameters",
    "disc, fitted (parametric)": "disc model, fitted (4 parameters)",
    "calibrated (+ residual)": "**calibrated: fitted + residual**",
}


def calibration_table(r: Results) -> str:
    """robust.md's held-out one-push errors of every model, per shape (mean / p90)."""
    doc = r.source(CALIBRATION)
    shapes = [(key, label) for key, label in CALIBRATION_SHAPES if key in doc["shapes"]]
    first = doc["shapes"][shapes[0][0]]
    head = ["model"]
    for _, label in shapes:
        head += [f"{label} position mm", f"{label} angle deg"]
    rows = []
    for name, label in CALIBRATION_MODELS.items():
        cells = [label]
        for key, _ in shapes:
            e = {row["model"]: row for row in doc["shapes"][key]["rows"]}[name]
            cells += [
                f"{e['pos_mean_mm']:.2f} / {e['pos_p90_mm']:.2f}",
                f"{e['ang_mean_deg']:.2f} / {e['ang_p90_deg']:.2f}",
            ]
        rows.append(cells)
    intro = (
        f"Held-out one-push errors of the shipped calibration (`{doc['command']}`; fitted on "
        f"{first['train_pushes']} random pushes of seed {doc['seed']}, tested on "
        f"{first['held_out_pushes']} pushes of seed {first['held_out_seed']}). Each cell is "
        "mean / p90. The target for the box is 3 mm / 0.5 deg."
    )
    return wrap(intro) + "\n\n" + table(head, rows)


def calibration_sentence(r: Results) -> str:
    """The README's held-out error of the box's calibrated model against the paper's (inline)."""
    rows = {row["model"]: row for row in r.source(CALIBRATION)["shapes"]["box"]["rows"]}
    ours, paper = rows["calibrated (+ residual)"], rows["paper (point contact)"]
    return (
        f"{ours['pos_mean_mm']:.2f} mm / {ours['ang_mean_deg']:.2f} deg on the box, mean of "
        f"{r.source(CALIBRATION)['shapes']['box']['held_out_pushes']} pushes, against "
        f"{paper['pos_mean_mm']:.1f} mm / {paper['ang_mean_deg']:.1f} deg"
    )
