#!/usr/bin/env bash
# `srl batch` on a real one-node Slurm cluster (scripts/slurm-local), against a plain local
# batch of the same files (experiments/tiny, with a curves figure added):
#   1. the script of `--emit slurm`, submitted with sbatch: one array task per run, then the
#      aggregation job; the same tables, figures and curves byte for byte, each run once;
#   2. `--shard auto` as srun steps of a 3-task job array: task K runs exactly the runs of
#      `--shard K/3`; aggregated by an srun step, the same results again;
#   2b. `--shard auto` in the 4 srun tasks of one job (SLURM_PROCID of SLURM_NTASKS): each
#      run once, the same results;
#   3. a task suspended mid-run, then requeued (as a preemption does): started again, it
#      resumes its run from the checkpoint and ends with the uninterrupted run's curve.
# The scratch folder's name has a space in it, and the emitted scripts are given absolute
# output folders in it, so that every path the scripts pass on is quoted.
# Exits 77 (a ctest skip) when no cluster can run here: not root, or slurm-wlm and munge are
# not installed.
#   slurm_batch_test.sh SRL_BINARY SOURCE_DIR
set -euo pipefail

if [ "${1:-}" != --on-cluster ]; then
  [ $# -eq 2 ] || { echo "usage: $0 SRL_BINARY SOURCE_DIR" >&2; exit 2; }
  if [ "$(id -u)" -ne 0 ]; then
    echo "skipped: a Slurm cluster needs root (slurmd starts the jobs)"
    exit 77
  fi
  for command in sbatch srun squeue scontrol sinfo slurmctld slurmd munged; do
    if ! command -v "$command" >/dev/null; then
      echo "skipped: no $command: slurm-wlm and munge are not installed (scripts/setup installs them)"
      exit 77
    fi
  done
  scratch="$(mktemp -d "${TMPDIR:-/tmp}/srl slurm test.XXXXXX")"
  trap 'rm -rf "$scratch"' EXIT
  # The cluster lives as long as the test: slurm-local stops it however the test ends.
  status=0
  "$2/scripts/slurm-local" run bash "$0" --on-cluster "$1" "$2" "$scratch" || status=$?
  exit "$status"
fi

srl="$2"
source_dir="$3"
cd "$4"
started=$SECONDS

fail() {
  echo "FAILED: $*" >&2
  exit 1
}

phase() {
  echo "$1 ($((SECONDS - started)) s)"
}

# Waits until none of the jobs is pending or running (10 minutes at most).
wait_for_jobs() {
  local ids deadline=$((SECONDS + 600))
  ids="$(IFS=,; echo "$*")"
  while [ -n "$(squeue -h -j "$ids" -o %i 2>/dev/null)" ]; do
    [ "$SECONDS" -lt "$deadline" ] || fail "jobs $ids still queued after 10 minutes"
    sleep 0.5
  done
}

# Every task of the job (each array task) ended COMPLETED with exit code 0.
expect_completed() {
  local records
  records="$(scontrol show job -o "$1")"
  [ -n "$records" ] || fail "job $1 is unknown to slurmctld"
  if grep -v "JobState=COMPLETED .*ExitCode=0:0" <<<"$records" >&2; then
    fail "job $1 has tasks that did not complete (above)"
  fi
}

# Results whose bytes are a function of the inputs equal the reference's: everything but
# manifests, logs, timings and checkpoints (they hold times and hosts), the run locks and
# Slurm's logs.
expect_same_results() {
  diff -r -x manifest.json -x log.txt -x timings.csv -x checkpoint.bin -x batch.lock -x run.lock \
    -x slurm "$1" "$2" >&2 || fail "$2 differs from $1 (above)"
}

# Every run of the reference was started exactly once (one header line in its log.txt).
expect_each_run_once() {
  local run starts
  for run in $(cd local/runs && find . -name log.txt | sed 's|^\./||; s|/log\.txt$||' | sort); do
    starts="$(grep -c '^== ' "$1/runs/$run/log.txt" || true)"
    [ "$starts" = 1 ] || fail "$1: run $run was started $starts times"
  done
}

# Submits an emitted script as a user does; sets $array and $aggregation to the job ids.
submit() {
  local answer
  answer="$(bash "$1")"
  [[ "$answer" =~ ^submitted\ job\ array\ ([0-9]+)\ and\ its\ aggregation,\ job\ ([0-9]+)$ ]] ||
    fail "unexpected answer of $1: $answer"
  array="${BASH_REMATCH[1]}"
  aggregation="${BASH_REMATCH[2]}"
}

mkdir -p experiments
cp "$source_dir/experiments/.srl-root" "$source_dir/experiments/base.srl" experiments/
cp -r "$source_dir/experiments/tiny" experiments/
printf 'figure curves {\n  kind = curves\n  title = "Learning curves"\n}\n' \
  >>experiments/tiny/variants.srl

# The reference: a plain batch on this machine.
"$srl" batch experiments/tiny --out local -j 2 --quiet
runs="$(find local/runs -name curve.csv | wc -l)"
[ "$runs" -gt 3 ] || fail "the local batch made $runs runs"
[ -s local/tiny_variants/curves.svg ] && [ -s local/tiny_variants/curves.png ] ||
  fail "the local batch drew no figure"
phase "local batch: $runs runs"

# 1. The job-array script.
"$srl" batch experiments/tiny --out "$PWD/cluster" --emit slurm >batch.sh
grep -q "^#SBATCH --array=1-$runs\$" batch.sh || fail "batch.sh has no array of $runs tasks"
submit batch.sh
wait_for_jobs "$array" "$aggregation"
expect_completed "$array"
expect_completed "$aggregation"
logs="$(ls cluster/slurm | grep -c "^${array}_[0-9]*\.log\$" || true)"
[ "$logs" = "$runs" ] || fail "$logs task logs in cluster/slurm, expected $runs"
expect_same_results local cluster
expect_each_run_once cluster
phase "emitted job array of $runs tasks and its aggregation"

# 2. --shard auto in srun steps of a job array with fewer tasks than runs.
job="$(sbatch --parsable --array=1-3 --output=steps-%a.log \
  --wrap "srun \"$srl\" batch experiments/tiny --out steps --shard auto")"
wait_for_jobs "$job"
expect_completed "$job"
for k in 1 2 3; do
  planned="$("$srl" batch experiments/tiny --out none --shard "$k/3" --dry-run |
    sed -n 's/^\* run \([^ ]*\) .*/\1/p' | sort)"
  executed="$(sed -n 's/^\[[0-9]*\/[0-9]*\] run \([^ ]*\) done$/\1/p' "steps-$k.log" | sort)"
  [ -n "$planned" ] && [ "$executed" = "$planned" ] ||
    fail "array task $k ran [$executed]; --shard $k/3 plans [$planned]"
done
srun "$srl" batch experiments/tiny --out steps --quiet
expect_same_results local steps
expect_each_run_once steps
phase "srun steps of a 3-task array"

# 2b. --shard auto in the srun tasks of one job: task t of T runs the runs of --shard t+1/T.
job="$(sbatch --parsable -n 4 --overcommit --output=tasks.log \
  --wrap "srun \"$srl\" batch experiments/tiny --out \"$PWD/tasks\" --shard auto")"
wait_for_jobs "$job"
expect_completed "$job"
executed="$(sed -n 's/^\[[0-9]*\/[0-9]*\] run \([^ ]*\) done$/\1/p' tasks.log | sort)"
planned="$("$srl" batch experiments/tiny --out none --dry-run |
  sed -n 's/^\* run \([^ ]*\) .*/\1/p' | sort)"
[ "$executed" = "$planned" ] || fail "the 4 srun tasks ran [$executed]; the plan has [$planned]"
"$srl" batch experiments/tiny --out tasks --quiet
expect_same_results local tasks
expect_each_run_once tasks
phase "4 srun tasks of one job"

# 3. Preempted and requeued: one run of 10 iterations, suspended once its curve has two
# iterations, requeued while suspended (which holds it: released at once).
mkdir -p experiments/requeue
sed 's/^experiment tiny_pendulum_state {/experiment requeued {/; s/seeds = 2/seeds = 1/;
     s/iterations = 2/iterations = 10/' experiments/tiny/pendulum_state.srl \
  >experiments/requeue/long.srl
"$srl" batch experiments/requeue --out requeue-local --quiet &
reference=$!
"$srl" batch experiments/requeue --out requeue --emit slurm >requeue.sh
submit requeue.sh
folder=requeue/runs/requeued/seed-0
deadline=$((SECONDS + 300))
until [ -f "$folder/curve.csv" ] && [ "$(wc -l <"$folder/curve.csv")" -ge 3 ]; do
  [ "$SECONDS" -lt "$deadline" ] || fail "the requeue run wrote no iteration in 5 minutes"
  sleep 0.05
done
scontrol suspend "${array}_1"
lines="$(wc -l <"$folder/curve.csv")"
[ "$lines" -lt 12 ] || fail "the run ended before it was suspended; nothing to resume"
cp "$folder/timings.csv" timings-before.csv
scontrol requeue "${array}_1"
scontrol release "${array}_1"
wait_for_jobs "$array" "$aggregation"
wait "$reference"
expect_completed "$array"
expect_completed "$aggregation"
scontrol show job -o "${array}_1" | grep -q " Restarts=1 " || fail "the task was not requeued"
[ "$(grep -c '^== ' "$folder/log.txt")" = 2 ] || fail "expected two starts in $folder/log.txt"
grep '^== ' "$folder/log.txt" | tail -n 1 | grep -q -- "--fresh" &&
  fail "the requeued task started its run afresh"
# The iterations done before the requeue were restored, not measured again: their timings
# (a timings row is written before its checkpoint, so the last one may be redone).
keep=$(($(wc -l <timings-before.csv) - 1))
[ "$(head -n "$keep" "$folder/timings.csv")" = "$(head -n "$keep" timings-before.csv)" ] ||
  fail "the timings of the iterations before the requeue changed: the run did not resume"
expect_same_results requeue-local requeue
phase "task requeued after $((lines - 2)) iterations resumed from its checkpoint"

echo "passed in $((SECONDS - started)) s"
