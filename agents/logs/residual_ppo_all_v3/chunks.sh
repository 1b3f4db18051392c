#!/bin/bash
# robust+residual, trained from scratch on the tuned robust (issue 13; v2 was on the robust before its tuning): PPO with
# agents/hyperparams/ppo_residual.yml (zero-initialized residual, log_std_init -2, 100 pushes,
# learning rate 5e-5) and --reward-final 30, evaluated every 4096 pushes on 20 validation
# episodes (seeds 10000-10019, the untrained residual, i.e. robust, included), --randomize all, training seeds 0-2, round-robin chunks of 4096 pushes
# per seed on one core; the logs are committed after every round; no round starts after STOP.
cd /work/main
OUT=runs/residual_ppo_all_v3
LOGS=agents/logs/residual_ppo_all_v3
STOP=${STOP:-23:59}  # a round (3 seeds x 4096 pushes) takes ~10 min: none starts later
for T in 4096 8192 12288 16384 20480 24576 28672; do
  if [[ "$(date -u +%H:%M)" > "$STOP" ]]; then echo "=== stop time $STOP reached"; break; fi
  echo "=== round to $T pushes: $(date -u +%H:%M:%S)"
  python train.py --seeds 0,1,2 --algo ppo --residual robust --randomize all \
    --hyperparams agents/hyperparams/ppo_residual.yml --reward-final 30 \
    --timesteps $T --out $OUT --resume --vec-env dummy \
    --eval-freq 4096 --checkpoint-freq 2048 --eval-episodes 20 --torch-threads 1 --workers 1 --no-progress || exit $?
  python -m agents.ship $OUT --seeds --logs $LOGS > /dev/null || exit $?
  for i in 1 2 3 4 5; do git add $LOGS && git commit -q -m "agents/logs/residual_ppo_all_v3: round to $T pushes per seed (robust+residual, PPO, --randomize all, seeds 0-2; learning curves in seed*/evaluations.csv)" -- $LOGS && break; sleep 5; done
done
echo "=== done: $(date -u +%H:%M:%S)"
