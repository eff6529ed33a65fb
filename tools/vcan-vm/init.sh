#!/bin/sh
# /init of the throwaway vcan VM that tools/vcan-vm.sh boots (busybox ash, PID 1).
#
# Serial ports (the host gives each one its own file):
#   ttyS0  kernel console and this script's own messages (shown by the host only on trouble)
#   ttyS1  the command's stdout and stderr, raw (no CR/LF translation)
#   ttyS2  one status line: "exit N", "timeout N" or "setup-failed WHAT"
# The per-run payload (a second cpio archive concatenated after the base one) brings
# /.quv-vcan-vm/params (QVV_BUDGET: seconds of guest uptime until which the command may run)
# and /.quv-vcan-vm/run.sh (cd to the working directory, exec the command).

export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root TERM=dumb
mount -t devtmpfs devtmpfs /dev 2>/dev/null
exec </dev/null >/dev/console 2>&1
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mkdir -p /dev/pts /dev/shm
mount -t devpts devpts /dev/pts
mount -t tmpfs -o mode=1777 tmpfs /dev/shm
hostname vcan-vm
chmod 755 /

# Writing the status opens, writes and closes ttyS2: the last close of a serial port waits
# until its bytes have left the UART, so the host finds the line in its file.
status() { echo "$*" > /dev/ttyS2; }
halt() { poweroff -f; echo o > /proc/sysrq-trigger; exit 1; }
fail() {
  echo "vcan-vm guest: $*"
  status "setup-failed $*"
  halt
}

[ -r /.quv-vcan-vm/params ] || fail "no /.quv-vcan-vm/params in the initramfs"
. /.quv-vcan-vm/params

mods=/lib/modules/vcan-vm
while read -r m; do
  insmod "$mods/$m.ko" || fail "insmod $m"
done < "$mods/order"
if [ -r "$mods/optional" ]; then
  while read -r m; do
    insmod "$mods/$m.ko" 2>/dev/null || echo "vcan-vm guest: optional module $m not loaded"
  done < "$mods/optional"
fi

ip link set lo up
for dev in vcan0 vcan1; do
  ip link add dev "$dev" type vcan || fail "ip link add dev $dev type vcan"
  ip link set "$dev" mtu 72 || fail "ip link set $dev mtu 72"
  ip link set "$dev" up || fail "ip link set $dev up"
done

# Command output: init keeps ttyS1 open on fd 9 for the whole run, so the raw mode set here
# stays, and the final close (after every other process is gone) drains it.
exec 9>/dev/ttyS1
stty -F /dev/ttyS1 raw -echo || fail "stty raw on ttyS1"

read -r up _ < /proc/uptime
up=${up%.*}
left=$((QVV_BUDGET - up))
[ "$left" -ge 1 ] || fail "no time left for the command: booting took ${up} s of a ${QVV_BUDGET} s budget"

/bin/sh /.quv-vcan-vm/run.sh </dev/null >&9 2>&9 &
pid=$!
( sleep "$left"; : > /.quv-vcan-vm/timed-out; kill -9 "$pid" ) </dev/null >/dev/null 2>&1 &
watchdog=$!
wait "$pid"
rc=$?
kill "$watchdog" 2>/dev/null

# End whatever the command left behind, then drain its output before reporting.
kill -9 -1 2>/dev/null
sleep 0.2
stty -F /dev/ttyS1 raw 2>/dev/null
exec 9>&-

if [ -e /.quv-vcan-vm/timed-out ]; then
  status "timeout $left"
else
  status "exit $rc"
fi
halt
