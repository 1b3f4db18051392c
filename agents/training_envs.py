"""The envs train.py trains in: one ``gym.make`` per env (pymunk) in a Dummy or Subproc
VecEnv, or the batched model world as one VecEnv, with the keywords a run's config holds."""

from __future__ import annotations

import multiprocessing
import signal
from typing import Any

import gymnasium as gym

from agents.tasks import register
from agents.wrappers import PLANNER_ENV_ID
from agents.wrappers import register as wrappers_register

__all__ = ["make_env", "make_vec", "model_env_kwargs", "model_wrapper"]


def make_env(env_id: str, **kwargs: Any) -> gym.Env:
    """``gym.make(env_id, **kwargs)``; in a worker process Ctrl-C is left to the trainer, which
    saves the model (so the worker must outlive the interrupt)."""
    if multiprocessing.parent_process() is not None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    register()
    wrappers_register()
    return gym.make(env_id, **kwargs)


def model_env_kwargs(config: dict[str, Any]) -> dict[str, Any]:
    """The model world's ``gym.make`` keywords of a run: its ``env_kwargs``, and for a run on
    the planner's belief (``--observation calibrated``) the keywords its wrapper would pass to
    the env (:func:`agents.wrappers.information_env_kwargs`); the model world has no wrapper."""
    kw = dict(config["env_kwargs"])
    if config["env_id"] != PLANNER_ENV_ID:
        return kw
    from agents.base_planner import PLANNER_KEYS, recorded
    from agents.wrappers import information_env_kwargs

    task = {k: v for k, v in kw.items() if k not in PLANNER_KEYS}
    limit = task.pop("max_episode_steps", None)
    out = information_env_kwargs(kw["information"], recorded(kw), **task)
    return out if limit is None else {**out, "max_episode_steps": limit}


def model_wrapper(config: dict[str, Any]) -> Any:
    """What wraps the model world's vector env of a run: the planner's particle spread for
    ``--observation belief+spread`` (:class:`agents.vec_information.SpreadVectorObservation`),
    the hybrid's proposals for ``--residual`` (:class:`agents.vec_residual.ResidualVectorAction`),
    each on the run's recorded planner; else nothing."""
    kw = config["env_kwargs"]
    info = kw.get("information")
    if config["env_id"] != PLANNER_ENV_ID or info not in ("spread", "residual"):
        return None
    from agents.base_planner import recorded

    base = recorded(kw)
    if info == "residual":
        from agents.vec_residual import ResidualVectorAction
        from agents.wrappers import residual_bounds_of

        bounds = residual_bounds_of(kw)
        return lambda venv: ResidualVectorAction(venv, bounds, base)
    from agents.vec_information import SpreadVectorObservation

    return lambda venv: SpreadVectorObservation(venv, base)


def make_vec(config: dict[str, Any], n_envs: int, vec_env: str, seed: int) -> Any:
    """The training VecEnv (Monitor-wrapped, seeded, reward-normalized if configured): in the
    model world one batched env (:func:`agents.vecenv.make_model_vec_env`), else one
    ``gym.make`` per env in a Dummy or Subproc VecEnv."""
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    if config["env_kwargs"].get("physics") == "model":
        from agents.vecenv import make_model_vec_env

        venv = make_model_vec_env(
            n_envs, seed=seed, wrap=model_wrapper(config), **model_env_kwargs(config)
        )
    else:
        cls = SubprocVecEnv if vec_env == "subproc" and n_envs > 1 else DummyVecEnv
        venv = make_vec_env(
            make_env,
            n_envs=n_envs,
            seed=seed,
            env_kwargs={"env_id": config["env_id"], **config["env_kwargs"]},
            vec_env_cls=cls,
        )
    norm = config["hyperparams"].get("normalize")
    if norm:
        kw = dict(norm) if isinstance(norm, dict) else {}
        kw.setdefault("gamma", config["hyperparams"].get("gamma", 0.99))
        venv = VecNormalize(venv, **kw)
    return venv
