#!/usr/bin/env bash
# Runs a command where a real kernel's SocketCAN with vcan0 (and vcan1) is up.
#
#   tools/vcan-vm.sh [--timeout SECONDS] [--copy HOSTPATH]... [--force-vm] [--no-libs]
#                    [--verbose] [--keep] -- COMMAND [ARGS...]
#
# If this machine's kernel has vcan0, or can create it, COMMAND runs here directly. Otherwise
# a throwaway qemu VM (software emulation is enough) boots Debian's stock kernel with a busybox
# initramfs, loads can-dev, can, can-raw and vcan, creates vcan0 and vcan1 (up, CAN FD MTU),
# copies the --copy paths in at the same absolute paths (with the shared libraries and loader
# of any dynamically linked executable among them), runs COMMAND there through /bin/sh in the
# first copied directory (or /), prints its stdout and stderr on this stdout, and exits with
# its exit status. See tools/vcan-vm/README.md.
set -euo pipefail

self_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
helper_dir=$self_dir/vcan-vm
prog=vcan-vm
cache=${QUV_VCAN_VM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/quv-vcan-vm}

msg() { echo "$prog: $*" >&2; }
die() { echo "$prog: error: $*" >&2; exit 125; }

usage() {
  cat <<'EOF'
usage: tools/vcan-vm.sh [options] -- COMMAND [ARGS...]
  --timeout SECONDS  wall-clock limit for the whole run, boot included (default 600)
  --copy HOSTPATH    file or directory to copy into the VM at the same absolute path (repeatable)
  --force-vm         use the VM even if this kernel has vcan
  --no-libs          do not add the shared libraries of dynamically linked copied executables
  --verbose          print the VM's console log
  --keep             keep the run's work folder (console, output, initramfs) and print its path
environment: QUV_VCAN_VM_CACHE (cache folder), QUV_VCAN_VM_MEM (guest MiB),
  QUV_VCAN_VM_BOOT (pvh|bzimage), QUV_VCAN_VM_ACCEL (auto|tcg|kvm; auto: KVM if /dev/kvm is
  writable and a trial boot works, remembered in the cache as kvm-verdict),
  QUV_VCAN_VM_REFRESH=1 (re-resolve the kernel package and fetch it if newer)
EOF
}

timeout_s=600
copies=()
force_vm=0
with_libs=1
verbose=0
keep=0
while [ $# -gt 0 ]; do
  case $1 in
    --timeout) [ $# -ge 2 ] || die "--timeout needs SECONDS"; timeout_s=$2; shift 2 ;;
    --timeout=*) timeout_s=${1#*=}; shift ;;
    --copy) [ $# -ge 2 ] || die "--copy needs HOSTPATH"; copies+=("$2"); shift 2 ;;
    --copy=*) copies+=("${1#*=}"); shift ;;
    --force-vm) force_vm=1; shift ;;
    --no-libs) with_libs=0; shift ;;
    --verbose) verbose=1; shift ;;
    --keep) keep=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) usage >&2; die "unknown argument '$1' (the command goes after --)" ;;
  esac
done
[ $# -ge 1 ] || { usage >&2; die "no COMMAND given after --"; }
[[ $timeout_s =~ ^[0-9]+$ ]] && [ "$timeout_s" -ge 1 ] || die "--timeout wants whole seconds, got '$timeout_s'"

# Absolute, lexically normalised copy paths (symlinks are not resolved: the guest gets the
# path as written). The working directory is the first copied directory.
abs_copies=()
workdir=
for p in "${copies[@]+"${copies[@]}"}"; do
  [ -e "$p" ] || die "--copy $p: no such file or directory"
  a=$(realpath -s -- "$p")
  abs_copies+=("$a")
  if [ -z "$workdir" ] && [ -d "$a" ]; then workdir=$a; fi
done

# ---------------------------------------------------------------------------------------------
# Host mode: this kernel already does vcan.
host_has_vcan() {
  command -v ip >/dev/null 2>&1 || return 1
  local created=0
  if ! ip -details link show dev vcan0 2>/dev/null | grep -q ' vcan '; then
    ip link add dev vcan0 type vcan 2>/dev/null || return 1
    created=1
    ip link add dev vcan1 type vcan 2>/dev/null || true
  fi
  for d in vcan0 vcan1; do
    if ip link show dev "$d" >/dev/null 2>&1 && ! ip link show dev "$d" | grep -q '[<,]UP[,>]'; then
      ip link set dev "$d" mtu 72 2>/dev/null || true
      ip link set dev "$d" up 2>/dev/null || [ "$d" = vcan1 ] || return 1
    fi
  done
  host_vcan_note=$([ $created = 1 ] && echo "created vcan0 here" || echo "vcan0 was there")
}

if [ $force_vm = 0 ] && host_has_vcan; then
  msg "mode: host (this kernel has vcan: $host_vcan_note); running the command directly"
  if [ -n "$workdir" ]; then cd "$workdir"; fi
  rc=0
  timeout -k 5 "$timeout_s" "$@" || rc=$?
  if [ $rc = 124 ]; then echo "$prog: error: the command timed out after $timeout_s s" >&2; fi
  exit $rc
fi

# ---------------------------------------------------------------------------------------------
# VM mode.
start_s=$SECONDS
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo -n); fi
apt_log=$(mktemp -t vcan-vm-apt.XXXXXX)
trap 'rm -f "$apt_log"' EXIT
apt_updated=0

apt_update_once() {
  [ $apt_updated = 1 ] && return 0
  msg "apt-get update"
  "${sudo_cmd[@]}" apt-get update -q >>"$apt_log" 2>&1 || { cat "$apt_log" >&2; die "apt-get update failed"; }
  apt_updated=1
}

install_pkgs() {
  [ $# -ge 1 ] || return 0
  apt_update_once
  msg "installing $* (apt-get)"
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "$@" \
    >>"$apt_log" 2>&1 || { tail -20 "$apt_log" >&2; die "apt-get install $* failed (needs root or sudo)"; }
}

is_static_busybox() { [ -x /bin/busybox ] && ! ldd /bin/busybox >/dev/null 2>&1; }

command -v qemu-system-x86_64 >/dev/null 2>&1 || install_pkgs qemu-system-x86
command -v qemu-system-x86_64 >/dev/null 2>&1 || die "qemu-system-x86_64 is missing after installing qemu-system-x86"

mkdir -p "$cache"
exec 8>"$cache/.lock"

# Kernel cache: $cache/current names the kernel version; $cache/kernel-$kver holds vmlinuz,
# the vmlinux extracted from it, the CAN modules (decompressed, plain .ko) with their load
# order, and "boot" (pvh or bzimage, decided by a test boot). Written to a temporary folder
# and renamed, so a reader never sees half a cache.
kernel_ok() { [ -n "${1:-}" ] && [ -f "$cache/kernel-$1/ok" ]; }

resolve_kernel_pkg() {
  local name
  name=$(apt-cache depends linux-image-amd64 2>/dev/null \
    | awk '$1 == "Depends:" && $2 ~ /^linux-image-[0-9][0-9.]*-[0-9]+-amd64$/ { print $2; exit }')
  if [ -z "$name" ]; then
    name=$(apt-cache search --names-only '^linux-image-[0-9][0-9.]*-[0-9]+-amd64$' 2>/dev/null \
      | awk '{ print $1 }' | sort -V | tail -1)
  fi
  [ -n "$name" ] || die "cannot resolve the linux-image-N-amd64 package (apt-cache depends linux-image-amd64)"
  echo "$name"
}

# Decompresses the kernel proper out of a bzImage (boot protocol >= 2.08 gives its place).
extract_vmlinux() {
  local img=$1 out=$2 setup_sects poff plen start magic
  [ "$(dd if="$img" bs=1 skip=$((0x202)) count=4 2>/dev/null)" = HdrS ] || return 1
  setup_sects=$(od -An -tu1 -j $((0x1f1)) -N1 "$img" | tr -d ' ')
  [ "$setup_sects" -eq 0 ] && setup_sects=4
  poff=$(od -An -tu4 -j $((0x248)) -N4 "$img" | tr -d ' ')
  plen=$(od -An -tu4 -j $((0x24c)) -N4 "$img" | tr -d ' ')
  start=$(( (setup_sects + 1) * 512 + poff ))
  magic=$(od -An -tx1 -j "$start" -N6 "$img" | tr -d ' \n')
  case $magic in
    fd377a585a00*) tail -c +$((start + 1)) "$img" | head -c "$plen" | xz -dc --single-stream >"$out" 2>/dev/null ;;
    28b52ffd*) tail -c +$((start + 1)) "$img" | head -c "$plen" | zstd -dcq >"$out" 2>/dev/null ;;
    1f8b*) tail -c +$((start + 1)) "$img" | head -c "$plen" | gzip -dc >"$out" 2>/dev/null || true ;;
    *) return 1 ;;
  esac
  [ "$(od -An -tx1 -N4 "$out" 2>/dev/null | tr -d ' \n')" = 7f454c46 ]
}

# depends= from a module's .modinfo (NUL-separated key=value strings).
mod_depends() { tr '\0' '\n' <"$1" | sed -n 's/^depends=//p' | head -1 | tr ',' ' '; }

build_kernel_cache() {
  local pkg kver tmp deb root moddir
  apt_update_once
  pkg=$(resolve_kernel_pkg)
  kver=${pkg#linux-image-}
  if kernel_ok "$kver"; then echo "$kver" >"$cache/current"; return 0; fi
  command -v xz >/dev/null 2>&1 || install_pkgs xz-utils
  msg "fetching $pkg (apt-get download) into $cache"
  rm -rf "$cache"/.build.* "$cache"/.base.*  # left by a killed run (we hold the lock)
  tmp=$(mktemp -d "$cache/.build.XXXXXX")
  chmod 755 "$tmp"
  (cd "$tmp" && apt-get download -q "$pkg" >>"$apt_log" 2>&1) || { tail -20 "$apt_log" >&2; rm -rf "$tmp"; die "apt-get download $pkg failed"; }
  deb=$(ls "$tmp"/*.deb)
  dpkg-deb -x "$deb" "$tmp/root"
  root=$tmp/root
  moddir=$root/lib/modules/$kver
  [ -d "$moddir" ] || moddir=$(ls -d "$root"/lib/modules/* | head -1)
  mkdir -p "$tmp/k/modules"
  cp "$root/boot/vmlinuz-$kver" "$tmp/k/vmlinuz"

  # Index every module by name ('-' and '_' are the same in module names).
  declare -A modpath=()
  local f base
  while IFS= read -r -d '' f; do
    base=${f##*/}; base=${base%%.ko*}; base=${base//-/_}
    modpath[$base]=$f
  done < <(find "$moddir" \( -name '*.ko' -o -name '*.ko.xz' -o -name '*.ko.zst' -o -name '*.ko.gz' \) -print0)

  declare -A placed=()
  local order=()
  place() {  # depth-first, dependencies first; copies a plain .ko into the cache
    local name=${1//-/_} src dst dep
    [ -n "${placed[$name]:-}" ] && return 0
    src=${modpath[$name]:-}
    [ -n "$src" ] || { echo "$prog: error: module $name not in $pkg" >&2; return 1; }
    placed[$name]=1
    dst=$tmp/k/modules/$name.ko
    case $src in
      *.ko) cp "$src" "$dst" ;;
      *.ko.xz) xz -dc "$src" >"$dst" ;;
      *.ko.zst) zstd -dcq "$src" >"$dst" ;;
      *.ko.gz) gzip -dc "$src" >"$dst" ;;
    esac
    for dep in $(mod_depends "$dst"); do place "$dep" || return 1; done
    order+=("$name")
  }
  for m in can_dev can can_raw vcan; do place "$m" || { rm -rf "$tmp"; die "cannot collect the vcan modules from $pkg"; }; done
  printf '%s\n' "${order[@]}" >"$tmp/k/modules/order"
  local required=${#order[@]}
  for m in can_bcm can_gw vxcan can_isotp; do
    [ -n "${modpath[$m]:-}" ] || continue
    place "$m" 2>/dev/null || continue
  done
  printf '%s\n' "${order[@]:$required}" >"$tmp/k/modules/optional"
  msg "modules (load order): ${order[*]:0:$required}; optional: ${order[*]:$required}"

  if extract_vmlinux "$tmp/k/vmlinuz" "$tmp/k/vmlinux"; then
    echo pvh >"$tmp/k/boot"
  else
    rm -f "$tmp/k/vmlinux"
    echo bzimage >"$tmp/k/boot"
    msg "could not extract vmlinux from the bzImage; booting the bzImage"
  fi
  echo "$pkg" >"$tmp/k/package"
  rm -rf "$root" "$deb"
  touch "$tmp/k/ok"
  rm -rf "$cache/kernel-$kver"
  mv "$tmp/k" "$cache/kernel-$kver"
  rmdir "$tmp" 2>/dev/null || rm -rf "$tmp"
  echo "$kver" >"$cache/current"
  # Older kernels are of no further use.
  for old in "$cache"/kernel-*; do
    [ "$old" = "$cache/kernel-$kver" ] || rm -rf "$old"
  done
  pvh_selftest_pending=1
}

pvh_selftest_pending=0
kver=$(cat "$cache/current" 2>/dev/null || true)
if [ "${QUV_VCAN_VM_REFRESH:-0}" = 1 ] || ! kernel_ok "$kver" || [ ! -x "$cache/busybox" ]; then
  flock 8
  kver=$(cat "$cache/current" 2>/dev/null || true)
  if [ "${QUV_VCAN_VM_REFRESH:-0}" = 1 ] || ! kernel_ok "$kver"; then
    build_kernel_cache
    kver=$(cat "$cache/current")
  fi
  if [ ! -x "$cache/busybox" ]; then
    is_static_busybox || install_pkgs busybox-static
    is_static_busybox || die "/bin/busybox is not a static busybox after installing busybox-static"
    cp /bin/busybox "$cache/busybox.tmp.$$" && mv "$cache/busybox.tmp.$$" "$cache/busybox"
  fi
  flock -u 8
fi
kdir=$cache/kernel-$kver
bb=$cache/busybox

# Base initramfs: busybox with its applet links, /init, the modules. Its name carries a hash
# of what went into it, so an edited init.sh or a new kernel makes a new one.
base_key=$(cat "$helper_dir/init.sh" "$bb" "$kdir/modules/order" "$kdir/modules/optional" "$kdir/package" | sha256sum | cut -c1-16)
base=$cache/base-$base_key.cpio
if [ ! -f "$base" ]; then
  flock 8
  if [ ! -f "$base" ]; then
    st=$(mktemp -d "$cache/.base.XXXXXX")
    mkdir -p "$st"/{bin,sbin,usr/bin,usr/sbin,proc,sys,dev,tmp,root,etc,run,var/tmp,lib/modules/vcan-vm}
    chmod 1777 "$st/tmp" "$st/var/tmp"
    cp "$bb" "$st/bin/busybox"
    "$bb" --list-full | while read -r applet; do
      [ "$applet" = bin/busybox ] || [ -e "$st/$applet" ] || ln -s /bin/busybox "$st/$applet"
    done
    cp "$helper_dir/init.sh" "$st/init"
    chmod 755 "$st/init"
    cp "$kdir"/modules/* "$st/lib/modules/vcan-vm/"
    printf 'root:x:0:0:root:/root:/bin/sh\n' >"$st/etc/passwd"
    printf 'root:x:0:\n' >"$st/etc/group"
    printf '127.0.0.1 localhost\n::1 localhost\n' >"$st/etc/hosts"
    (cd "$st" && find . -mindepth 1 -print0 | "$bb" cpio -o -0 -H newc -R 0:0 2>/dev/null >"$st.cpio")
    rm -rf "$st"
    rm -f "$cache"/base-*.cpio
    mv "$st.cpio" "$base"
  fi
  flock -u 8
fi

boot=${QUV_VCAN_VM_BOOT:-$(cat "$kdir/boot")}
[ "$boot" = pvh ] && [ ! -f "$kdir/vmlinux" ] && boot=bzimage

# ---------------------------------------------------------------------------------------------
# The run.
work=$(mktemp -d -t vcan-vm.XXXXXX)
cleanup() { rm -f "$apt_log"; if [ $keep = 1 ]; then msg "kept $work"; else rm -rf "$work"; fi; }
trap cleanup EXIT

sq() { local s=${1//\'/\'\\\'\'}; printf "'%s'" "$s"; }

# Runs one VM: initramfs $1, boot kind $2, host budget $3 s; sets vm_status and vm_rc.
run_vm() {
  local initrd=$1 kind=$2 budget=$3 kernel mem_mb
  kernel=$kdir/vmlinuz
  [ "$kind" = pvh ] && kernel=$kdir/vmlinux
  mem_mb=$4
  local accel=(-accel tcg -cpu max)
  case ${QUV_VCAN_VM_ACCEL:-auto} in
    kvm) accel=(-accel kvm -cpu host) ;;
    auto) if [ "$kvm_verdict" != broken ] && [ -w /dev/kvm ]; then accel=(-accel kvm -cpu host); fi ;;
  esac
  : >"$work/console.log"; : >"$work/out.log"; : >"$work/status.log"
  vm_rc=0
  # In the background with wait, so that an INT or TERM to this script reaches qemu at once
  # (timeout passes it on) instead of after the VM is done.
  timeout -k 5 "$budget" qemu-system-x86_64 -M pc -nodefaults -no-user-config -display none -no-reboot \
    "${accel[@]}" -m "$mem_mb" \
    -kernel "$kernel" -initrd "$initrd" \
    -append "console=ttyS0 quiet panic=-1 i8042.noaux i8042.nokbd" \
    -serial "file:$work/console.log" -serial "file:$work/out.log" -serial "file:$work/status.log" \
    </dev/null >"$work/qemu.log" 2>&1 &
  vm_pid=$!
  trap 'kill -TERM $vm_pid 2>/dev/null; wait $vm_pid; exit 130' INT TERM
  wait $vm_pid || vm_rc=$?
  trap - INT TERM
  vm_status=$(tr -d '\r' <"$work/status.log" | head -1)
}

console_tail() {
  if grep -q '[^[:space:]]' "$work/console.log"; then
    echo "$prog: last console lines:" >&2
    tr -d '\r' <"$work/console.log" | grep -v '^$' | tail -15 | sed 's/^/  | /' >&2
  else
    echo "$prog: the console was silent (quiet boot; rerun with --verbose --keep for more)" >&2
  fi
  if [ -s "$work/qemu.log" ]; then sed 's/^/  qemu: /' "$work/qemu.log" | tail -5 >&2; fi
}

# A /dev/kvm is not a working KVM: on some nested hosts the guest stops with "KVM internal error"
# or hangs in the host kernel, and qemu does not exit. In auto mode a host's KVM gets one trial
# boot of an empty payload (a few seconds when it works); its verdict is kept in the cache.
kvm_verdict=untried
[ -f "$cache/kvm-verdict" ] && kvm_verdict=$(cat "$cache/kvm-verdict")
if [ "${QUV_VCAN_VM_ACCEL:-auto}" = auto ] && [ -w /dev/kvm ] && [ "$kvm_verdict" = untried ]; then
  mkdir -p "$work/kt/.quv-vcan-vm"
  echo "QVV_BUDGET=20" >"$work/kt/.quv-vcan-vm/params"
  echo "exit 0" >"$work/kt/.quv-vcan-vm/run.sh"
  (cd "$work/kt" && find . -mindepth 1 -print0 | "$bb" cpio -o -0 -H newc -R 0:0 2>/dev/null) | cat "$base" - >"$work/kvmtest.cpio"
  kvm_verdict=trial
  run_vm "$work/kvmtest.cpio" bzimage 30 512
  if [ "$vm_status" = "exit 0" ]; then kvm_verdict=ok; else kvm_verdict=broken; fi
  msg "KVM trial boot: $kvm_verdict${vm_status:+ ($vm_status)}; kept in $cache/kvm-verdict"
  echo "$kvm_verdict" >"$cache/kvm-verdict"
  rm -rf "$work/kt" "$work/kvmtest.cpio"
fi

# A new kernel cache gets one test boot through PVH (the faster way); if that fails, the
# cache says bzimage from then on.
if [ $pvh_selftest_pending = 1 ] && [ "$(cat "$kdir/boot")" = pvh ] && [ -z "${QUV_VCAN_VM_BOOT:-}" ]; then
  mkdir -p "$work/st0/.quv-vcan-vm"
  echo "QVV_BUDGET=50" >"$work/st0/.quv-vcan-vm/params"
  echo "exit 0" >"$work/st0/.quv-vcan-vm/run.sh"
  (cd "$work/st0" && find . -mindepth 1 -print0 | "$bb" cpio -o -0 -H newc -R 0:0 2>/dev/null) | cat "$base" - >"$work/selftest.cpio"
  run_vm "$work/selftest.cpio" pvh 60 512
  if [ "$vm_status" = "exit 0" ]; then
    msg "PVH boot of vmlinux works; using it"
  else
    msg "PVH boot of vmlinux failed ($vm_status); booting the bzImage from now on"
    echo bzimage >"$kdir/boot"
    boot=bzimage
  fi
  rm -rf "$work/st0" "$work/selftest.cpio"
fi

# Payload: three cpio archives concatenated after the base one (the kernel unpacks them in
# turn): real directories for every copied path's ancestors (so a symlinked host folder is a
# plain folder in the guest), the copied trees themselves read from /, then the shared
# libraries, the dereferenced top-level symlinks, params and run.sh.
st=$work/stage
mkdir -p "$st/.quv-vcan-vm"
: >"$work/files.list"
add_dirs_for() {  # $1: absolute path; makes its ancestors real folders in the stage
  local d=${1%/*}
  [ -z "$d" ] && return 0
  mkdir -p "$st$d"
}
declare -A elfs=()
for a in "${abs_copies[@]+"${abs_copies[@]}"}"; do
  [ "$a" = / ] && die "--copy / is not supported"
  add_dirs_for "$a"
  if [ -d "$a" ]; then
    mkdir -p "$st$a"
    chmod "$(stat -L -c %a "$a")" "$st$a"
    (cd / && find -H "${a#/}" -mindepth 1 -print0) >>"$work/files.list"
    if [ $with_libs = 1 ]; then
      while IFS= read -r -d '' f; do elfs[$f]=1; done < <(find -H "$a" -type f -perm /111 -print0)
    fi
  elif [ -L "$a" ]; then
    cp -L --preserve=mode "$a" "$st$a"
    elfs[$a]=1
  else
    printf '%s\0' "${a#/}" >>"$work/files.list"
    elfs[$a]=1
  fi
done

if [ $with_libs = 1 ]; then
  declare -A libs=()
  for f in "${!elfs[@]}"; do
    [ -x "$f" ] || continue
    sig=
    IFS= read -r -N4 sig <"$f" 2>/dev/null || true
    [ "$sig" = $'\x7fELF' ] || continue
    out=$(ldd "$f" 2>/dev/null) || continue
    while read -r line; do
      case $line in
        *"=> not found"*) msg "warning: $f needs ${line%% *}, not found on this host" ;;
        *"=> /"*) l=${line#*=> }; libs[${l%% (*}]=1 ;;
        /*) libs[${line%% (*}]=1 ;;
      esac
    done <<<"$out"
  done
  for l in "${!libs[@]}"; do
    add_dirs_for "$l"
    cp -L --preserve=mode "$l" "$st$l"
  done
fi

# Folder modes follow the host's (a copied /tmp stays 1777) where the host has the folder.
while IFS= read -r -d '' d; do
  rel=${d#"$st"}
  [ -d "$rel" ] && chmod "$(stat -L -c %a "$rel")" "$d" 2>/dev/null || true
done < <(find "$st" -mindepth 1 -type d -not -path "$st/.quv-vcan-vm*" -print0)

{
  if [ -n "$workdir" ]; then printf 'cd %s || exit 127\n' "$(sq "$workdir")"; else echo 'cd /'; fi
  printf 'exec'
  for arg in "$@"; do printf ' %s' "$(sq "$arg")"; done
  printf '\n'
} >"$st/.quv-vcan-vm/run.sh"

# NUL-separated names on stdin, a newc archive on stdout; cpio's complaints (an unreadable
# file, say) are shown, its closing "N blocks" is not.
cpio_of() {
  "$bb" cpio -o -0 -H newc 2>"$work/cpio.err" || { cat "$work/cpio.err" >&2; die "cpio failed"; }
  grep -v '^[0-9]* blocks$' "$work/cpio.err" | sed "s/^/$prog: cpio: /" >&2 || true
}
(cd "$st" && find . -mindepth 1 -type d -print0 | cpio_of) >"$work/p1-dirs.cpio"
(cd / && cpio_of <"$work/files.list") >"$work/p2-files.cpio"
(cd "$st" && find . -mindepth 1 -not -type d -print0 | cpio_of) >"$work/p3-extra.cpio"

payload_mb=$(( ($(cat "$base" "$work"/p[123]-*.cpio | wc -c) + 1048575) / 1048576 ))
mem_mb=${QUV_VCAN_VM_MEM:-$(( payload_mb * 3 + 384 ))}
[ "$mem_mb" -lt 512 ] && [ -z "${QUV_VCAN_VM_MEM:-}" ] && mem_mb=512

# Time: the host allows what is left of --timeout; the guest stops the command a margin earlier
# (measured on its own uptime, so boot counts), so a timeout is reported by the guest and the
# host's timeout only fires when the guest itself is stuck.
elapsed=$((SECONDS - start_s))
host_budget=$((timeout_s - elapsed))
margin=$(( timeout_s / 10 )); [ $margin -lt 5 ] && margin=5; [ $margin -gt 30 ] && margin=30
guest_budget=$((host_budget - margin))
[ "$guest_budget" -ge 3 ] || die "--timeout $timeout_s is too short (needs at least $((elapsed + margin + 3)) s here)"
mkdir -p "$work/params/.quv-vcan-vm"
echo "QVV_BUDGET=$guest_budget" >"$work/params/.quv-vcan-vm/params"
(cd "$work/params" && printf '.quv-vcan-vm/params\0' | cpio_of) >"$work/p4-params.cpio"
payload=$work/initrd.cpio
cat "$base" "$work"/p[1234]-*.cpio >"$payload"
rm -f "$work"/p[1234]-*.cpio

why="this kernel has no vcan"
[ $force_vm = 1 ] && why="--force-vm"
msg "mode: vm ($why; kernel $kver, boot $boot, ${mem_mb} MiB, payload ${payload_mb} MiB)"
run_vm "$payload" "$boot" "$host_budget" "$mem_mb"

if [ $verbose = 1 ]; then tr -d '\r' <"$work/console.log" | sed 's/^/console| /' >&2; fi
cat "$work/out.log"

case $vm_status in
  "exit "*)
    exit "${vm_status#exit }" ;;
  "timeout "*)
    echo "$prog: error: the command did not finish within its ${vm_status#timeout } s in the VM (--timeout $timeout_s); killed" >&2
    exit 124 ;;
  "setup-failed "*)
    echo "$prog: error: VM setup failed: ${vm_status#setup-failed }" >&2
    console_tail
    exit 125 ;;
  *)
    if [ "$vm_rc" = 124 ] || [ "$vm_rc" = 137 ]; then
      echo "$prog: error: the VM did not finish within $host_budget s (guest hung; --timeout $timeout_s); qemu killed" >&2
      console_tail
      exit 124
    fi
    echo "$prog: error: the VM stopped without reporting an exit status (qemu exit $vm_rc)" >&2
    console_tail
    exit 125 ;;
esac
