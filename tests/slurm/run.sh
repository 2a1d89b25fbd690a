#!/usr/bin/env bash
# The workflow on a real Slurm cluster: a single-node cluster on localhost
# (munged, slurmctld, slurmd of Debian's slurm-wlm), a small workflow run through
# `snakemake --workflow-profile profiles/slurm` with snakemake-executor-plugin-slurm,
# and the same workflow run locally in another scratch folder; the result tables
# (CSV) and linear models (npz) of both runs must be byte-identical.
#
# Needs root (apt-get, slurmd starts the jobs). Everything the cluster writes
# (configuration, munge key and socket, state, spool, logs) lives in a temporary
# folder; /etc/slurm/slurm.conf links to its configuration while the cluster runs
# (the script stops where a Slurm configuration exists), /etc/munge is not
# touched, and the daemons are stopped on exit, also on failure or interrupt.
#
# Settings (environment):
#   MOZZI_SLURM_STUDY      a parameter study (config/studies/<name>.yaml, e.g.
#                          smoke) built instead of the default targets.
#   MOZZI_SLURM_CONFIG     YAML mapping merged over tests/workflow_runner.py's
#                          SMALL_CONFIG for both runs (default: below).
#   MOZZI_SLURM_CONFIGFILE a configuration file of the workflow (relative to the
#                          project, e.g. a study's) used instead of the generated one.
#   MOZZI_SLURM_TARGETS    snakemake targets (default: below).
#   MOZZI_SLURM_ARGS       further snakemake arguments for both runs (e.g. --config k=v).
#   MOZZI_SLURM_JOBS       concurrent cluster jobs (default: the node's CPUs;
#                          the local run uses one core).
#   MOZZI_SLURM_ACCOUNT, MOZZI_SLURM_PARTITION  names of the test cluster's
#                          account and partition (default: mozzi_test).
#   MOZZI_SLURM_KEEP=1     keep the temporary folder (it is kept on failure anyway).
#   PYTHON                 interpreter with mozzi, snakemake and the plugin
#                          (default: .venv/bin/python).
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
PYTHON="${PYTHON:-$ROOT/.venv/bin/python}"
SNAKEMAKE="$(dirname "$PYTHON")/snakemake"
PROFILE="$ROOT/profiles/slurm"

# A few speeds, two sets (paper250 and one variant, so the comparison runs),
# no calibration, no identification, no benchmark: 8 rule jobs, 4 cluster jobs.
# With MOZZI_SLURM_STUDY=<name> (config/studies/<name>.yaml, e.g. smoke) the
# runs build that parameter study instead (target `studies`).
STUDY="${MOZZI_SLURM_STUDY:-}"
DEFAULT_CONFIG="{speeds: {start: 10.0, stop: 50.0, step: 10.0},
  parameter_sets: [paper250], variants: [paper250_rigid_frame],
  figure_formats: [png], benchmark: null,
  calibration: {enabled: false}, identification: {enabled: false}}"
CONFIG="${MOZZI_SLURM_CONFIG:-$DEFAULT_CONFIG}"
CONFIGFILE="${MOZZI_SLURM_CONFIGFILE:-}"
# The comparison of paper250 with its variant (linearise, modes, screw of both
# sets) and paper250's derived quantities (parameterise, a second component of
# the per_set group); or the study.
if [ -n "$STUDY" ]; then DEFAULT_TARGETS="studies"; else
  DEFAULT_TARGETS="compare results/paper250/derived.json"; fi
TARGETS="${MOZZI_SLURM_TARGETS:-$DEFAULT_TARGETS}"
EXTRA_ARGS="${MOZZI_SLURM_ARGS:-}"
ACCOUNT="${MOZZI_SLURM_ACCOUNT:-mozzi_test}"
PARTITION="${MOZZI_SLURM_PARTITION:-mozzi_test}"
export SOURCE_DATE_EPOCH="${SOURCE_DATE_EPOCH:-1700000000}"

say() { printf 'slurm test: %s\n' "$*"; }
fail() { say "FAILED: $*" >&2; exit 1; }

# compare_results <local results> <cluster results> <scratch folder>: the same
# CSV and npz files in both, byte-identical; every difference is reported.
compare_results() {
  local a="$1" b="$2" scratch="$3" rel n
  (cd "$a" && find . -type f \( -name '*.csv' -o -name '*.npz' \) | sort) >"$scratch/local.files"
  (cd "$b" && find . -type f \( -name '*.csv' -o -name '*.npz' \) | sort) >"$scratch/cluster.files"
  [ -s "$scratch/local.files" ] || fail "the local run wrote no CSV or npz"
  if ! diff -u "$scratch/local.files" "$scratch/cluster.files" >"$scratch/files.diff"; then
    cat "$scratch/files.diff"
    fail "the runs wrote different files"
  fi
  local different=()
  while read -r rel; do
    cmp -s "$a/$rel" "$b/$rel" || different+=("$rel")
  done <"$scratch/local.files"
  n="$(wc -l <"$scratch/local.files")"
  if [ "${#different[@]}" -gt 0 ]; then
    for rel in "${different[@]}"; do
      say "differs: $rel"
      case "$rel" in  # the first differing lines of a table
        *.csv) diff "$a/$rel" "$b/$rel" | head -n 6 || true ;;
      esac
    done
    fail "${#different[@]} of $n tables/npz differ between the local and the cluster run"
  fi
  say "$n tables and npz identical"
}

# `run.sh --compare <local results> <cluster results>`: the comparison alone.
if [ "${1:-}" = "--compare" ]; then
  SCRATCH="$(mktemp -d)"
  trap 'rm -rf "$SCRATCH"' EXIT
  compare_results "$2" "$3" "$SCRATCH"
  exit 0
fi

[ "$(id -u)" -eq 0 ] || fail "run as root (installs packages, starts slurmd)"
[ -x "$PYTHON" ] || fail "no interpreter $PYTHON (run 'make' first)"
"$PYTHON" -c "import snakemake_executor_plugin_slurm, snakemake_executor_plugin_slurm_jobstep" \
  2>/dev/null || fail "snakemake-executor-plugin-slurm is not installed in $PYTHON's \
environment (pip install -r requirements.lock)"

# --- packages ---------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
    || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  say "installing slurm-wlm and munge"
  # No service started by the packages' scripts (the test starts its own daemons).
  POLICY=/usr/sbin/policy-rc.d
  if [ ! -e "$POLICY" ]; then
    printf '#!/bin/sh\nexit 101\n' >"$POLICY" && chmod 755 "$POLICY"
    trap 'rm -f "$POLICY"' EXIT
  else
    POLICY=
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    slurm-wlm munge >/dev/null
  [ -z "$POLICY" ] || { rm -f "$POLICY"; trap - EXIT; }
fi

# --- cluster ----------------------------------------------------------------
TMP="$(mktemp -d /tmp/mozzi-slurm.XXXXXX)"
chmod 755 "$TMP"
PIDS=()
STATUS=1

stop_pid() {  # stop_pid <pid>: SIGTERM, up to 10 s to exit, then SIGKILL
  kill -TERM "$1" 2>/dev/null || return 0
  for _ in $(seq 50); do kill -0 "$1" 2>/dev/null || break; sleep 0.2; done
  kill -KILL "$1" 2>/dev/null
  wait "$1" 2>/dev/null
}

stop_cluster() {
  set +e
  local i pid
  # The runs, if still running (snakemake waits for running jobs: cancel them).
  for pid in "${CLUSTER_PID:-}" "${LOCAL_PID:-}"; do
    [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null
  done
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then
    scancel --full --quiet --user="$(id -un)" 2>/dev/null
    for _ in $(seq 50); do
      [ -z "$(squeue --noheader --states=RUNNING,COMPLETING 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  for pid in "${CLUSTER_PID:-}" "${LOCAL_PID:-}"; do
    [ -n "$pid" ] && stop_pid "$pid"
  done
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do  # slurmd, slurmctld, munged
    stop_pid "${PIDS[i]}"
  done
  # slurmstepd of a job still running (killed with its job by scancel normally)
  for pid in $(pgrep -f "^slurmstepd: \[" 2>/dev/null); do
    grep -qs "$TMP" "/proc/$pid/environ" && kill -KILL "$pid" 2>/dev/null
  done
  if [ "${LINKED:-0}" = 1 ] && [ "$(readlink "$SYSTEM_CONF")" = "$SLURM_CONF" ]; then
    rm -f "$SYSTEM_CONF"
  fi
  if [ "$STATUS" -eq 0 ] && [ "${MOZZI_SLURM_KEEP:-0}" != 1 ]; then
    rm -rf "$TMP"
  else
    say "kept $TMP (cluster logs: $TMP/log)"
  fi
}
trap 'stop_cluster' EXIT
trap 'exit 130' INT TERM

mkdir -p "$TMP"/{etc,state,spool,log,munge,run}
chmod 700 "$TMP/munge"
# Hardware of this machine as slurmd detects it (CPUs, sockets, cores, RealMemory).
NODE_LINE="$(slurmd -C | head -n 1)"
NODE="$(hostname -s)"
NODE_LINE="${NODE_LINE/NodeName=* CPUs=/NodeName=$NODE NodeAddr=127.0.0.1 CPUs=}"
CPUS="$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$NODE_LINE")"
MEMORY_MB="$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$NODE_LINE")"
JOBS="${MOZZI_SLURM_JOBS:-$CPUS}"
say "node $NODE: $CPUS CPUs, $MEMORY_MB MB"
# Slurm refuses a job asking more memory (--mem, the rules' mem_mb) than the node has.
MAX_MEM_MB="$(grep -ho 'mem_mb=[0-9]*' "$ROOT"/workflow/rules/*.smk | cut -d= -f2 | sort -n \
  | tail -n 1)"
[ "${MAX_MEM_MB:-0}" -le "$MEMORY_MB" ] \
  || fail "a rule asks mem_mb=$MAX_MEM_MB, more than this node's $MEMORY_MB MB"

# Munge with its own key and socket (a running system munged is left alone).
dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$TMP/munge/munge.key"
MUNGE_SOCKET="$TMP/munge/munge.socket"
munged --foreground --force --socket="$MUNGE_SOCKET" --key-file="$TMP/munge/munge.key" \
  --pid-file="$TMP/run/munged.pid" --seed-file="$TMP/munge/munged.seed" \
  --log-file="$TMP/log/munged.log" >"$TMP/log/munged.out" 2>&1 &
PIDS+=("$!")

# The configuration is in $TMP, and /etc/slurm/slurm.conf links to it while the
# cluster runs: the plugin's job step removes SLURM_* variables (SLURM_CONF too)
# before its srun, which then reads the default path. An existing configuration
# (a real Slurm installation) is never replaced.
export SLURM_CONF="$TMP/etc/slurm.conf"
SYSTEM_CONF=/etc/slurm/slurm.conf
if [ -e "$SYSTEM_CONF" ] || [ -L "$SYSTEM_CONF" ]; then
  OTHER="$(readlink "$SYSTEM_CONF" || true)"
  case "$OTHER" in
    /tmp/mozzi-slurm.*/etc/slurm.conf)  # another test cluster, or one killed
      OTHER_PID="$(cat "${OTHER%/etc/slurm.conf}/run/slurmctld.pid" 2>/dev/null || true)"
      [ -n "$OTHER_PID" ] && kill -0 "$OTHER_PID" 2>/dev/null \
        && fail "another test cluster is running ($OTHER)"
      rm -f "$SYSTEM_CONF" ;;
    *) fail "$SYSTEM_CONF exists: this machine has a Slurm configuration; run the test \
on a machine without one" ;;
  esac
fi
mkdir -p /etc/slurm
ln -s "$SLURM_CONF" "$SYSTEM_CONF"
LINKED=1
cat >"$SLURM_CONF" <<EOF
# Single-node test cluster (tests/slurm/run.sh).
ClusterName=mozzi
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=${MOZZI_SLURMCTLD_PORT:-6817}
SlurmdPort=${MOZZI_SLURMD_PORT:-6818}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/run/slurmctld.pid
SlurmdPidFile=$TMP/run/slurmd.pid
SlurmctldLogFile=$TMP/log/slurmctld.log
SlurmdLogFile=$TMP/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups (containers, CI machines): processes tracked by their parent ids.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
# No slurmdbd: the plugin queries job states with squeue, which lists finished
# jobs for MinJobAge seconds (the plugin uses squeue only if MinJobAge is at least
# three times its --slurm-init-seconds-before-status-checks).
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=600
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2
# CPUs and memory are consumed by jobs: --mem (the rules' mem_mb) must fit RealMemory.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
$NODE_LINE State=UNKNOWN
PartitionName=$PARTITION Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF

for _ in $(seq 50); do [ -S "$MUNGE_SOCKET" ] && break; sleep 0.1; done
[ -S "$MUNGE_SOCKET" ] || fail "munged did not start ($(cat "$TMP/log/munged.out"))"
slurmctld -D -c -f "$SLURM_CONF" >"$TMP/log/slurmctld.out" 2>&1 &
PIDS+=("$!")
for _ in $(seq 100); do scontrol ping >/dev/null 2>&1 && break; sleep 0.2; done
scontrol ping >/dev/null 2>&1 || fail "slurmctld did not start: $(tail -5 "$TMP/log/slurmctld.log")"
slurmd -D -f "$SLURM_CONF" -N "$NODE" >"$TMP/log/slurmd.out" 2>&1 &
PIDS+=("$!")
for _ in $(seq 100); do
  sinfo --noheader --states=idle --format=%n 2>/dev/null | grep -qx "$NODE" && break
  sleep 0.2
done
sinfo --noheader --states=idle --format=%n | grep -qx "$NODE" \
  || fail "node $NODE not idle: $(sinfo -N -l 2>&1) $(tail -5 "$TMP/log/slurmd.log")"
say "cluster up ($(sinfo --version))"

# --- the two runs -----------------------------------------------------------
prepare() {  # prepare <folder>: the workflow and its configuration in <folder>
  "$PYTHON" - "$ROOT" "$1" "$CONFIG" "$STUDY" <<'EOF'
import json
import sys
from pathlib import Path

import yaml

root, folder, config, study = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3], sys.argv[4]
sys.path.insert(0, str(root / "tests"))
from workflow_runner import SMALL_CONFIG, prepare_workdir

overrides = yaml.safe_load(config) or {}
schema = json.loads((root / "workflow/schemas/config.schema.json").read_text())
if study or "studies" in schema.get("properties", {}):
    # only the chosen study (config/config.yaml's studies may need the calibration)
    overrides.setdefault("studies", [study] if study else [])
prepare_workdir(folder, {**SMALL_CONFIG, **overrides})
EOF
}

LOCAL="$TMP/local"
CLUSTER="$TMP/cluster"
prepare "$LOCAL"
prepare "$CLUSTER"
CONFIG_ARG="test_config.yaml"
[ -z "$CONFIGFILE" ] || CONFIG_ARG="$CONFIGFILE"
read -r -a TARGET_ARGS <<<"$TARGETS"
read -r -a MORE_ARGS <<<"$EXTRA_ARGS"
# Targets before the further arguments (options such as --config take lists).
COMMON=(--snakefile Snakefile --configfile "$CONFIG_ARG" --rerun-incomplete
        "${TARGET_ARGS[@]}" "${MORE_ARGS[@]}")

# The local run (one core) runs alongside the cluster run, which mostly waits
# for the plugin's status checks (their interval grows by 10 s while no job ends).
say "local run in $LOCAL (one core, alongside the cluster run)"
(cd "$LOCAL" && exec "$SNAKEMAKE" --workflow-profile none --cores 1 "${COMMON[@]}") \
  >"$TMP/log/local.log" 2>&1 &
LOCAL_PID=$!

# The cluster run: the profile unchanged; the test cluster's account and
# partition on the command line, and fast status checks (the plugin's
# defaults suit a busy cluster: first check after 40 s).
say "cluster run in $CLUSTER"
t0=$SECONDS
(cd "$CLUSTER" && exec "$SNAKEMAKE" --workflow-profile "$PROFILE" --jobs "$JOBS" \
  --default-resources "slurm_account='$ACCOUNT'" "slurm_partition='$PARTITION'" \
  --slurm-status-command squeue --slurm-init-seconds-before-status-checks 2 \
  --seconds-between-status-checks 2 --slurm-keep-successful-logs \
  "${COMMON[@]}") >"$TMP/log/cluster.log" 2>&1 &
CLUSTER_PID=$!  # in the background: a signal to this script is handled at once
wait "$CLUSTER_PID" \
  || { tail -60 "$TMP/log/cluster.log"; fail "cluster run (log: $TMP/log/cluster.log)"; }
CLUSTER_PID=
say "cluster run: $((SECONDS - t0)) s"
wait "$LOCAL_PID" || { tail -40 "$TMP/log/local.log"; fail "local run"; }
LOCAL_PID=
say "local run: $(sed -n 's/^Elapsed time: \([0-9:]*\).*/\1/p' "$TMP/log/local.log")"

# --- checks -----------------------------------------------------------------
# Every job ran in Slurm: the jobs slurmctld completed, with exit code 0.
SUBMITTED="$(grep -c "Job .* has been submitted with SLURM jobid" "$TMP/log/cluster.log" || true)"
COMPLETED="$(squeue --noheader --states=all --format='%i %T' | grep -c ' COMPLETED$' || true)"
NOT_COMPLETED="$(squeue --noheader --states=all --format='%i %T %j' | grep -vc ' COMPLETED ' || true)"
say "cluster jobs: $SUBMITTED submitted, $COMPLETED completed"
[ "$SUBMITTED" -gt 0 ] || fail "no job was submitted to Slurm"
[ "$COMPLETED" -eq "$SUBMITTED" ] && [ "$NOT_COMPLETED" -eq 0 ] \
  || fail "not every Slurm job completed: $(squeue --noheader --states=all)"
# The profile's groups ran as cluster jobs (one per set and component), if
# the targets need a grouped rule.
GROUPED="$("$PYTHON" -c 'import sys, yaml
print("|".join(yaml.safe_load(open(sys.argv[1]))["groups"]))' "$PROFILE/profile.yaml")"
if grep -qE "^localrule ($GROUPED):" "$TMP/log/local.log"; then
  GROUP_LOGS="$(find "$CLUSTER/.snakemake/slurm_logs" -path '*/group_*' -name '*.log' | wc -l)"
  say "group jobs: $GROUP_LOGS ($(cd "$CLUSTER/.snakemake/slurm_logs" && ls -d group_* \
    2>/dev/null | tr '\n' ' '))"
  [ "$GROUP_LOGS" -gt 0 ] || fail "no group job in the cluster run (profile groups: $GROUPED)"
fi

# Same result tables and linear models, byte for byte.
compare_results "$LOCAL/results" "$CLUSTER/results" "$TMP"
say "passed: the local and the cluster run agree ($SECONDS s)"
STATUS=0
