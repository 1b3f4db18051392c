#!/bin/bash
# belief+spread vs the calibrated belief alone (issue 13's "measure which helps"): the tuned PPO
# recipe, same seeds, same budget as ppo_tuned_all's first 100,000 pushes, only the observation
# differs (the particles' spread added). Resumable: the same command with a larger --timesteps.
cd /work/main
python train.py --seeds 0,1,2 --workers 3 --algo ppo --observation belief+spread --randomize all \
  --hyperparams agents/logs/ppo_search_calibrated_all/best.yml --timesteps 100000 \
  --out runs/ppo_spread_all --eval-freq 25000 --eval-episodes 20 --checkpoint-freq 25000 \
  --vec-env dummy --torch-threads 1 --no-progress --resume
echo $? > /work/s11/spread.rc
