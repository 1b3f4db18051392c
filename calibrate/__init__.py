"""Identification of the robust planners' push models (floor 3: imports only ``push_env``).

- :mod:`calibrate.pushes`: pushes made in the task's own PushWorld, from rest;
- :mod:`calibrate.fit`: recorded pushes (:class:`~calibrate.fit.PushData`), errors, and the
  least-squares fit of the disc model's four parameters (:func:`~calibrate.fit.fit`);
- :mod:`calibrate.identify`: fit on random pushes, test on held-out ones;
- :mod:`calibrate.task_models`: :class:`~calibrate.task_models.TaskModels`, the parametric,
  residual and calibrated models of a task, built once and stored;
- :mod:`calibrate.storage`: the user cache (written) and the shipped ``push_env/data`` (read);
- :mod:`calibrate.report`: the ``sensorless-push calibrate`` report;
- :mod:`calibrate.ship`: the maintainer's script that produces the shipped data;
- :mod:`calibrate.world_models`: the model world's push models (registered with
  ``push_env.model_world`` on import).
"""

from calibrate import world_models as _world_models  # noqa: F401  (registers physics="model")
