#!/usr/bin/env bash
# launch_scripts/slurm/ on a real one-node Slurm cluster this test starts (Debian's slurm-wlm
# and munge: munged, slurmctld and slurmd on this host, as root, no systemd): a job runs a tiny
# experiment to its end (metrics, checkpoints, per-process logs, each process's step with its
# role's CPUs); a second one is cancelled (scancel) mid-run, its learner stops cleanly, and its
# resubmission resumes: steps 1..N, each exactly once; a third gets the time limit's signal
# (SIGUSR1 to the batch shell, as --signal=B:USR1 sends it) mid-run, stops cleanly, requeues
# itself and finishes 1..N once each without a resubmission; the comparison as a job array,
# signalled the same way, requeues itself, trains its run and evaluates every checkpoint.
# Needs root and slurm-wlm + munge (install_deps.sh); exits 77 (ctest: skipped) with the
# reason where it cannot run.
# Usage: test_slurm.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
source "$src/tests/support/slurm.sh"
slurm_skip_without_tools test_slurm
on_exit() { slurm_stop_munge; }
slurm_munge

host="$(hostname -s)"
port=$((17000 + $$ % 2000))
{
  printf 'ClusterName=lfhtest\nSlurmctldHost=%s(127.0.0.1)\n' "$host"
  slurm_conf_base "$port"
  cat << EOF
ReturnToService=2
KillWait=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=4096 State=UNKNOWN
PartitionName=lfh Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
} > "$dir/slurm.conf"
export SLURM_CONF="$dir/slurm.conf"
slurmctld -D -f "$SLURM_CONF" > "$dir/ctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$dir/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 60); do
  sinfo -h -o %t 2> /dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %t | grep -q idle || fail "the node never came up idle: $(sinfo 2>&1; tail -n 5 "$dir/slurmctld.log" "$dir"/slurmd-*.log)"

cat > "$dir/tiny.yaml" <<EOF
experiment: slurm-test
transport: {domain_id: 63}
policy: {image_size: 64, stem_channels: [16, 32, 32], film_blocks: 2, hidden: 128, log_std: -1.2, log_std_min: -3.0}
learner: {algorithm: lfh, groups_per_step: 2, epochs: 1, micro_batch: 64, global_batch: 128, steps: 3,
          checkpoint_every: 1, hindsight_timeout_s: 20}
actor: {suite: heldout_compose, k: 2, max_steps: 6, seed: 3}
relabeler: {mode: lfh, selection: all, backend: oracle}
EOF
submit() {  # submit RUN_DIR [sbatch options...]: prints the job id
  local rd="$1"
  shift
  (cd "$src" && sbatch --parsable -c "$(nproc)" --mem-per-cpu=256M "$@" \
    --export=ALL,LFH_BIN="$bin",LFH_SRC="$src",LFH_LEARNER_CPUS=1 \
    -o "$dir/job-%j.out" launch_scripts/slurm/experiment.sbatch "$dir/tiny.yaml" "$rd" "${extra[@]}")
}
gone() { [ -z "$(squeue -h -j "$1" 2> /dev/null)" ]; }
metric_steps() { [ -s "$1/metrics.jsonl" ] && jq -r .step "$1/metrics.jsonl" | tr '\n' ' ' || true; }
lines() { if [ -s "$1" ]; then wc -l < "$1"; else echo 0; fi; }
# two_steps_of JOB METRICS WHAT: waits for the run's second step; fails if JOB ends first.
two_steps_of() {
  for _ in $(seq 1 120); do
    [ "$(lines "$2")" -ge 2 ] && return 0
    gone "$1" && fail "$3 ended before its second step: $(cat "$dir"/job-*.out "$dir"/cmp-*.out 2> /dev/null)"
    sleep 1
  done
  fail "$3 made no two steps in 120 s"
}

# 1. A job to its end.
extra=()
job=$(submit "$dir/run1" --wait) || fail "the job failed: $(cat "$dir"/job-*.out; tail -n 5 "$dir/run1/logs/"*.log)"
[ "$(metric_steps "$dir/run1")" = "1 2 3 " ] || fail "job 1 steps: '$(metric_steps "$dir/run1")'"
[ -f "$dir/run1/checkpoints/step_000003/meta.json" ] || fail "job 1 left no step-3 checkpoint"
for l in learner relabeler actor0; do [ -s "$dir/run1/logs/$l.log" ] || fail "no $l log"; done
grep -q "transport: interface 127.0.0.1" "$dir/run1/logs/learner.log" || fail "the learner did not take the route to the hosts list's first"
# One task per node with the job's CPUs; on one node the actors get what the learner (1 CPU here)
# and the relabeler leave, at least one.
want=$(( $(nproc) - 2 > 0 ? $(nproc) - 2 : 1 ))
grep -q "learner 1 CPU(s), $want actor(s)" "$dir/job-$job.out" || fail "job 1's plan: $(grep slurm/run.sh "$dir/job-$job.out")"
[ -s "$dir/run1/logs/actor$((want - 1)).log" ] || fail "no log of actor $((want - 1)) of $want"

# 2. scancel in the middle, then the same submission again: it resumes. 20 steps, cancelled at
# the second: however fast a step runs, the cancel lands long before the last.
extra=(--set learner.steps=20)
job=$(submit "$dir/run2")
two_steps_of "$job" "$dir/run2/metrics.jsonl" "job 2"
scancel "$job"
for _ in $(seq 1 90); do gone "$job" && break; sleep 1; done
gone "$job" || fail "job 2 still in the queue 90 s after scancel"
done_steps=$(lines "$dir/run2/metrics.jsonl")
[ "$done_steps" -lt 20 ] || fail "job 2 finished before the scancel took effect; nothing to resume"
ls "$dir/run2/checkpoints" | grep -q step_ || fail "no checkpoint after scancel: $(tail -n 5 "$dir/run2/logs/learner.log")"
if pgrep -f "$dir/run2/config.yaml" > /dev/null; then fail "processes of job 2 outlived scancel: $(pgrep -af "$dir/run2/config.yaml")"; fi
submit "$dir/run2" --wait > /dev/null || fail "the resubmission failed: $(tail -n 5 "$dir/run2/logs/learner.log")"
[ "$(metric_steps "$dir/run2")" = "$(seq -s ' ' 1 20) " ] ||
  fail "after scancel at step $done_steps and resubmission the steps are '$(metric_steps "$dir/run2")', not 1..20 once each"
grep -q "resumed from" "$dir/run2/logs/learner.log" || fail "the resubmission did not resume"
grep -q "stopped after step" "$dir/run2/logs/learner.log" || fail "the cancelled learner did not stop cleanly: $(tail -n 5 "$dir/run2/logs/learner.log")"

# 3. The time limit's signal mid-run: a clean stop, then the job requeues itself and resumes.
extra=(--set learner.steps=20)
job=$(submit "$dir/run3")
two_steps_of "$job" "$dir/run3/metrics.jsonl" "job 3"
scancel -b -s USR1 "$job"
for _ in $(seq 1 400); do gone "$job" && break; sleep 1; done
gone "$job" || fail "job 3 still in the queue 400 s after its time-limit signal: $(squeue -j "$job"; cat "$dir/job-$job.out")"
[ "$(metric_steps "$dir/run3")" = "$(seq -s ' ' 1 20) " ] ||
  fail "after the time-limit signal and the requeue the steps are '$(metric_steps "$dir/run3")', not 1..20 once each: $(cat "$dir/job-$job.out")"
grep -q "requeued, it resumes by itself" "$dir/job-$job.out" || fail "job 3 did not requeue itself: $(cat "$dir/job-$job.out")"
grep -q "stopped after step" "$dir/run3/logs/learner.log" || fail "job 3's learner did not stop cleanly at the signal"
grep -q "resumed from" "$dir/run3/logs/learner.log" || fail "job 3's second start did not resume"
state=$(scontrol show job "$job" 2> /dev/null | tr ' ' '\n' | sed -n 's/^JobState=//p')
[ -z "$state" ] || [ "$state" = COMPLETED ] || fail "job 3 ended $state, not COMPLETED"

# 4. A plan's runs as a job array (one method x one seed here), its task signalled as the time
# limit would mid-run: it stops, requeues itself, trains its run to the end, then every
# checkpoint is evaluated, in lfh-experiment's layout.
cat > "$dir/plan.yaml" << PLAN
experiment: cmp
config: $dir/tiny.yaml
init: $src/data/base_policy
suites: [heldout_compose]
seeds: [1]
methods: [grpo]
eval_episodes: 1
torch_threads: 1
settings: {learner.steps: 10}
PLAN
[ "$("$bin/lfh-experiment" runs "$dir/plan.yaml" --runs "$dir" | wc -l)" = 1 ] || fail "lfh-experiment runs: not one run"
job=$(cd "$src" && sbatch --parsable --array=0 --export=ALL,LFH_BIN="$bin",LFH_SRC="$src" \
  -o "$dir/cmp-%A_%a.out" launch_scripts/slurm/comparison.sbatch "$dir/plan.yaml" --runs "$dir")
rd="$dir/cmp/heldout_compose/grpo/seed1"
two_steps_of "$job" "$rd/metrics.jsonl" "the array task"
scancel -b -s USR1 "${job}_0"
for _ in $(seq 1 400); do gone "$job" && break; sleep 1; done
gone "$job" || fail "the array task still queued 400 s after its signal: $(cat "$dir"/cmp-*.out)"
grep -q "requeued (restart 1), it resumes by itself" "$dir"/cmp-*.out || fail "the array task did not requeue: $(cat "$dir"/cmp-*.out)"
[ "$(metric_steps "$rd")" = "$(seq -s ' ' 1 10) " ] || fail "comparison run steps: '$(metric_steps "$rd")' $(cat "$dir"/cmp-*.out)"
[ ! -s "$rd/logs/relabeler.log" ] || fail "a GRPO run started a relabeler"
for s in $(seq 1 10); do
  [ "$(jq -r .suite "$rd/eval/step_$(printf %06d "$s").json" 2> /dev/null)" = heldout_compose ] ||
    fail "no evaluation of checkpoint $s: $(ls "$rd/eval" 2>&1; cat "$dir"/cmp-*.out)"
done
echo "test_slurm: passed (cancelled after $done_steps steps, resumed to 20; requeued at the time-limit signal and finished; a comparison array requeued, trained and evaluated)"
