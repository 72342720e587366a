#!/usr/bin/env bash
# The workflow on a real SLURM: starts a private single-node SLURM on this machine (Debian's
# slurm-wlm + munge, slurmctld and slurmd on 127.0.0.1), runs the config/ci.yaml grid
# through `snakemake --profile profiles/slurm` (snakemake-executor-plugin-slurm) in a
# temporary copy of the checkout, checks that every job went through SLURM (the job ids the
# plugin logged, each COMPLETED in SLURM's own job-completion log), runs the same grid
# locally (--cores 2) in a second copy and compares the sweep datasets value for value.
# Cleans up the daemons it started, whatever happens (trap).
#
#   .ci/slurm_test.sh              needs root (apt-get, daemons) and python with snakemake
#                                  (the project venv: activate it, or PYTHON=.venv/bin/python)
#   KEEP=1 .ci/slurm_test.sh       keep the temporary directory (logs, both runs)
#   TARGET=all .ci/slurm_test.sh   every rule (figures, checks) instead of `simulations`
#                                  (~3 min more per run on 2 cores; the comparison is the same)
#   SLURM_RUN_ARGS="--groups simulate=sims --group-components sims=2" .ci/slurm_test.sh
#                                  extra arguments for the SLURM run (here: job groups)
#
# Everything lives in a temporary directory: munged listens on a socket in it (own key),
# slurmctld/slurmd on free ports, state, spool and logs there, SLURM_CONF points the
# clients at its slurm.conf. The one thing outside: /etc/slurm/slurm.conf, a symlink to it
# for the duration of the run (the plugin's job step drops SLURM_CONF, see below); the
# script refuses to run if that path is taken, i.e. on a machine with a real SLURM, and
# runs one at a time (a lock). A system munge, if any, is not touched.
#
# Job states: the plugin (2.8.0) can poll `squeue` instead of `sacct` when MinJobAge is long
# enough (>= 3 x the first status-check delay), so no slurmdbd/database is needed: this
# cluster has no accounting storage, MinJobAge=600, and the run passes
# --slurm-status-command squeue. SLURM's job-completion log (jobcomp/filetxt) is the
# independent record the assertions read.
# The whole script is one { ... } block, read before it runs: editing the file during a
# run cannot change what that run does.
{
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
export PATH="$PATH:/usr/sbin:/sbin"
TARGET=${TARGET:-simulations}
T0=$(date +%s)
say() { printf '[slurm_test %4ss] %s\n' "$(($(date +%s) - T0))" "$*"; }
die() { say "FAIL: $*" >&2; exit 1; }

# ------------------------------------------------------------------ python, plugin
if [ -n "${PYTHON:-}" ]; then
    PY=$PYTHON
elif [ -n "${VIRTUAL_ENV:-}" ]; then
    PY=$VIRTUAL_ENV/bin/python
elif [ -x "$ROOT/.venv/bin/python" ]; then
    PY=$ROOT/.venv/bin/python
else
    PY=$(command -v python3)
fi
PYBIN=$(dirname "$PY")
export PATH="$PYBIN:$PATH"
"$PY" -c "import snakemake" 2>/dev/null || die "no snakemake for $PY (activate the project venv)"
if ! "$PY" -c "import snakemake_executor_plugin_slurm" 2>/dev/null; then
    say "installing envs/requirements-slurm.txt"
    "$PY" -m pip install -q -r "$ROOT/envs/requirements-slurm.txt"
fi

# ------------------------------------------------------------------ packages
need=()
for cmd in munged:munge slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client; do
    command -v "${cmd%%:*}" >/dev/null 2>&1 || need+=("${cmd##*:}")
done
if [ ${#need[@]} -gt 0 ]; then
    [ "$(id -u)" -eq 0 ] || die "needs root to install ${need[*]}"
    say "apt-get install slurm-wlm munge"
    export DEBIAN_FRONTEND=noninteractive
    # policy-rc.d 101: the packages' maintainer scripts must not start the system daemons
    policy_rc=0
    if [ ! -e /usr/sbin/policy-rc.d ]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod +x /usr/sbin/policy-rc.d
        policy_rc=1
    fi
    apt-get install -y -qq slurm-wlm munge >/dev/null 2>&1 ||
        { apt-get update -qq >/dev/null && apt-get install -y -qq slurm-wlm munge >/dev/null; }
    [ "$policy_rc" -eq 0 ] || rm -f /usr/sbin/policy-rc.d
fi
[ "$(id -u)" -eq 0 ] || die "needs root (slurmd runs the jobs as the submitting user, root here)"

# ------------------------------------------------------------------ cluster
TMP=$(mktemp -d /tmp/pipeclog-slurm.XXXXXX)
chmod 755 "$TMP"
PIDS=()
cleanup() {
    rc=$?
    set +e
    if [ -n "${SLURM_CONF:-}" ] && [ -e "$SLURM_CONF" ]; then
        # the jobs left on this private cluster (SLURM_CONF), if the run was interrupted
        squeue -h -o %i 2>/dev/null | xargs -r scancel --quiet 2>/dev/null
    fi
    # daemons in reverse start order: slurmd, slurmctld, munged; then any job step left
    for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
        kill "${PIDS[i]}" 2>/dev/null
    done
    for pid in "${PIDS[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null
    done
    # the same daemons by their pid files (in case a pid above was not the daemon's own)
    for f in "$TMP/slurmd.pid" "$TMP/slurmctld.pid" "$TMP/munge/munged.pid"; do
        [ -s "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null
    done
    # anything else the daemons started (job steps): they carry this cluster's SLURM_CONF
    for env in /proc/[0-9]*/environ; do
        pid=${env#/proc/}; pid=${pid%/environ}
        [ "$pid" = $$ ] || [ "$pid" = "$BASHPID" ] && continue
        tr '\0' '\n' 2>/dev/null <"$env" | grep -qxF "SLURM_CONF=$TMP/slurm.conf" &&
            kill -9 "$pid" 2>/dev/null
    done
    if [ -n "${ETC_LINK:-}" ] && [ "$(readlink /etc/slurm/slurm.conf)" = "$TMP/slurm.conf" ]; then
        rm -f /etc/slurm/slurm.conf
    fi
    if [ "$rc" -ne 0 ]; then
        for log in slurmctld.log slurmd.log; do
            [ -e "$TMP/log/$log" ] && { echo "--- tail $TMP/log/$log"; tail -n 20 "$TMP/log/$log"; }
        done
    fi
    if [ "$rc" -ne 0 ] || [ -n "${KEEP:-}" ]; then
        say "kept $TMP"
    else
        rm -rf "$TMP"
    fi
    say "exit $rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$TMP"/{munge,state,spool,log}
chmod 755 "$TMP/munge"
dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$TMP/munge/munge.key"
MUNGE_SOCKET=$TMP/munge/munge.socket
# the daemons get their own sessions (setsid): a SIGINT to this script's process group
# (Ctrl-C, the pytest wrapper's timeout) reaches snakemake (timeout --foreground), which
# then still has a controller to cancel its jobs with (SIGINT: Snakemake cancels them;
# SIGTERM: it waits for them); the trap stops the daemons afterwards, by pid
setsid munged --foreground --force --socket="$MUNGE_SOCKET" --key-file="$TMP/munge/munge.key" \
    --pid-file="$TMP/munge/munged.pid" --seed-file="$TMP/munge/munge.seed" \
    --log-file="$TMP/log/munged.log" --num-threads=2 >>"$TMP/log/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$MUNGE_SOCKET" ] && break; sleep 0.1; done
[ -S "$MUNGE_SOCKET" ] || die "munged did not start ($TMP/log/munged.log)"

read -r CTLD_PORT SLURMD_PORT < <("$PY" - <<'EOF'
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks:
    s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in socks))
EOF
)
# the node: 2 CPUs (the jobs are single-threaded, the grid is tiny), memory for two
# simulate jobs or one aggregate at a time, capped at what the machine has
REAL_MB=$(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo)
NODE_MB=$((REAL_MB < 4000 ? REAL_MB : 4000))
export SLURM_CONF=$TMP/slurm.conf
# ... and at the default path as well: the plugin's job step (slurm-jobstep 0.6.1) drops
# every SLURM_* variable, SLURM_CONF included, before its `srun`, which then finds the
# cluster only at /etc/slurm/slurm.conf (or configless), as on a real cluster. So this
# test claims that path for its duration (a symlink, removed on exit; refused if the path
# is taken) and runs one at a time (lock).
mkdir -p /run/lock
exec 9>/run/lock/pipeclog-slurm-test.lock
flock -w 600 9 || die "another .ci/slurm_test.sh holds /run/lock/pipeclog-slurm-test.lock"
if [ -e /etc/slurm/slurm.conf ] || [ -L /etc/slurm/slurm.conf ]; then
    case $(readlink /etc/slurm/slurm.conf || true) in
    /tmp/pipeclog-slurm.*/slurm.conf) # left by a killed run (we hold the lock: not in use)
        rm -f /etc/slurm/slurm.conf ;;
    *) die "/etc/slurm/slurm.conf exists (a real SLURM here?); this test does not replace it" ;;
    esac
fi
mkdir -p /etc/slurm
ln -s "$SLURM_CONF" /etc/slurm/slurm.conf
ETC_LINK=1
cat >"$SLURM_CONF" <<EOF
ClusterName=pipeclogci
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/slurmctld.pid
SlurmdPidFile=$TMP/slurmd.pid
SlurmctldLogFile=$TMP/log/slurmctld.log
SlurmdLogFile=$TMP/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$TMP/log/jobcomp.log
MinJobAge=600
ReturnToService=2
KillWait=5
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=$NODE_MB State=UNKNOWN
PartitionName=ci Nodes=localhost Default=YES MaxTime=60 State=UP
EOF
setsid slurmctld -D -i -f "$SLURM_CONF" >>"$TMP/log/slurmctld.out" 2>&1 &
PIDS+=($!)
setsid slurmd -D -N localhost -f "$SLURM_CONF" >>"$TMP/log/slurmd.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 60); do
    state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.5
done
[ "$state" = idle ] || die "node not idle after 30 s (sinfo: '${state:-no answer}')"
say "SLURM up: $(sinfo -h -o '%P %D %c cpus %m MB %T') (SLURM_CONF=$SLURM_CONF)"

# ------------------------------------------------------------------ the two runs
copy() { # a copy of the working tree (tracked and untracked, not ignored files) and .git
    mkdir -p "$1"
    (cd "$ROOT" && git ls-files -coz --exclude-standard | tar --null -T - -cf -) | tar -xf - -C "$1"
    cp -a "$ROOT/.git" "$1/.git"
}
copy "$TMP/slurm"
copy "$TMP/local"

# the jobs and the Snakefile import this copy's package, not an installed one
say "SLURM run: snakemake $TARGET --profile profiles/slurm ${SLURM_RUN_ARGS:-}"
t_slurm=$(date +%s)
(
    cd "$TMP/slurm"
    export PYTHONPATH=$TMP/slurm/src NUMBA_NUM_THREADS=1
    # --slurm-init-seconds-before-status-checks 2: poll every few seconds (40 s by
    # default); --restart-times 0: a failure fails the test instead of being retried
    # (the target first: --configfile and others take several values)
    timeout --foreground 480 snakemake "$TARGET" --profile profiles/slurm --configfile config/ci.yaml \
        --slurm-status-command squeue --slurm-init-seconds-before-status-checks 2 \
        --slurm-keep-successful-logs --restart-times 0 ${SLURM_RUN_ARGS:-}
) >"$TMP/slurm.log" 2>&1 || { tail -n 40 "$TMP/slurm.log"; die "the SLURM run failed ($TMP/slurm.log)"; }
t_slurm=$(($(date +%s) - t_slurm))
say "SLURM run done in ${t_slurm} s"

say "local run: snakemake $TARGET --cores 2"
t_local=$(date +%s)
(
    cd "$TMP/local"
    export PYTHONPATH=$TMP/local/src NUMBA_NUM_THREADS=1
    timeout --foreground 300 snakemake "$TARGET" --cores 2 --configfile config/ci.yaml
) >"$TMP/local.log" 2>&1 || { tail -n 40 "$TMP/local.log"; die "the local run failed ($TMP/local.log)"; }
t_local=$(($(date +%s) - t_local))
say "local run done in ${t_local} s"

# ------------------------------------------------------------------ checks
say "checking"
"$PY" - "$TMP" <<'EOF'
import re
import sys
from pathlib import Path

import xarray as xr

tmp = Path(sys.argv[1])
log = (tmp / "slurm.log").read_text()

# 1. every job went through SLURM: Snakemake's job ids <-> SLURM job ids (plugin log) <->
#    SLURM's job-completion log (written by slurmctld) <-> the jobs each SLURM job ran
#    (--target-jobs in its SLURM log) <-> the chunk files
sub = re.findall(r"Job (\S+) has been submitted with SLURM jobid (\d+) \(log: (\S+)\)\.", log)
assert sub, "no job was submitted to SLURM"
groups = sum(not job.isdigit() for job, _, _ in sub)  # a group job's id is a uuid
ids = [int(slurm_id) for _, slurm_id, _ in sub]
assert len(set(ids)) == len(ids), f"a SLURM job id twice: {ids}"
comp = {}
for line in (tmp / "log" / "jobcomp.log").read_text().splitlines():
    f = dict(kv.split("=", 1) for kv in line.split() if "=" in kv)
    comp[int(f["JobId"])] = f
missing = sorted(set(ids) - comp.keys())
assert not missing, f"SLURM job ids in the Snakemake log but not in jobcomp: {missing}"
bad = {j: comp[j]["JobState"] for j in ids if comp[j]["JobState"] != "COMPLETED"}
assert not bad, f"SLURM jobs not COMPLETED: {bad}"
ran = []  # rule:wildcards of every job run inside a SLURM job
for _, slurm_id, slurm_log in sub:
    text = Path(slurm_log).read_text()
    m = re.search(r"--target-jobs (.*?) --", text)
    assert m, f"SLURM job {slurm_id}: no --target-jobs in {slurm_log}"
    ran += m.group(1).split()
rules = re.findall(r"^rule (\w+):", log, flags=re.M)  # non-local jobs (group members: not)
if not groups:
    assert len(sub) == len(rules) == len(ran), f"{len(rules)} jobs, {len(sub)} SLURM jobs"
sims = {t for t in ran if t.startswith("simulate:")}
chunks = sorted((tmp / "slurm" / "results" / "ci" / "chunks").rglob("*.nc"))
assert len(sims) == len(chunks) > 0, f"{len(sims)} simulate jobs, {len(chunks)} chunk files"
print(
    f"  {len(ran)} jobs ({len(sims)} simulate) ran in {len(sub)} SLURM jobs"
    + (f" ({groups} group jobs)" if groups else "")
    + f", all COMPLETED in SLURM's jobcomp log; SLURM job ids {min(ids)}..{max(ids)}"
)

# 2. the same datasets, value for value; cost variables and the history attribute differ
COST = ["wall_seconds", "core_seconds", "cpu_seconds", "core_seconds_per_trial"]


def load(path):
    ds = xr.open_dataset(path, decode_timedelta=False)
    ds = ds.drop_vars([v for v in COST if v in ds.variables]).load()
    ds.close()
    ds.attrs.pop("history", None)
    return ds


n = 0
for sub in ("sweeps", "chunks"):
    a = sorted(p.relative_to(tmp / "slurm") for p in (tmp / "slurm/results/ci" / sub).rglob("*.nc"))
    b = sorted(p.relative_to(tmp / "local") for p in (tmp / "local/results/ci" / sub).rglob("*.nc"))
    assert a == b and a, f"results/ci/{sub}: different files\n  slurm {a}\n  local {b}"
    for rel in a:
        x, y = load(tmp / "slurm" / rel), load(tmp / "local" / rel)
        try:
            xr.testing.assert_identical(x, y)
        except AssertionError as e:
            raise AssertionError(f"{rel} differs between the SLURM and the local run:\n{e}")
        n += 1
sweeps = [p.name for p in sorted((tmp / "slurm/results/ci/sweeps").glob("*.nc"))]
print(f"  {n} datasets identical to the local run (sweeps {', '.join(sweeps)} and their chunks)")
EOF
say "PASS (SLURM run ${t_slurm} s, local run ${t_local} s)"
exit 0
}
