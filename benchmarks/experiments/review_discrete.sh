#!/usr/bin/env bash
# The FOCOPS review's discrete experiments (reference: environments.md, CartSafe and
# GridNav): CartSafe at limit 10 for FOCOPS, PPO, PPO-L, CPO; GridNav 25x25 at limits 15
# and 10 for FOCOPS, CPO, PPO-L; 100 iterations x 2048 steps, seeds 0-4, defaults
# otherwise. Runs go to ${RUNS:-runs/review}/<env>-<limit>/<algo>/seed-<s>; finished runs
# are skipped and unfinished ones resumed, so the script can be re-run after a stop.
#   usage: benchmarks/experiments/review_discrete.sh [cartsafe|gridnav|all] [jobs]
set -euo pipefail
cd "$(dirname "$0")/../.."
which=${1:-all}
jobs=${2:-2}
bin=${SRL_BIN:-build/framework/safe-rl-bench}
runs=${RUNS:-runs/review}
seeds="0 1 2 3 4"

specs=()
if [ "$which" = cartsafe ] || [ "$which" = all ]; then
  for algo in focops ppo ppo_lagrangian cpo; do
    for seed in $seeds; do specs+=("cartsafe 10 $algo $seed"); done
  done
fi
if [ "$which" = gridnav ] || [ "$which" = all ]; then
  for limit in 15 10; do
    for algo in focops cpo ppo_lagrangian; do
      for seed in $seeds; do specs+=("gridnav $limit $algo $seed"); done
    done
  done
fi

run_one() {
  read -r env limit algo seed <<<"$1"
  local out="$runs/$env-$limit/$algo/seed-$seed"
  if [ -f "$out/summary.json" ]; then return 0; fi
  local log="$runs/logs/$env-$limit-$algo-$seed.log"
  mkdir -p "$(dirname "$log")"
  if [ -d "$out" ]; then
    "$bin" train --resume "$out" ${SRL_PLUGIN_DIR:+--plugin-dir "$SRL_PLUGIN_DIR"} >"$log" 2>&1
  else
    # critic_schedule=fixed: the critics' passes of the host that made results/review
    "$bin" train --algo "$algo" --env "$env" --seed "$seed" --iterations 100 --set cost_limit="$limit" \
      --set critic_schedule=fixed --out "$out" ${SRL_PLUGIN_DIR:+--plugin-dir "$SRL_PLUGIN_DIR"} >"$log" 2>&1
  fi
  echo "done $env-$limit $algo seed $seed"
}
export -f run_one
export bin runs

printf '%s\n' "${specs[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {}
