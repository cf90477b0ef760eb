#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, from Debian's packages, for running and testing
# the workflow's Slurm profile without a real cluster:
#
#   bash scripts/slurm-local.sh start [DIR]    # installs the packages (as root) if missing,
#                                              # starts munged, MariaDB, slurmdbd, slurmctld, slurmd
#   source DIR/env                             # SLURM_CONF for sbatch, squeue, sacct, snakemake
#   bash scripts/slurm-local.sh status [DIR]
#   bash scripts/slurm-local.sh stop [DIR]     # stops them (by PID) and removes DIR
#   bash scripts/slurm-local.sh install        # only the packages (exit 3 if they cannot be)
#
# DIR (default: $SLURM_LOCAL_DIR, else /tmp/slurm-local-$USER) holds every piece of state: the
# configuration, the munge key and socket, the database, spool, logs, PID files and PMIx's
# per-step scratch folders. `start`
# creates it and refuses one that exists (a running cluster, or a folder it did not create);
# `stop` removes it only if it carries this script's marker (KEEP=1 keeps it, e.g. for the logs).
# Nothing outside DIR is written or started; the system's own munge/slurm services are left
# alone. Ports (TCP, 127.0.0.1): SLURM_LOCAL_PORT (default 16817) and the next three.
# Accounting: SLURM_LOCAL_ACCOUNTING=slurmdbd (slurmdbd with a private MariaDB), none (sacct
# asks slurmctld, which keeps finished jobs for MinJobAge = 600 s) or auto (the default:
# slurmdbd, and none with a warning where slurmdbd cannot use the installed MariaDB, as Debian
# 13's slurmdbd 24.11 with MariaDB 11.8).
# One node with the machine's cores and memory (`slurmd -C`), partition `local`, cluster
# `local`, account `local`, MpiDefault=pmix, accounting through slurmdbd (the Snakemake
# executor asks sacct for job states).
set -euo pipefail

cmd=${1:-}
USER=${USER:-$(id -un)}
DIR=${2:-${SLURM_LOCAL_DIR:-/tmp/slurm-local-$USER}}
PORT=${SLURM_LOCAL_PORT:-16817}
CTLD_PORT=$PORT DAEMON_PORT=$((PORT + 1)) DBD_PORT=$((PORT + 2)) SQL_PORT=$((PORT + 3))
MARKER=.slurm-local
DAEMONS=(slurmd slurmctld slurmdbd mariadbd munged)   # stop order
ACCOUNTING=${SLURM_LOCAL_ACCOUNTING:-auto}
PACKAGES=(slurm-wlm slurmdbd munge mariadb-server slurm-client)

die() { echo "slurm-local: error: $*" >&2; exit 2; }
say() { echo "slurm-local: $*"; }

usage() {
    sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
    exit 2
}

install_packages() {
    local missing=()
    for p in "${PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    if [ "$(id -u)" -ne 0 ] || ! command -v apt-get > /dev/null; then
        echo "slurm-local: error: missing packages: ${missing[*]} (install them as root: apt-get install ${missing[*]})" >&2
        exit 3
    fi
    say "installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    local log
    log=$(mktemp /tmp/slurm-local-apt.XXXXXX)
    apt-get update -qq > "$log" 2>&1 || { tail -5 "$log" >&2; echo "slurm-local: error: apt-get update failed" >&2; exit 3; }
    # policy-rc.d 101: the packages' own services are not started (ours run from DIR)
    local policy=/usr/sbin/policy-rc.d made_policy=0
    if [ ! -e "$policy" ]; then printf '#!/bin/sh\nexit 101\n' > "$policy"; chmod 755 "$policy"; made_policy=1; fi
    if ! apt-get install -y -qq --no-install-recommends "${missing[@]}" >> "$log" 2>&1; then
        [ $made_policy -eq 0 ] || rm -f "$policy"
        tail -5 "$log" >&2
        echo "slurm-local: error: apt-get install ${missing[*]} failed" >&2
        exit 3
    fi
    [ $made_policy -eq 0 ] || rm -f "$policy"
    rm -f "$log"
}

# wait until CMD succeeds (up to $2 tries of 0.5 s); $1 names what we wait for
wait_for() {
    local what=$1 tries=$2; shift 2
    for _ in $(seq "$tries"); do
        if "$@" >/dev/null 2>&1; then return 0; fi
        sleep 0.5
    done
    die "$what did not come up; see the logs in $DIR/log"
}

pid_alive() { local pid; pid=$(cat "$1" 2>/dev/null) && [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; }

start() {
    [ ! -e "$DIR" ] || die "$DIR exists (a running local cluster, or a folder this script did not create): stop it or choose another DIR"
    for p in $CTLD_PORT $DAEMON_PORT $DBD_PORT $SQL_PORT; do
        if (exec 3<>/dev/tcp/127.0.0.1/$p) 2>/dev/null; then
            die "port $p is in use (set SLURM_LOCAL_PORT to a free range of four)"
        fi
    done
    install_packages
    mkdir -p "$DIR"
    touch "$DIR/$MARKER"
    DIR=$(cd "$DIR" && pwd)
    mkdir -p "$DIR"/{etc,munge,log,run,db,ctld,spool,tmp}
    chmod 700 "$DIR/munge"
    local host cores node mem
    host=$(hostname -s)
    node=$(slurmd -C | head -1)
    mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$node")
    # leave 1 GiB to the daemons and the system
    node="${node/RealMemory=$mem/RealMemory=$((mem > 2048 ? mem - 1024 : mem))}"
    cores=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$node")
    # the controller reaches the node at 127.0.0.1, whether or not the host name resolves

    say "munged"
    dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$DIR/munge/munge.key"
    munged --force --socket="$DIR/munge/socket" --key-file="$DIR/munge/munge.key" \
        --pid-file="$DIR/run/munged.pid" --log-file="$DIR/log/munged.log" --seed-file="$DIR/munge/seed" \
        --origin=127.0.0.1
    wait_for munged 20 munge -S "$DIR/munge/socket" -n

    local auth="AuthType=auth/munge
AuthInfo=socket=$DIR/munge/socket"
    case "$ACCOUNTING" in auto|slurmdbd|none) ;; *) die "SLURM_LOCAL_ACCOUNTING=$ACCOUNTING: one of auto, slurmdbd, none" ;; esac
    local accounting="AccountingStorageType=accounting_storage/none"
    if [ "$ACCOUNTING" != none ]; then
        start_slurmdbd "$auth"
        if [ "$ACCOUNTING" = auto ] && ! pid_alive "$DIR/run/slurmdbd.pid" \
                && grep -q "_check_mysql_concat_is_sane" "$DIR/log/slurmdbd.log" 2>/dev/null; then
            echo "slurm-local: warning: this slurmdbd cannot use the installed MariaDB ($(grep -m1 'mysql_query failed' "$DIR/log/slurmdbd.log" | cut -c1-120)); accounting falls back to slurmctld (accounting_storage/none)" >&2
            kill "$(cat "$DIR/run/mariadbd.pid")" 2>/dev/null || true
            ACCOUNTING=none
        elif ! pid_alive "$DIR/run/slurmdbd.pid"; then
            die "slurmdbd did not come up; see $DIR/log/slurmdbd.log"
        else
            ACCOUNTING=slurmdbd
            accounting="AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort=$DBD_PORT
AccountingStoragePass=$DIR/munge/socket"
        fi
    fi
    write_slurm_conf "$auth" "$accounting" "$host" "$node"
    export SLURM_CONF=$DIR/etc/slurm.conf
    if [ "$ACCOUNTING" != none ]; then
        wait_for slurmdbd 60 sacctmgr -n list cluster
        sacctmgr -i add cluster local > /dev/null
        sacctmgr -i add account local Description=local Organization=local > /dev/null
        sacctmgr -i add user "$USER" Account=local DefaultAccount=local > /dev/null
    fi

    say "slurmctld (port $CTLD_PORT), slurmd"
    slurmctld
    wait_for slurmctld 60 scontrol ping
    slurmd
    wait_for "the node" 60 bash -c "sinfo -h -N -o %t | grep -qx idle"
    say "up: node $host, $cores cores, partition local, account local, accounting $ACCOUNTING"
    say "use it with: source $DIR/env"
}

# MariaDB in DIR and slurmdbd on it (their PID files in DIR/run); $1: the auth lines
start_slurmdbd() {
    local auth=$1
    say "MariaDB (port $SQL_PORT)"
    mariadb-install-db --no-defaults --user="$USER" --datadir="$DIR/db" \
        --auth-root-authentication-method=socket > "$DIR/log/mariadb-install.log" 2>&1 \
        || die "mariadb-install-db failed: see $DIR/log/mariadb-install.log"
    mariadbd --no-defaults --user="$USER" --datadir="$DIR/db" --socket="$DIR/run/mysqld.sock" \
        --port="$SQL_PORT" --bind-address=127.0.0.1 --pid-file="$DIR/run/mariadbd.pid" \
        --log-error="$DIR/log/mariadbd.log" --innodb-buffer-pool-size=256M --innodb-lock-wait-timeout=900 > /dev/null 2>&1 &
    wait_for MariaDB 60 mariadb --no-defaults --socket="$DIR/run/mysqld.sock" -u "$USER" -e "select 1"
    local pass
    pass=$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')
    mariadb --no-defaults --socket="$DIR/run/mysqld.sock" -u "$USER" -e \
        "CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$pass';
         GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1'; FLUSH PRIVILEGES;"

    cat > "$DIR/etc/slurmdbd.conf" <<EOF
# written by scripts/slurm-local.sh
$auth
DbdHost=localhost
DbdAddr=127.0.0.1
DbdPort=$DBD_PORT
SlurmUser=$USER
PidFile=$DIR/run/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$SQL_PORT
StorageUser=slurm
StoragePass=$pass
StorageLoc=slurm_acct_db
EOF
    chmod 600 "$DIR/etc/slurmdbd.conf"
    say "slurmdbd (port $DBD_PORT)"
    # slurmdbd finds its slurmdbd.conf beside slurm.conf
    SLURM_CONF=$DIR/etc/slurm.conf slurmdbd || true
    for _ in $(seq 20); do
        pid_alive "$DIR/run/slurmdbd.pid" && (exec 3<>/dev/tcp/127.0.0.1/$DBD_PORT) 2>/dev/null && return 0
        sleep 0.5
    done
    return 0
}

# slurm.conf; $1 auth lines, $2 accounting lines, $3 host, $4 the node line
write_slurm_conf() {
    local auth=$1 accounting=$2 host=$3 node=$4
    cat > "$DIR/etc/slurm.conf" <<EOF
# written by scripts/slurm-local.sh: one node, this machine
ClusterName=local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$DAEMON_PORT
SlurmUser=$USER
SlurmdUser=$USER
$auth
CredType=cred/munge
StateSaveLocation=$DIR/ctld
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=pmix
ReturnToService=2
SchedulerType=sched/backfill
$accounting
JobAcctGatherType=jobacct_gather/linux
JobCompType=jobcomp/none
AccountingStoreFlags=job_comment
MinJobAge=600
SlurmdTimeout=60
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    # Slurm >= 23.02 initialises cgroups in slurmd whatever the proctrack plugin; this node does
    # without them (they need not be mounted here, e.g. in a chroot)
    local major
    major=$(slurmd -V | sed -n 's/^slurm[^ ]* \([0-9]*\)\..*/\1/p')
    if [ "${major:-0}" -ge 23 ]; then
        echo "CgroupPlugin=disabled" > "$DIR/etc/cgroup.conf"
    elif [ ! -d /sys/fs/cgroup ] || [ -z "$(ls -A /sys/fs/cgroup 2>/dev/null)" ]; then
        # Slurm 22.05 has no "disabled": name the v1 plugin (no autodetection, which fails
        # without a mounted cgroup file system) on an empty folder of ours; nothing uses it
        mkdir -p "$DIR/cgroup"
        printf 'CgroupPlugin=cgroup/v1\nCgroupMountpoint=%s\n' "$DIR/cgroup" > "$DIR/etc/cgroup.conf"
    fi
    # PMIx puts each step's client directory (spmix_appdir_<uid>_<job>.<step>) under /tmp by
    # default; job ids restart at 1 with every new cluster, so a directory a killed run left there
    # makes the same step of a later cluster fail to launch. Keep them in DIR.
    echo "PMIxCliTmpDirBase=$DIR/tmp" > "$DIR/etc/mpi.conf"
    cat > "$DIR/env" <<EOF
# source this file to use the local cluster (scripts/slurm-local.sh)
export SLURM_CONF=$DIR/etc/slurm.conf
export USER=$USER
EOF
}

stop() {
    [ -d "$DIR" ] || die "no local cluster at $DIR"
    [ -e "$DIR/$MARKER" ] || die "$DIR was not made by this script: not touching it"
    local d pid
    for d in "${DAEMONS[@]}"; do
        pid=$(cat "$DIR/run/$d.pid" 2>/dev/null || true)     # read once: a daemon removes its file
        if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
            kill "$pid"
            for _ in $(seq 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
            kill -9 "$pid" 2>/dev/null || true
            say "stopped $d"
        fi
    done
    if [ "${KEEP:-0}" = 1 ]; then
        say "kept $DIR"
    else
        rm -rf "$DIR"
    fi
}

status() {
    [ -d "$DIR" ] || { say "no local cluster at $DIR"; exit 1; }
    local d rc=0
    for d in "${DAEMONS[@]}"; do
        if pid_alive "$DIR/run/$d.pid"; then say "$d running (pid $(cat "$DIR/run/$d.pid" 2>/dev/null))"
        else say "$d not running"; rc=1; fi
    done
    SLURM_CONF=$DIR/etc/slurm.conf sinfo 2>/dev/null || true
    exit $rc
}

case "$cmd" in
    start) start ;;
    stop) stop ;;
    status) status ;;
    install) install_packages ;;
    *) usage ;;
esac
