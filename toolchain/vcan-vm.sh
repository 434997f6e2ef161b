#!/bin/bash
# vcan-vm.sh - run test executables against real Linux SocketCAN (vcan) interfaces.
#
# Derived from the team's reference recipe (shared/reference/vcan-vm.sh): on a host whose
# kernel lacks CAN (CONFIG_CAN off, e.g. CI containers) it boots a throw-away qemu VM from
# Debian 12's own kernel (which has vcan), with an initramfs holding busybox, the CAN modules,
# the executables and their shared libraries; on a host whose kernel has vcan it runs the
# executables directly, no VM.
#
# usage: vcan-vm.sh [options] -- EXECUTABLE [ARGS...] [ ';' EXECUTABLE [ARGS...] ]...
#   --ifaces "vcan0 vcan1"  interfaces to create (default "vcan0 vcan1 vcan2 vcan3")
#   --mtu N                 72 = CAN FD (default), 16 = classic CAN
#   --share DIR[:ro]        expose host directory DIR at the same absolute path in the VM
#                           (virtio-9p, read-write unless :ro); repeatable
#   --file PATH             copy a host file (and its shared libraries) to the same path in
#                           the VM, e.g. /usr/bin/candump; repeatable
#   --module NAME           extra kernel module to load in the VM (e.g. sch_tbf); repeatable
#   --cwd DIR               working directory of the commands (default: the caller's, if it
#                           is shared into the VM, else /tests)
#   --timeout S             VM wall-clock limit (default 240)
#   --vm | --host           force the VM / force running on the host
# Each command is run in order, stdin /dev/null, with CAN_IFACE=<first interface> and
# VCAN_IFACES set; the ';' separator must be quoted for the shell. Their output is printed.
# Exit: 0 all commands passed, 1 some command failed, 2 infrastructure problem.
# env: VCAN_VM_WORK (kernel cache, default $HOME/.cache/hrp4-vcan-vm; keep it between CI
#      runs), VCAN_VM_KPKG (kernel package, default what linux-image-amd64 depends on),
#      VCAN_VM_MEM (256M).
# Host packages (installed with apt-get when missing, as root): qemu-system-x86
# busybox-static xz-utils binutils can-utils (candump for the tests that record the bus).
set -euo pipefail

log() { echo "vcan-vm: $*" >&2; }
die() { log "ERROR: $*"; exit 2; }

IFACES="vcan0 vcan1 vcan2 vcan3"
MTU=72
TIMEOUT=240
MODE=auto
CWD=
SHARES=()
FILES=()
EXTRA_MODULES=()
while [ $# -gt 0 ]; do
  case $1 in
    --ifaces) IFACES=$2; shift 2 ;;
    --mtu) MTU=$2; shift 2 ;;
    --share) SHARES+=("$2"); shift 2 ;;
    --file) FILES+=("$2"); shift 2 ;;
    --module) EXTRA_MODULES+=("$2"); shift 2 ;;
    --cwd) CWD=$2; shift 2 ;;
    --timeout) TIMEOUT=$2; shift 2 ;;
    --vm) MODE=vm; shift ;;
    --host) MODE=host; shift ;;
    --) shift; break ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) die "unknown option $1 (commands follow --)" ;;
  esac
done
[ $# -gt 0 ] || die "no command given (usage: vcan-vm.sh [options] -- EXECUTABLE [ARGS...])"

# Commands: split the remaining words at ';'.
CMDS=()   # one shell-quoted line per command; executables as given (host paths)
EXES=()
quote() { local a out=""; for a in "$@"; do out+="'${a//\'/\'\\\'\'}' "; done; printf '%s' "$out"; }
cur=()
flush_cmd() {
  [ ${#cur[@]} -gt 0 ] || return 0
  local exe
  exe=$(readlink -f "${cur[0]}") || true
  [ -n "$exe" ] && [ -f "$exe" ] && [ -x "$exe" ] || die "not an executable: ${cur[0]}"
  EXES+=("$exe")
  CMDS+=("$(quote "$exe" "${cur[@]:1}")")
  cur=()
}
for w in "$@"; do
  if [ "$w" = ";" ]; then flush_cmd; else cur+=("$w"); fi
done
flush_cmd
[ ${#CMDS[@]} -gt 0 ] || die "no command given"

# ---- host mode: the kernel has vcan ---------------------------------------------------------
host_has_vcan() {
  local i missing=0
  for i in $IFACES; do [ -e "/sys/class/net/$i" ] || missing=1; done
  [ $missing = 0 ] && return 0
  [ "$(id -u)" = 0 ] || return 1
  modprobe vcan 2>/dev/null || true
  local probe=vcanprobe$$
  ip link add dev "$probe" type vcan 2>/dev/null || return 1
  ip link del dev "$probe" 2>/dev/null || true
  return 0
}

run_on_host() {
  local i created=() fails=0 n=0 r
  for i in $IFACES; do
    if [ ! -e "/sys/class/net/$i" ]; then
      ip link add dev "$i" type vcan || die "ip link add $i failed"
      created+=("$i")
    fi
    if [ "$(cat "/sys/class/net/$i/mtu")" != "$MTU" ] || ! ip link show dev "$i" | grep -q ',UP'; then
      ip link set dev "$i" down 2>/dev/null || true
      ip link set dev "$i" mtu "$MTU" && ip link set dev "$i" up || die "cannot configure $i"
    fi
  done
  # shellcheck disable=SC2064
  [ ${#created[@]} -gt 0 ] && trap "for i in ${created[*]}; do ip link del dev \$i 2>/dev/null; done" EXIT
  export CAN_IFACE=${IFACES%% *} VCAN_IFACES=$IFACES
  [ -n "$CWD" ] && cd "$CWD"
  for c in "${CMDS[@]}"; do
    n=$((n + 1))
    set +e; eval "$c" </dev/null; r=$?; set -e
    echo "VCAN-VM: command $n exit=$r"
    [ $r = 0 ] || fails=$((fails + 1))
  done
  if [ $fails = 0 ]; then log "PASS (host kernel, no VM)"; exit 0; fi
  log "FAIL: $fails command(s) failed (host kernel)"; exit 1
}

if [ $MODE = host ] || { [ $MODE = auto ] && host_has_vcan; }; then run_on_host; fi

# ---- VM mode: 1. host packages ---------------------------------------------------------------
WORK=${VCAN_VM_WORK:-${HOME:-/tmp}/.cache/hrp4-vcan-vm}
mkdir -p "$WORK" || die "cannot create $WORK"
# can-utils: candump / cansend for the tests that record or inject traffic (--file).
pkgs="qemu-system-x86 busybox-static xz-utils binutils can-utils"
have=" $(dpkg-query -W -f='${db:Status-Abbrev}${Package}\n' $pkgs 2>/dev/null | awk '/^ii /{printf "%s ", $2}' || true) "
missing=$(for p in $pkgs; do [[ $have == *" $p "* ]] || echo "$p"; done)
if [ -n "$missing" ]; then
  [ "$(id -u)" = 0 ] || die "missing packages (install as root): $missing"
  log "installing:" $missing
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
      --no-install-recommends $missing >/dev/null; } || die "apt-get install failed"
fi

# ---- 2. Debian kernel, downloaded and unpacked once (locked: parallel ctest runs) -----------
exec 9>"$WORK/.lock"
flock 9
KPKG=${VCAN_VM_KPKG:-}
[ -z "$KPKG" ] && [ -s "$WORK/kernel/current" ] && KPKG=$(cat "$WORK/kernel/current")
if [ -z "$KPKG" ]; then
  resolve() { apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}'; }
  KPKG=$(resolve)
  [ -n "$KPKG" ] || { apt-get update -qq >/dev/null 2>&1 || true; KPKG=$(resolve); }
fi
[ -n "$KPKG" ] || die "cannot resolve the kernel package (apt-cache depends linux-image-amd64)"
KDIR=$WORK/kernel/$KPKG
if [ ! -e "$KDIR/.ok" ]; then
  log "fetching $KPKG (once; cached in $KDIR)"
  rm -rf "$KDIR"; mkdir -p "$KDIR/root"
  (cd "$KDIR" && apt-get download "$KPKG" 2>&1 | grep -v 'unsandboxed' >&2 || true)
  deb=$(ls "$KDIR"/*.deb 2>/dev/null) || die "apt-get download $KPKG failed"
  # Only the image and the module trees used here (tens of MB instead of hundreds).
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$KDIR/root" --wildcards \
    './boot/vmlinuz-*' './lib/modules/*/modules.builtin' \
    './lib/modules/*/kernel/net/*' './lib/modules/*/kernel/drivers/net/can/*' \
    './lib/modules/*/kernel/drivers/virtio/*' './lib/modules/*/kernel/fs/9p/*' \
    './lib/modules/*/kernel/fs/netfs/*' './lib/modules/*/kernel/fs/fscache/*' ||
    die "unpacking $deb failed"
  rm -f "$deb"
  # The uncompressed vmlinux (PVH entry) boots seconds faster under TCG than the bzImage:
  # the guest does not decompress itself.
  vmlinuz=$(ls "$KDIR"/root/boot/vmlinuz-*)
  off=$(perl -0777 -ne 'print index($_, "\xfd7zXZ\x00")' "$vmlinuz")
  if [ "$off" -ge 0 ] && xz -dc --single-stream < <(tail -c +$((off + 1)) "$vmlinuz") > "$KDIR/vmlinux" 2>/dev/null \
     && readelf -n "$KDIR/vmlinux" 2>/dev/null | grep -q 'Xen .*0x00000012'; then
    log "using the PVH vmlinux"
  else
    rm -f "$KDIR/vmlinux"; log "no PVH vmlinux, booting the bzImage"
  fi
  touch "$KDIR/.ok"
fi
[ -s "$WORK/kernel/current" ] || echo "$KPKG" > "$WORK/kernel/current"
flock -u 9
KERNEL=$KDIR/vmlinux; [ -e "$KERNEL" ] || KERNEL=$(ls "$KDIR"/root/boot/vmlinuz-*)
MODROOT=$(ls -d "$KDIR"/root/lib/modules/*)

# ---- 3. initramfs (per run, private: several runs may overlap) ------------------------------
RUN=$(mktemp -d "$WORK/run.XXXXXX")
trap 'rm -rf "$RUN"' EXIT
R=$RUN/root
mkdir -p "$R"/{bin,dev,proc,sys,tmp,etc,tests,lib/modules,run}
cp /bin/busybox "$R/bin/busybox"
declare -A seen=()
add_mod() {  # module $1 (its dependencies first, from .modinfo), appended to the load order
  local n=$1 f d
  [ -z "${seen[$n]:-}" ] || return 0; seen[$n]=1
  grep -qE "/(${n//[-_]/[-_]})\.ko$" "$MODROOT/modules.builtin" && return 0
  f=$(find "$MODROOT/kernel" \( -name "$n.ko*" -o -name "${n//-/_}.ko*" -o -name "${n//_/-}.ko*" \) -print -quit)
  [ -n "$f" ] || die "module $n not in $KPKG"
  case $f in *.xz) xz -dc "$f" ;; *.zst) zstd -dc "$f" ;; *.gz) gzip -dc "$f" ;; *) cat "$f" ;; esac > "$R/lib/modules/$n.ko"
  for d in $(objcopy -O binary -j .modinfo "$R/lib/modules/$n.ko" /dev/stdout | tr '\0' '\n' | sed -n 's/^depends=//p' | tr , ' '); do
    add_mod "$d"
  done
  echo "$n" >> "$R/etc/modules"
}
: > "$R/etc/modules"
modules="can can-raw vcan ${EXTRA_MODULES[*]:-}"
[ ${#SHARES[@]} -gt 0 ] && modules="$modules virtio_pci 9pnet_virtio 9p"
for m in $modules; do add_mod "$m"; done

copy_with_libs() {  # $1 host file -> $2 path in the VM; dynamic ELF: its libraries too
  mkdir -p "$R$(dirname "$2")"
  cp -L "$1" "$R$2"
  if readelf -l "$1" 2>/dev/null | grep -q 'program interpreter'; then
    local l
    for l in $(ldd "$1" | grep -o '/[^ ]*'); do
      [ -e "$R$l" ] || cp -L --parents "$l" "$R/"
    done
  fi
}
# The host's /bin/sh (dash) becomes the VM's /bin/sh: busybox's sh runs its own applets in
# preference to PATH, so system("tc ...") in a test would get busybox's tc, not --file's.
hostsh=$(readlink -f /bin/sh)
case $hostsh in */busybox) ;; *) copy_with_libs "$hostsh" /usr/lib/vcan-vm/sh ;; esac
for f in "${FILES[@]}"; do
  [ -f "$f" ] || die "--file: no such file: $f"
  copy_with_libs "$(readlink -f "$f")" "$(readlink -f "$f")"
done
# Executables go to /tests/<n>/ (a shared directory would hide a copy at its own path);
# the command lines are rewritten to those paths.
: > "$R/etc/tests"
for i in "${!EXES[@]}"; do
  exe=${EXES[$i]}
  dst=/tests/$i/$(basename "$exe")
  copy_with_libs "$exe" "$dst"
  line=${CMDS[$i]}
  echo "$(quote "$dst")${line#"$(quote "$exe")"}" >> "$R/etc/tests"
done
: > "$R/etc/shares"
share_args=()
for i in "${!SHARES[@]}"; do
  s=${SHARES[$i]}; mode=rw
  case $s in *:ro) mode=ro; s=${s%:ro} ;; *:rw) s=${s%:rw} ;; esac
  s=$(readlink -f "$s"); [ -d "$s" ] || die "--share: not a directory: $s"
  ro=; [ $mode = ro ] && ro=,readonly=on
  share_args+=(-virtfs "local,path=$s,mount_tag=share$i,security_model=none$ro")
  echo "share$i $s $mode" >> "$R/etc/shares"
done
if [ -z "$CWD" ]; then
  CWD=/tests
  for i in "${!SHARES[@]}"; do
    s=$(readlink -f "${SHARES[$i]%:r[ow]}")
    case $PWD/ in "$s"/*) CWD=$PWD ;; esac
  done
fi
printf 'VCAN_IFACES="%s"\nVCAN_MTU=%s\nRUN_CWD=%s\n' "$IFACES" "$MTU" "$(quote "$CWD")" > "$R/etc/vm.conf"
cat > "$R/init" <<'EOF'
#!/bin/busybox sh
/bin/busybox --install -s /bin
# Files given with --file (e.g. iproute2's tc, can-utils) win over busybox's applets.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/tmp TMPDIR=/tmp
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
[ -x /usr/lib/vcan-vm/sh ] && ln -sf /usr/lib/vcan-vm/sh /bin/sh
exec </dev/console >/dev/console 2>&1
. /etc/vm.conf
# qemu's isa-debug-exit: writing v makes qemu exit with 2v+1. 16 = pass, 17 = a command
# failed, 18 = infrastructure.
finish() {
  case $1 in pass) v=16 ;; fail) v=17 ;; *) v=18 ;; esac
  echo "VCAN-VM: result $1 at $(cut -d' ' -f1 /proc/uptime)s"
  printf "\\$(printf %03o $v)" | dd of=/dev/port bs=1 seek=244 count=1 conv=notrunc 2>/dev/null
  poweroff -f
}
echo "VCAN-VM: kernel $(uname -r), init at $(cut -d' ' -f1 /proc/uptime)s"
while read -r m; do insmod "/lib/modules/$m.ko" || { echo "VCAN-VM: insmod $m failed"; finish infra; }; done < /etc/modules
ip link set dev lo up
for i in $VCAN_IFACES; do
  ip link add dev "$i" type vcan && ip link set dev "$i" mtu "$VCAN_MTU" && ip link set dev "$i" up || finish infra
done
echo "VCAN-VM: interfaces $VCAN_IFACES up (mtu $VCAN_MTU)"
while read -r tag dir mode; do
  mkdir -p "$dir"
  mount -t 9p -o "trans=virtio,version=9p2000.L,msize=262144,$mode" "$tag" "$dir" || { echo "VCAN-VM: mount $dir failed"; finish infra; }
done < /etc/shares
export CAN_IFACE=${VCAN_IFACES%% *} VCAN_IFACES
mkdir -p "$RUN_CWD" && cd "$RUN_CWD" || finish infra
fails=0; n=0
while read -r line; do
  n=$((n + 1))
  eval "$line" </dev/null; r=$?
  echo "VCAN-VM: command $n exit=$r"
  [ $r = 0 ] || fails=$((fails + 1))
done < /etc/tests
sync
if [ $fails = 0 ]; then finish pass; else dmesg | tail -n 20; finish fail; fi
EOF
chmod 755 "$R/init"
(cd "$R" && find . | busybox cpio -o -H newc 2>/dev/null) > "$RUN/initrd.cpio" || die "cpio failed"

# ---- 4. boot ----------------------------------------------------------------------------------
accel=(-accel tcg)
[ -r /dev/kvm ] && [ -w /dev/kvm ] && accel=(-accel kvm -accel tcg -cpu max)
log "kernel $KPKG, booting (${accel[*]}), timeout ${TIMEOUT}s"
t0=$(date +%s%N)
set +e
# SMP 1: faster than 2 under TCG. The console is the serial port on stdout.
timeout -k 5 "$TIMEOUT" qemu-system-x86_64 "${accel[@]}" -m "${VCAN_VM_MEM:-256M}" -smp 1 \
  -nodefaults -no-user-config -display none -serial stdio -no-reboot \
  -device isa-debug-exit,iobase=0xf4,iosize=0x04 "${share_args[@]}" \
  -kernel "$KERNEL" -initrd "$RUN/initrd.cpio" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 oops=panic cryptomgr.notests" \
  </dev/null 2>&1 | tr -d '\r' | tee "$RUN/console.log"
qrc=${PIPESTATUS[0]}
set -e
log "VM wall time $(( ($(date +%s%N) - t0) / 1000000 )) ms, qemu exit $qrc"
case $qrc in
  33) grep -q '^VCAN-VM: result pass' "$RUN/console.log" && { log PASS; exit 0; }
      die "exit code says pass but the console has no result line" ;;
  35) log "FAIL: a command failed"; exit 1 ;;
  37) die "infrastructure problem inside the VM (see the output above)" ;;
  124|137) die "VM timed out after ${TIMEOUT}s" ;;
  *) die "VM ended without a result (qemu exit $qrc: kernel panic or qemu error?)" ;;
esac
