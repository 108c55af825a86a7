#!/bin/sh
# Runs a DDS test command inside a private network namespace (only a loopback interface), so no
# DDS traffic can leave the machine whatever the configuration, and parallel tests on the host
# cannot cross-talk. Needs root (CAP_SYS_ADMIN); otherwise runs the command as is, with a note.
#   netns_run.sh COMMAND [ARGS...]
if [ "$#" -eq 0 ]; then
  echo "usage: netns_run.sh COMMAND [ARGS...]" >&2
  exit 2
fi
if [ "$(id -u)" = "0" ] && command -v unshare >/dev/null 2>&1 && command -v ip >/dev/null 2>&1 &&
   unshare -n true 2>/dev/null; then
  exec unshare -n -- sh -c 'ip link set lo up && exec "$@"' netns_run "$@"
fi
echo "##################################################################################" >&2
echo "## NOTE: netns_run.sh cannot create a private network namespace (needs root and  ##" >&2
echo "## unshare/ip). Running WITHOUT isolation: DDS stays on the loopback-only config, ##" >&2
echo "## but the test shares the host's loopback with other DDS processes.              ##" >&2
echo "##################################################################################" >&2
exec "$@"
