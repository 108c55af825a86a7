#!/usr/bin/env bash
# Runs one command with real CAN FD capable vcan0..vcan3 and returns its exit status.
#
#   tests/hil/run_in_uml.sh [--uml|--native] [--net] [--tap IFNAME] [--timeout SECONDS] [--mem 256M]
#                           -- COMMAND [ARGS...]
#
# Where the running kernel has AF_CAN and vcan (a workstation), the command runs directly (vcan0..3
# are created if missing, which needs root). Otherwise (this project's dev machines and CI: no
# AF_CAN, no modules, no KVM) it boots a user-mode Linux guest (Debian's user-mode-linux, linux.uml)
# with the host's root file system through hostfs, loads can-dev, can, can-raw, can-bcm and vcan by
# path, creates vcan0..vcan3 with MTU 72 (one bus per device for the bimanual runs), runs COMMAND in
# the current directory, and hands its exit status back
# through /proc/exitcode. Every guest run is bounded by `timeout`. Environment variables named
# BIMANUAL_* and GTEST_* are forwarded into the guest. --net also loads veth, ifb and netem with
# their tc parts (the link tests: delay and loss with tc netem, which this project's dev and CI
# kernels lack) and always boots the guest (a kernel with vcan may still lack netem). --tap IFNAME
# (implies --net) gives the guest a network interface vec0 on the host's tap device IFNAME (in
# the network namespace this script runs in; the caller makes it): the guest is then one host of a
# link whose other end is a process on the host.
# Recipe: docs/can_protocol.md "HIL" (from the team's reference notes on reaching a vcan).
set -euo pipefail

mode=auto
net=0
tap=""
timeout_s=300
mem=384M
while [[ $# -gt 0 ]]; do
  case "$1" in
    --uml) mode=uml; shift ;;
    --native) mode=native; shift ;;
    --net) net=1; mode=uml; shift ;;
    --tap) tap="$2"; net=1; mode=uml; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --mem) mem="$2"; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) break ;;
  esac
done
if [[ $# -eq 0 ]]; then
  echo "run_in_uml.sh: no command given (usage: run_in_uml.sh [--uml|--native] -- COMMAND...)" >&2
  exit 2
fi

have_af_can() {
  /usr/bin/python3 - <<'PY' 2>/dev/null
import socket
s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
s.close()
PY
}

native_vcan() {
  have_af_can || return 1
  local i
  for i in 0 1 2 3; do
    if ! ip link show vcan$i >/dev/null 2>&1; then
      ip link add dev vcan$i type vcan 2>/dev/null || return 1
    fi
    ip link set vcan$i mtu 72 2>/dev/null || true
    ip link set up vcan$i 2>/dev/null || true
    [[ "$(cat /sys/class/net/vcan$i/mtu 2>/dev/null)" == 72 ]] || return 1
  done
}

if [[ "$mode" != uml ]] && native_vcan; then
  echo "run_in_uml.sh: native vcan0..vcan3 (kernel has AF_CAN); running directly" >&2
  exec timeout --kill-after=10 "$timeout_s" "$@"
fi
if [[ "$mode" == native ]]; then
  echo "run_in_uml.sh: --native requested but this kernel has no AF_CAN/vcan0..vcan3" >&2
  exit 2
fi

UML=$(command -v linux.uml || true)
if [[ -z "$UML" ]]; then
  echo "run_in_uml.sh: linux.uml not found: apt-get install -y user-mode-linux kmod iproute2 can-utils" >&2
  exit 2
fi
release=$(ls /usr/lib/uml/modules | sort -V | tail -1)
moddir=/usr/lib/uml/modules/$release/kernel
modules="drivers/net/can/dev/can-dev net/can/can net/can/can-raw net/can/can-bcm drivers/net/can/vcan"
if [[ $net -eq 1 ]]; then
  modules+=" drivers/net/veth drivers/net/ifb net/sched/sch_netem net/sched/sch_ingress"
  modules+=" net/sched/act_mirred net/sched/cls_matchall"
fi
for m in $modules; do
  [[ -f "$moddir/$m.ko" ]] || { echo "run_in_uml.sh: missing UML module $moddir/$m.ko" >&2; exit 2; }
done

# The kernel command line splits on spaces and ignores quotes: the command travels in a file.
work=$(mktemp -d "${TMPDIR:-/tmp}/bimanual-uml.XXXXXX")
trap 'rm -rf "$work"' EXIT
chmod 755 "$work"
{
  printf '#!/bin/sh\n'
  printf 'cd %q || exit 97\n' "$PWD"
  printf 'export PATH=%q HOME=%q BIMANUAL_IN_UML=1\n' "$PATH" "${HOME:-/root}"
  # The guest's init starts with an empty environment: forward the test knobs.
  for v in $(compgen -e | grep -E '^(BIMANUAL_|GTEST_)' || true); do
    printf 'export %s=%q\n' "$v" "${!v}"
  done
  printf 'exec'
  printf ' %q' "$@"
  printf '\n'
} > "$work/cmd.sh"
cat > "$work/init.sh" <<INIT
#!/bin/sh
# Guest init (PID 1): mount the virtual file systems, bring up vcan0..3, run the command, power off.
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t tmpfs -o size=64m tmpfs /dev/shm 2>/dev/null
# The guest's network namespaces live in its own /run/netns (not in the host's, through hostfs).
mkdir -p /run/netns && mount -t tmpfs -o size=1m tmpfs /run/netns
rc=0
for m in $modules; do
  insmod $moddir/\$m.ko || { echo "uml: insmod \$m failed"; rc=98; }
done
if [ \$rc -eq 0 ]; then
  ip link set lo up
  for i in 0 1 2 3; do
    ip link add dev vcan\$i type vcan && ip link set vcan\$i mtu 72 && ip link set up vcan\$i || rc=99
  done
fi
if [ \$rc -eq 0 ]; then
  /bin/bash $work/cmd.sh
  rc=\$?
fi
echo "uml: command exit status \$rc"
echo \$rc > /proc/exitcode
sync
echo o > /proc/sysrq-trigger
sleep 30
INIT
chmod 755 "$work/init.sh" "$work/cmd.sh"

set +e
timeout --kill-after=10 "$timeout_s" "$UML" mem="$mem" root=/dev/root rootfstype=hostfs rootflags=/ rw \
  console=tty0 con=null con0=null,fd:1 quiet ${tap:+vec0:transport=tap,ifname=$tap} \
  init="$work/init.sh" </dev/null
rc=$?
set -e
if [[ $rc -eq 124 || $rc -eq 137 ]]; then
  echo "run_in_uml.sh: guest timed out after ${timeout_s}s" >&2
fi
exit $rc
