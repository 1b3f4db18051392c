"""Exact quasi-static push of a polygon by a disc pusher, with Coulomb friction at every cell of
a fine floor-pressure grid: the reference the pymunk world is measured against.

The model (Mason 1986, "Mechanics and planning of manipulator pushing operations"; Goyal, Ruina
& Papadopoulos 1991; Lynch & Mason 1996):

- the floor presses on the footprint with a pressure that is uniform, or linear with its centre
  under a moved centre of mass (the definition of
  ``push_env.mechanics.floor_cells.pressure_weights``), sampled on a square grid of cells;
- a cell moving with velocity ``v_i`` feels the Coulomb force ``-mu p_i v_i / |v_i|``;
- there is no inertia: at every instant the pusher's contact force balances the floor's
  friction wrench. The friction wrench of a twist ``V`` is ``-grad D(V)`` with the dissipation
  ``D(V) = sum_i mu p_i |v_i(V)|`` (convex, homogeneous of degree 1), so the motion is the
  minimizer of ``D`` over the twists the contact allows (Mason's minimum-power principle):
  *sticking*: the body's contact point moves with the pusher; one free parameter, the rotation
  rate, found by a safeguarded Newton root of ``dD/dw`` (a monotone function).
  *sliding* (the sticking force leaves the friction cone): the force lies on the cone edge ``e``,
  ``V`` minimizes ``D`` on the plane ``W_e . V = 1`` (``W_e`` the edge's unit wrench), then is
  scaled so the contact's normal velocity matches the pusher's;
- the pusher disc translates along a straight line; the contact is the outline point nearest the
  disc centre, with the normal from it towards the centre, so the contact rolls along the
  outline as the body turns (corners included);
- the push is integrated over the pusher's travel in substeps with the explicit midpoint rule,
  each state projected back onto the contact constraint (distance = pusher radius).

Quasi-static means there is **no slide after the pusher stops**: compare it with the pymunk
world at a low push speed, where the slide is a fraction of a millimetre.

Pure numpy. Units SI; the object frame is that of the vertex array (its centroid should be at
the origin, as for ``Polygon.vertices``); poses are ``[x, y, theta]`` of that frame.
"""

from push_env.mechanics.quasistatic._settings import DEFAULT_GRID, DEFAULT_SUBSTEP
from push_env.mechanics.quasistatic.contact import (
    ContactSolution,
    contact_on_outline,
    solve_contact,
    sweep_to_contact,
)
from push_env.mechanics.quasistatic.grid import FrictionGrid, pressure_grid
from push_env.mechanics.quasistatic.push import QuasiStaticPush, quasistatic_push

__all__ = [
    "DEFAULT_GRID",
    "DEFAULT_SUBSTEP",
    "ContactSolution",
    "FrictionGrid",
    "QuasiStaticPush",
    "contact_on_outline",
    "pressure_grid",
    "quasistatic_push",
    "solve_contact",
    "sweep_to_contact",
]
