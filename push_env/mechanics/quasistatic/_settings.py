"""Numerical settings of the quasi-static reference (sources and convergence in comments)."""

DEFAULT_GRID = 200  # [-] cells across the bounding box's longer side: the fidelity study's grid; a
# 0.18 m box push moves < 2e-4 deg from 200 to 400 cells (tests/test_quasistatic.py)
DEFAULT_SUBSTEP = 2e-3  # [m] pusher travel per substep: within 1e-4 deg of 0.5 mm (midpoint rule)
SUPERSAMPLE = 4  # [-] point-in-polygon samples per cell side for the boundary cells' share
_EPS_SPEED = 1e-12  # [-] regularization of |v_i| (per unit pusher speed) in the Newton solves
_TOL = 1e-12  # [-] relative residual of the moment balance, sticking solve (1-D, cheap)
_TOL_SLIDE = 1e-8  # [-] residual of the wrench balance (per mu m g), sliding solve (2-D):
# near a cell's kink the rounding floor of the Newton iteration is ~1e-9
_TOL_KINK = 1e-6  # [-] accepted after _MAX_NEWTON sliding iterations; beyond it (the minimum on
# a cell's kink, coarse grids) the slower slip-rate root `_slide_by_slip` takes over
_MAX_NEWTON = 100  # [-] Newton iterations before a solve is declared failed
_CONTACT_TOL = 1e-9  # [m] a disc this close to the outline is touching it
