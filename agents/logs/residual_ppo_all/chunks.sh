#!/bin/bash
# First chunks of robust+residual (PPO, --randomize all, seeds 0-2), round-robin: every round
# trains each seed 8192 more pushes (--resume continues each seed's folder where it stopped).
cd /work/main
for T in 8192 16384 24576 32768 40960 49152 57344 65536; do
  echo "=== round to $T pushes: $(date -u +%H:%M:%S)"
  python train.py --seeds 0,1,2 --algo ppo --residual robust --randomize all \
    --timesteps $T --out runs/residual_ppo_all --resume --vec-env dummy \
    --eval-freq 8192 --checkpoint-freq 8192 --eval-episodes 10 --no-progress || exit $?
done
