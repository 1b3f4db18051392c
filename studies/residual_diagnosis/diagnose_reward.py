"""Does the env's reward rank episodes as the final error does?
Episodes on validation seeds 10000+ (randomize all) of robust (zero residual), the first
residual run's seed models, and robust plus random residuals (PPO's exploration at std 1 and
at std e^-2). Per episode: return (env reward), final error, pushes.

    python studies/residual_diagnosis/diagnose_reward.py 16 OUT.json

(needs the first residual run's models, runs/residual_ppo_all/seed*/model.zip, not committed:
studies/residual_ppo_all has their logs)."""

import json
import sys
import time

import gymnasium as gym
import numpy as np
from scipy.stats import spearmanr

import agents  # noqa: F401
from push_env.randomize import randomize_preset

EPISODES = int(sys.argv[1]) if len(sys.argv) > 1 else 6
SEED = 10000


class Zero:
    def predict(self, obs, deterministic=True):
        return np.zeros(2, np.float32), None


class Noise:
    def __init__(self, std, seed=0):
        self.std, self.rng = std, np.random.default_rng(seed)

    def predict(self, obs, deterministic=True):
        return np.clip(self.rng.normal(0, self.std, 2), -1, 1).astype(np.float32), None


def episode(env, policy, seed):
    obs, _ = env.reset(seed=seed)
    ret, n = 0.0, 0
    while True:
        a, _ = policy.predict(obs, deterministic=True)
        obs, r, term, trunc, info = env.step(a)
        ret += r
        n += 1
        if term or trunc:
            return {
                "return": ret,
                "final_error_m": info["final_error"],
                "pushes": n,
                "terminated": term,
            }


def main():
    from stable_baselines3 import PPO

    env = gym.make(
        "SensorlessPushPlanner-v0", information="residual", randomize=randomize_preset("all")
    )
    policies = {
        "robust (zero residual)": Zero(),
        "noise std 1": Noise(1.0),
        "noise std 0.135": Noise(np.exp(-2)),
    }
    for s in (0, 1, 2):
        policies[f"residual_ppo_all seed{s} model.zip"] = PPO.load(
            f"runs/residual_ppo_all/seed{s}/model.zip", device="cpu"
        )
    out = {}
    for name, pol in policies.items():
        t0 = time.time()
        rows = [episode(env, pol, SEED + k) for k in range(EPISODES)]
        out[name] = rows
        f = [r["final_error_m"] for r in rows]
        print(
            f"{name:40s} return {np.mean([r['return'] for r in rows]):.3f}  final mean "
            f"{np.mean(f):.3f} median {np.median(f):.3f}  pushes "
            f"{np.mean([r['pushes'] for r in rows]):.1f}  ({time.time() - t0:.0f} s)",
            flush=True,
        )
    allr = [r for rows in out.values() for r in rows]
    rho = spearmanr([r["return"] for r in allr], [-r["final_error_m"] for r in allr])
    print(f"Spearman(return, -final error) over all {len(allr)} episodes: {rho.statistic:.3f}")
    for w in (10.0, 30.0):
        shaped = [r["return"] - w * r["final_error_m"] for r in allr]
        rho = spearmanr(shaped, [-r["final_error_m"] for r in allr])
        print(f"  with -{w:g} * final error added: {rho.statistic:.3f}")
    # within each episode seed: does the policy with the highest return have the lowest error?
    agree = 0
    for k in range(EPISODES):
        per = [(rows[k]["return"], -rows[k]["final_error_m"]) for rows in out.values()]
        agree += int(np.argmax([p[0] for p in per]) == np.argmax([p[1] for p in per]))
    print(f"seeds where the highest return is the lowest final error: {agree}/{EPISODES}")
    with open(sys.argv[2] if len(sys.argv) > 2 else "diagnose_reward.json", "w") as f:
        json.dump(out, f, indent=1)


main()
