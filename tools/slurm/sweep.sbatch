#!/bin/sh
#SBATCH --job-name=levitator-sweep
#SBATCH --output=levitator-sweep-%A_%a.out
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
# Add site options (--partition, --account, --time, --mem) on the sbatch
# command line, or here as more #SBATCH lines.
#
# A levitator sweep as a Slurm job array: each array task runs every N-th case
# of the sweep (levitator sweep --shard I/N), all tasks write into one DIR on a
# file system that every node sees, and a last job gathers DIR/summary.csv.
#
#   N=$(levitator sweep SWEEP.yaml --list --out DIR | wc -l)     # how many cases
#   jid=$(sbatch --parsable --array=0-$((T - 1)) tools/slurm/sweep.sbatch SWEEP.yaml DIR)
#   sbatch --dependency=afterok:$jid tools/slurm/sweep.sbatch --collect SWEEP.yaml DIR
#
# Choosing T, the array size: task I runs the cases I, I+T, I+2T, ... one
# after another, so T = N gives one case per task and a smaller T fewer,
# longer tasks.  Each task costs the scheduler a few seconds to start, so aim
# for tasks of a few minutes or more: T = N for long cases, T = N / 10 or so
# for cases of a few seconds.  T above N leaves tasks with nothing to do.
# Sites cap the array (MaxArraySize, often 1001) and the jobs one user may
# run at once; --array=0-999%50 runs at most 50 tasks at a time.
# The array must be 0-(T-1): the task id is the shard index, the task count
# the number of shards.
#
# Collecting: the --collect job writes DIR/summary.csv from
# DIR/cases/<k>/summary.json and names the missing cases (its exit status is
# then nonzero).  afterok starts it only if every task succeeded; use
# afterany to collect what there is even when some tasks failed.  Or collect
# by hand once squeue shows the array gone:
#   levitator sweep SWEEP.yaml --collect --out DIR
#
# Rerunning failed tasks: keep the shard count with SHARDS, e.g. when tasks 3
# and 7 of a 10-task array failed:
#   SHARDS=10 sbatch --array=3,7 tools/slurm/sweep.sbatch SWEEP.yaml DIR
#
# Without --array, the job runs the whole sweep on its --cpus-per-task cores
# (levitator sweep --jobs K) and writes DIR/summary.csv: no collect needed.
#
# Arguments: [--collect] SWEEP DIR [more levitator sweep options], or set the
# SWEEP and OUT environment variables instead of the first two (sbatch passes
# the environment to the job).  Relative paths are taken from the folder
# sbatch was called in (the job's working directory).
# LEVITATOR: the levitator binary (default: levitator on PATH).
# The local test cluster (tools/slurm/local-cluster.sh) runs this script in
# tests/batch/test_slurm.sh.
set -u

LEVITATOR=${LEVITATOR:-levitator}
mode=shard
if [ "${1:-}" = "--collect" ]; then mode=collect; shift; fi
if [ $# -ge 1 ]; then SWEEP=$1; shift; fi
if [ $# -ge 1 ]; then OUT=$1; shift; fi
if [ -z "${SWEEP:-}" ] || [ -z "${OUT:-}" ]; then
    echo "usage: sbatch --array=0-(T-1) tools/slurm/sweep.sbatch SWEEP.yaml DIR [sweep options]" >&2
    echo "       sbatch --dependency=afterok:JOBID tools/slurm/sweep.sbatch --collect SWEEP.yaml DIR" >&2
    echo "       (or SWEEP=... OUT=... in the environment)" >&2
    exit 2
fi

if [ "$mode" = collect ]; then
    echo "levitator-sweep: collect $SWEEP into $OUT on $(hostname)"
    exec "$LEVITATOR" sweep "$SWEEP" --collect --out "$OUT" "$@"
fi

if [ -n "${SHARDS:-}" ]; then
    # A rerun of some tasks of an earlier array: the ids are the shard indices.
    index=${SLURM_ARRAY_TASK_ID:?SHARDS is set but this is not an array task}
    count=$SHARDS
elif [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
    index=$SLURM_ARRAY_TASK_ID
    count=$SLURM_ARRAY_TASK_COUNT
    if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] ||
        [ "${SLURM_ARRAY_TASK_MAX:-}" != "$((count - 1))" ]; then
        echo "levitator-sweep: the array must be 0-(T-1) (got ids ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}," \
            "$count tasks); to rerun some tasks, set SHARDS=T" >&2
        exit 2
    fi
else
    # Not an array job: one job runs the whole sweep on the cores it was
    # given (sbatch --cpus-per-task=K), and writes DIR/summary.csv itself.
    jobs=${SLURM_CPUS_PER_TASK:-1}
    echo "levitator-sweep: $SWEEP into $OUT on $(hostname), $jobs at once (job ${SLURM_JOB_ID:-none})"
    exec "$LEVITATOR" sweep "$SWEEP" --out "$OUT" --jobs "$jobs" "$@"
fi

echo "levitator-sweep: shard $index/$count of $SWEEP into $OUT on $(hostname) (job ${SLURM_JOB_ID:-none})"
exec "$LEVITATOR" sweep "$SWEEP" --shard "$index/$count" --out "$OUT" "$@"
