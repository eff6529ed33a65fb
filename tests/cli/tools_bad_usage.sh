#!/usr/bin/env bash
# Every program's bad usage: exit status 2 and exactly one line on stderr naming the problem (NaN,
# infinity, negative and out-of-range numbers included), and a lost standard output is an error.
# usage: tools_bad_usage.sh BIN_DIR
set -u
B=$1
failures=0

expect_usage_error() {  # expect_usage_error "<words the message must contain>" PROGRAM ARGS...
  local want=$1
  shift
  local err rc lines
  err=$("$B/$1" "${@:2}" 2>&1 >/dev/null)
  rc=$?
  lines=$(printf '%s\n' "$err" | grep -c .)
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -qF -- "$want" <<<"$err"; then
    echo "FAIL: $* -> rc=$rc, stderr: $err (wanted rc 2, one line containing '$want')"
    failures=$((failures + 1))
  else
    echo "ok: $* -> $err"
  fi
}

# No CAN is opened: each is refused while the command line is read.
expect_usage_error "--rate: 'nan' is not a finite number" quv-fc --can vcan0 --rate nan
expect_usage_error "--rate: 'inf' is not a finite number" quv-fc --can vcan0 --rate inf
expect_usage_error "--duration: '-1' is not a finite number >= 0" quv-fc --can vcan0 --duration -1
expect_usage_error "--status-every: 'nan'" quv-fc --can vcan0 --status-every nan
expect_usage_error "--lockstep-timeout: '-2' is not a finite positive number" quv-fc --can vcan0 --lockstep-timeout -2
expect_usage_error "--node-id" quv-fc --can vcan0 --node-id 200
expect_usage_error "at most 4 --commander nodes" quv-fc --can vcan0 --commander 1 2 3 4 5
expect_usage_error "--can is required" quv-fc
expect_usage_error "--timeout: '-1' is not a finite positive number" quv-cmd --can vcan0 --timeout -1 status
expect_usage_error "--timeout: 'nan'" quv-cmd --can vcan0 --timeout nan status
expect_usage_error "--amplitude: 'nan'" quv-cmd --can vcan0 fly --amplitude nan
expect_usage_error "--offset: '1e9'" quv-cmd --can vcan0 start --offset 1e9
expect_usage_error "A subcommand is required" quv-cmd --can vcan0
expect_usage_error "--answer-timeout: 'nan'" quv-plant --can vcan0 --answer-timeout nan
expect_usage_error "--duration: '-5'" quv-plant --can vcan0 --duration -5
expect_usage_error "--dt: '0'" quv-plant --can vcan0 --dt 0
expect_usage_error "--esc-timeout: 'inf'" quv-plant --can vcan0 --esc-timeout inf
expect_usage_error "--esc-dropout wants ESC@SECONDS" quv-plant --can vcan0 --esc-dropout 7@1
expect_usage_error "unknown --nav-message 'short' (expected full or compact)" quv-plant --can vcan0 --nav-message short
expect_usage_error "--rates: 'nan'" quv-bus-report --rates nan
expect_usage_error "--nav-message: short not in {full,compact}" quv-bus-report --nav-message short
expect_usage_error "--rates: '-1'" quv-bus-report --rates -1
expect_usage_error "--rates: '0'" quv-bus-report --rates 0
expect_usage_error "--bitrate: '0'" quv-bus-report --bitrate 0
expect_usage_error "--esc-status-hz: 'nan'" quv-bus-report --esc-status-hz nan
expect_usage_error "--listen is required" quv-can-hub
expect_usage_error "--rate: '0'" quv-can-flood --can vcan0 --rate 0
expect_usage_error "--duration: 'nan'" quv-can-flood --can vcan0 --duration nan
# A --can that does not parse is bad usage in every program that takes one (one that parses but
# does not open is a failure, status 1).
expect_usage_error "the local bus name 'a/b' has the character '/'" quv-fc --can local:a/b
expect_usage_error "local:" quv-plant --can local:
expect_usage_error "slcan:" quv-cmd --can slcan: status
expect_usage_error "local:.." quv-can-flood --can local:..
# quv-fc's parameter file: read before the port opens; a bad one is bad usage, naming the file.
pdir=$(mktemp -d)
printf '{"controller.outer.k1": 1000}' >"$pdir/range.json"
printf '{"controller.outer.k9": 1}' >"$pdir/name.json"
printf '{"fc.nav_timeout_us": 0.5}' >"$pdir/type.json"
printf '{"controller.outer.k1": ' >"$pdir/cut.json"
expect_usage_error "range.json: controller.outer.k1 = 1000: out-of-range, expected [0.01, 100]" quv-fc --can vcan0 --params "$pdir/range.json"
expect_usage_error "name.json: unknown parameter 'controller.outer.k9'" quv-fc --can vcan0 --params "$pdir/name.json"
expect_usage_error "type.json: fc.nav_timeout_us = 0.5: expected a number in [1000, 10000000] (an integer)" quv-fc --can vcan0 --params "$pdir/type.json"
expect_usage_error "cut.json: not JSON" quv-fc --can vcan0 --params "$pdir/cut.json"
expect_usage_error "cannot read it (Is a directory)" quv-fc --can vcan0 --params "$pdir"
rm -rf "$pdir"
# quv-cmd's parameter commands: a name and a value are needed.
expect_usage_error "NAME is required" quv-cmd --can vcan0 param get
expect_usage_error "VALUE is required" quv-cmd --can vcan0 param set controller.outer.k1
expect_usage_error "A subcommand is required" quv-cmd --can vcan0 param
expect_usage_error "unknown scenario" quv-sim run --scenario spiral --no-plots --out /tmp/quv-cli-unused

# quv-plant's output folder is made before the run: one that cannot be is an error at once
# (before the CAN port is opened), not after a whole flight.
err=$("$B/quv-plant" --can vcan0 --out /dev/null/sub 2>&1 >/dev/null)
rc=$?
if [ "$rc" -ne 1 ] || ! grep -qF "cannot create the output folder /dev/null/sub" <<<"$err"; then
  echo "FAIL: quv-plant --out /dev/null/sub -> rc=$rc, stderr: $err"
  failures=$((failures + 1))
else
  echo "ok: quv-plant --out /dev/null/sub -> $err"
fi

# --help is not an error.
for p in quv-fc quv-cmd quv-plant quv-bus-report quv-can-hub quv-can-flood quv-sim; do
  if ! "$B/$p" --help >/dev/null 2>&1; then echo "FAIL: $p --help exits $?"; failures=$((failures + 1)); fi
done

# A full disk under standard output: status 1 and one line, not a silent success.
if [ -w /dev/full ]; then
  for cmd in "quv-sim params" "quv-bus-report"; do
    err=$($B/$cmd 2>&1 >/dev/full)
    rc=$?
    if [ "$rc" -ne 1 ] || ! grep -q "cannot write standard output" <<<"$err"; then
      echo "FAIL: $cmd >/dev/full -> rc=$rc, stderr: $err"
      failures=$((failures + 1))
    else
      echo "ok: $cmd >/dev/full -> $err"
    fi
  done
fi

[ "$failures" -eq 0 ] && echo "all bad usage refused" || echo "$failures failure(s)"
exit $((failures > 0))
