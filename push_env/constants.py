"""Physical and algorithmic constants, each named once with its source. SI units."""

from __future__ import annotations

import math

# --- Environment of the push -------------------------------------------------------------
GRAVITY = 9.81  # [m/s^2] standard gravity
FLOOR_FRICTION = (
    0.35  # [-] object-floor Coulomb coefficient: paper IV.C.1 (Gazebo, "wooden surfaces")
)
CONTACT_FRICTION = 0.35  # [-] pusher-object coefficient: paper IV.C.1 sets all frictions to 0.35
OBJECT_MASS = 5.0  # [kg] the nominal box mass (docs/environment.md) the benchmarks use

# --- Robot (TurtleBot 2, paper IV.C.2) ----------------------------------------------------
PUSHER_RADIUS = 0.177  # [m] TurtleBot 2 base radius (Kobuki spec: 354 mm diameter)
PUSH_SPEED = 0.2  # [m/s] the world's pushing speed (docs/physics/README.md)
ROBOT_MAX_SPEED = 0.7  # [m/s] Kobuki maximum translational speed (spec sheet)
ROBOT_MAX_TURN_RATE = 3.0  # [rad/s] Kobuki maximum rotational speed (spec sheet, about 180 deg/s)
CONTROLLER_GAINS = (
    3.0,
    2.4,
    2.4,
)  # [-] k1, k2, k3 of the outer-loop tracking controller: paper III.D

# --- Planning (paper III) -----------------------------------------------------------------
STEP_SIZE = 0.18  # [m] constant push length: paper III.B
N_CANDIDATES = 1000  # [-] contact points sampled on the perimeter: paper III.A
SAFETY_MARGIN = 0.1  # [m] clearance beyond the pusher radius around the object (project default)
MIN_PUSH_LENGTH = 1e-3  # [m] shortest push an action can ask for (a push-length action of -1)
# [m] the pusher starts this far outside the planned contact (world and disc models); a project
# choice since the first world (ba53598): clear of the object, short enough to reach it
APPROACH_GAP = 0.02

# --- Episode ------------------------------------------------------------------------------
MAX_PUSHES = 300  # [-] truncation; the paper needs 91 pushes at 0.18 m (IV.A)
START_NOISE = (0.01, math.radians(1.0))  # [m, rad] std of hand placement error (a project choice)

# --- Simulation (pymunk): docs/mechanics.md says why, docs/physics/ measures it -----------
DT = 1.0 / 120.0  # [s] physics substep of the joints floor; 60 Hz changes its rotation < 0.1 deg
# [-] pymunk solver iterations. 10 until the speed study (docs/physics/README.md): 5 keep
# the Coulomb floor's quasi-static fidelity (benchmarks/fidelity.py at 0.02 m/s: 1.7 % / 3.2 % /
# 1.04 mm against 1.8 % / 3.2 % / 1.03 mm with 10) and take the env from 351 to 574 pushes/s
# (benchmarks/bench_env.py, idle machine); at 0.2 m/s the worst rotation against the reference
# goes 9.8 % -> 12.5 % (the solver is not converged on the worst pushes with 10 either)
SOLVER_ITERATIONS = 5
# [-] the joints floor's iterations (the older floor model keeps the world it was measured in)
JOINTS_SOLVER_ITERATIONS = 10
# [m] overlap pymunk leaves uncorrected (its default 0.1 is 10 cm in SI units). 1 mm in older
# versions; 0.1 mm, with the stop below, brings the pusher's end-of-push overlap down (below) and
# takes the Coulomb floor's worst forward error from 1.29 to 1.03 mm (benchmarks/fidelity.py)
COLLISION_SLOP = 1e-4
# [-] substeps the pusher stands still at the end of a stroke before it backs off (a robot stops
# before it reverses). The contact solver then resolves the last substeps' overlap (up to
# push_speed * dt = 3.3 mm at 60 Hz): over 1,800 fuzz pushes (benchmarks/fuzz.py's options), with
# the 0.1 mm slop, the pusher ends a push at most 0.78 mm inside the object, 3.3 mm with no stop;
# benchmarks/fuzz.py --pushes 100000 still found one 2.1 mm deep: a concave object's second part
# touched in the stroke's last substeps (the solver removes ~6 % of an overlap a substep)
PUSHER_STOP_STEPS = 3
# [m] so the pusher holds on, one substep at a time, while it sits deeper than this in the object
# (push_env.fuzz.MAX_OVERLAP is 1 mm); [-] for at most this many more substeps (1 s at 60 Hz).
# Only a late second contact needs it: in 1,500 random pushes each, the box and the triangle end
# at most 0.04 mm deep, the Z shape 18 times deeper than 0.5 mm
PUSHER_RELAX_DEPTH = 0.5e-3
PUSHER_MAX_HOLD_STEPS = 60
MIN_FRICTION_CELLS = 16  # [-] joints-floor cells per object, at least
REST_SPEED = (
    1e-4  # [m/s] below this linear speed (and REST_SPEED / 0.1 m angular) the object is at rest
)
MAX_SETTLE_TIME = 2.0  # [s] cap on the simulated settling time after a push

# --- The Coulomb floor (WorldParams(floor_model="coulomb"), the default world) ------------
# Measured with benchmarks/fidelity.py against push_env.mechanics.quasistatic (the fidelity
# study's table, 252 pushes at 0.02 m/s) and benchmarks/bench_env.py: 16 cells at 120 Hz miss
# lateral motion by 19 %, 25 cells by 8 %; 36 cells (box 36, triangle 48, Z 53) with the anchors
# spread to the footprint's mean distance are within 1.8 % / 3.2 % / 1.03 mm
# (docs/physics/fidelity.md); 60 Hz changes a push by < 0.1 %.
COULOMB_FRICTION_CELLS = 36  # [-] floor cells per object, at least (the grid's k)
COULOMB_DT = 1.0 / 60.0  # [s] physics substep of the Coulomb floor
# [-] pymunk error_bias of the pins between the object and its cells (error left after 1 s): 50 %
# corrected per 60 Hz substep. pymunk's default (10 %) let a stopped box creep 13 um over 2 s
# while the pins' stretch relaxed; this leaves 5 nm
COULOMB_PIN_ERROR_BIAS = 0.5**60
COULOMB_CELL_MASS_SHARE = 0.5  # [-] share of the object's mass on the cell bodies: any value
# that leaves the main body a positive moment (the floor joints' effective mass is the cells')

# --- The quasi-static world (physics="quasistatic", push_env/quasistatic_world.py) --------
# A 0.18 m push of the box 0.2 m off-centre turns 11.655 deg on 40 cells across with 5 mm
# substeps, 11.652 on the reference's 200 cells and 2 mm (measured for the fidelity study);
# ~30 ms a push
QUASISTATIC_GRID = 40  # [-] floor cells across the object's longer side
QUASISTATIC_SUBSTEP = 5e-3  # [m] pusher travel per integration substep
