#!/usr/bin/env bash
# A killed actor rank: MPIEXEC -np 4 EXE (a pendulum whose steps take 1 ms, a checkpoint every
# 400 env steps) runs until its first checkpoint; then actor rank 2 gets SIGKILL. The job
# must exit non-zero within 15 s with a message naming rank 2, and --resume from the
# checkpoint must finish the run: env_steps (+ any lost to the kill) = the total asked for.
# Resuming it with another configuration (OTHER_CONFIG: another batch size) or with two
# learner replicas is refused, naming why (both were silent before: the checkpoint's config
# was used while config.json recorded the given one; every replica reloaded rank 0's shard).
# Usage: check_mpi_kill.sh MPIEXEC EXE CONFIG WORK OTHER_CONFIG
# SPDX-License-Identifier: Apache-2.0
set -euo pipefail
mpiexec="$1" exe="$2" config="$3" work="$4" other_config="$5"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rm -rf "$work" && mkdir -p "$work"
total=2400
"$mpiexec" --oversubscribe -np 4 "$exe" --task pendulum-slow --step-us 1000 --seed 5 --steps 100000 \
  --eval-every 0 --config "$config" --checkpoint-every 400 --out "$work/run" >"$work/run.out" 2>"$work/run.err" &
job=$!
for _ in $(seq 600); do
  [ -f "$work/run/checkpoint.hympo" ] && break
  sleep 0.1
done
[ -f "$work/run/checkpoint.hympo" ] || { echo "no checkpoint after 60 s"; cat "$work/run.err"; exit 1; }
victim=""
for p in $(pgrep -f -- "$exe --task pendulum-slow"); do
  if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=2'; then victim=$p; fi
done
[ -n "$victim" ] || { echo "actor rank 2 not found"; exit 1; }
t0=$(date +%s.%N)
kill -9 "$victim"
rc=0
wait "$job" || rc=$?
t1=$(date +%s.%N)
elapsed=$(echo "$t1 - $t0" | bc)
echo "exit code $rc, $elapsed s after the kill"
[ "$rc" -ne 0 ] || { echo "the job exited 0 after a rank was killed"; exit 1; }
(( $(echo "$elapsed <= 15" | bc) )) || { echo "the job took $elapsed s to end"; exit 1; }
grep -Eq 'rank 2[^0-9]' "$work/run.err" || { echo "no message names rank 2:"; cat "$work/run.err"; exit 1; }
grep -E 'rank 2[^0-9]' "$work/run.err" | head -2
# Resume to a total the run had not reached.
"$mpiexec" --oversubscribe -np 4 "$exe" --task pendulum-slow --step-us 1000 --seed 5 --steps "$total" \
  --eval-every 0 --eval-episodes 2 --config "$config" --resume "$work/run/checkpoint.hympo" --out "$work/resumed" \
  >"$work/resumed.out" 2>"$work/resumed.err" || { echo "--resume failed:"; cat "$work/resumed.err"; exit 1; }
last=$(tail -n 1 "$work/resumed.out")
echo "$last"
steps=$(echo "$last" | sed -E 's/.*"env_steps":([0-9]+).*/\1/')
lost=$(echo "$last" | sed -E 's/.*"lost_env_steps":([0-9]+).*/\1/')
at=$(echo "$last" | sed -E 's/.*"resumed_at":([0-9]+).*/\1/')
[ "$((steps + lost))" -eq "$total" ] || { echo "env_steps $steps + lost $lost != $total"; exit 1; }
[ "$at" -ge 400 ] || { echo "resumed_at $at: not from the checkpoint"; exit 1; }
echo "resumed at $at, finished at $steps env steps"
refused() {  # refused NAME PATTERN ARGS...: the job fails and stderr matches PATTERN
  local name="$1" pattern="$2"
  shift 2
  if "$mpiexec" --oversubscribe -np 4 "$exe" --task pendulum-slow --step-us 1000 --seed 5 --steps "$total" \
    --eval-every 0 --resume "$work/run/checkpoint.hympo" "$@" >"$work/$name.out" 2>"$work/$name.err"; then
    echo "$name: the resume ran"
    exit 1
  fi
  grep -q -- "$pattern" "$work/$name.err" || { echo "$name: no message matching '$pattern':"; cat "$work/$name.err"; exit 1; }
  grep -m1 -- "$pattern" "$work/$name.err"
}
refused other_config "was trained with another batch_size" --config "$other_config"
refused two_learners "resume with learners = 1" --config "$config" --learners 2
