#!/usr/bin/env bash
# vcan-uml.sh - run a command on real SocketCAN vcan interfaces inside User-Mode Linux, for hosts
# whose kernel lacks CONFIG_CAN. The kernel is Debian's own 6.1 (package user-mode-linux, built
# with CONFIG_CAN_VCAN=m); the host's root file system is the guest's root (hostfs), so the
# command, its libraries, the model files and the build tree are at the same paths inside.
#
# Why a second runner next to the qemu one (toolchain/vcan-vm.sh): this machine has no KVM, and
# under qemu's TCG floating-point code runs 30-83x slower than natively (measured: ODE substep
# 0.75 -> 62 ms, whole-body QP step 0.15 -> 6.6 ms), which puts a full simulated scenario over
# the bus at about half an hour. UML runs guest code natively (the ODE substep: 0.76 ms); its cost
# is system calls (~80 us each, batched CAN frame I/O ~6 us per frame) and a single CPU.
#
# usage: vcan-uml.sh [--ifaces "vcan0 vcan1"] [--mtu 72|16] [--timeout S] [--mem 1G] -- CMD [ARG...]
#   CMD runs in the caller's working directory with CAN_IFACE (first interface) and
#   VCAN_IFACES set; stdout/stderr are the caller's.
# If the host kernel has vcan already (`ip link add ... type vcan` works, or the interfaces
# exist), CMD runs directly on the host, no UML.
# exit: CMD's status (0 pass, 1.. fail); 2 when the guest could not be set up (no result).
set -euo pipefail

IFACES="vcan0"
MTU=72
TIMEOUT=600
MEM=512M
while [ $# -gt 0 ]; do
  case $1 in
    --ifaces) IFACES=$2; shift 2 ;;
    --mtu) MTU=$2; shift 2 ;;
    --timeout) TIMEOUT=$2; shift 2 ;;
    --mem) MEM=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "vcan-uml: unknown option $1" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: vcan-uml.sh [options] -- CMD [ARG...]" >&2; exit 2; }
log() { echo "vcan-uml: $*" >&2; }
die() { log "ERROR: $*"; exit 2; }

# ---- a host kernel with vcan: run directly ---------------------------------------------------
host_has_vcan() {
  local i
  for i in $IFACES; do
    if ! ip link show dev "$i" >/dev/null 2>&1; then
      ip link add dev "$i" type vcan 2>/dev/null || return 1
    fi
    ip link set dev "$i" mtu "$MTU" 2>/dev/null || true
    ip link set dev "$i" up 2>/dev/null || return 1
  done
}
if host_has_vcan; then
  log "host kernel has vcan: running directly"
  export CAN_IFACE=${IFACES%% *} VCAN_IFACES=$IFACES
  exec "$@"
fi

# ---- host packages ----------------------------------------------------------------------------
if ! command -v linux.uml >/dev/null || [ ! -x /bin/busybox ]; then
  [ "$(id -u)" = 0 ] || die "user-mode-linux and busybox-static are not installed (apt-get install them as root)"
  log "installing user-mode-linux busybox-static"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    user-mode-linux busybox-static >/dev/null
fi
MODROOT=$(ls -d /usr/lib/uml/modules/*/ 2>/dev/null | head -n 1)
[ -n "$MODROOT" ] || die "no UML modules under /usr/lib/uml/modules"

# ---- guest init: modules, interfaces, the command, its status into a host file ----------------
WORK=$(mktemp -d "${TMPDIR:-/tmp}/vcan-uml.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
mods=""
for m in can can-raw can-dev vcan; do   # in dependency order (modules.dep)
  f=$(find "$MODROOT/kernel" -name "$m.ko*" -print -quit)
  [ -n "$f" ] || die "module $m not found in $MODROOT"
  mods="$mods $f"
done
for i in $IFACES; do
  printf 'link add dev %s type vcan\nlink set dev %s mtu %s\nlink set dev %s up\n' "$i" "$i" "$MTU" "$i"
done > "$WORK/ip.batch"
{
  echo '#!/bin/sh'   # dash: busybox's sh would run its applets through /proc/self/exe (the host's, via hostfs, before /proc is mounted)
  echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin'
  printf 'export HOME=%q LANG=C.UTF-8 CAN_IFACE=%q VCAN_IFACES=%q\n' "${HOME:-/root}" "${IFACES%% *}" "$IFACES"
  echo 'mount -t proc proc /proc; mount -t sysfs sys /sys'
  echo "for m in $mods; do busybox insmod \$m || { echo \"vcan-uml: insmod \$m failed\"; busybox poweroff -f; }; done"
  # One `ip -batch` for every interface: each exec in the guest costs ~0.15 s (hostfs, UML).
  printf 'ip -batch %q || { echo "vcan-uml: ip -batch (%s) failed"; busybox poweroff -f; }\n' \
    "$WORK/ip.batch" "$IFACES"
  printf 'cd %q || busybox poweroff -f\n' "$PWD"
  printf '%q ' "$@"; echo '</dev/null'
  # The status reaches the host through hostfs; the host then ends the guest (UML's own halt /
  # poweroff paths re-execute the kernel binary on this host instead of exiting).
  printf 'r=$?; sync; echo $r > %q; sync\n' "$WORK/status.tmp"
  printf 'mv %q %q; sync; while :; do sleep 3600; done\n' "$WORK/status.tmp" "$WORK/status"
} > "$WORK/init"
chmod 755 "$WORK/init"

log "booting $(basename "$MODROOT") (UML, hostfs root), interfaces: $IFACES, timeout ${TIMEOUT}s"
t0=$(date +%s%N)
# con0 on our stdout: the command's output and the kernel's console messages (quiet). setsid:
# the guest's host processes form one group, ended together.
# pty.legacy_count=0: no BSD pseudo-terminals (the guest uses none); registering the default 256
# cost 2.0 s of the boot (initcall_debug: pty_init), the boot to init 4.0 -> 1.8 s.
setsid linux.uml mem="$MEM" root=/dev/root rootfstype=hostfs rootflags=/ rw init="$WORK/init" \
  quiet loglevel=3 pty.legacy_count=0 con=null con0=fd:0,fd:1 </dev/null &
upid=$!
deadline=$(( $(date +%s) + TIMEOUT ))
while [ ! -s "$WORK/status" ] && kill -0 "$upid" 2>/dev/null && [ "$(date +%s)" -lt "$deadline" ]; do
  sleep 0.1
done
{ kill -KILL -- "-$upid"; wait "$upid"; } 2>/dev/null || true
log "guest wall time $(( ($(date +%s%N) - t0) / 1000000 )) ms"
[ -s "$WORK/status" ] && exit "$(cat "$WORK/status")"
[ "$(date +%s)" -ge "$deadline" ] && die "guest timed out after ${TIMEOUT}s"
die "the guest ended without a status"
