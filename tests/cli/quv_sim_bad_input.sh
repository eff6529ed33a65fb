#!/usr/bin/env bash
# Each bad input must give exit status 2 and exactly one line on stderr that names the problem.
set -u
sim=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

expect_error() {  # expect_error "<words the message must contain>" args...
  local want=$1
  shift
  local err rc
  err=$("$sim" "$@" --out "$work/out" 2>&1 >/dev/null)
  rc=$?
  local lines
  lines=$(printf '%s\n' "$err" | grep -c .)
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -qF -- "$want" <<<"$err"; then
    echo "FAIL: quv-sim $* -> rc=$rc, stderr: $err (wanted rc 2, one line containing '$want')"
    failures=$((failures + 1))
  else
    echo "ok: $want"
  fi
}

expect_error "unknown scenario 'spiral'" run --scenario spiral --no-plots
expect_error "unknown controller 'pid'" run --scenario helix --controller pid --no-plots
expect_error "dt must be a positive number" run --scenario helix --dt 0 --no-plots
expect_error "dt must be a positive number" run --scenario helix --dt -0.01 --no-plots
expect_error "dt must be a positive number" run --scenario helix --dt nan --no-plots
expect_error "duration must be a positive number" run --scenario helix --duration inf --no-plots
expect_error "duration must be a positive number" run --scenario helix --duration -5 --no-plots
expect_error "shorter than one control period" run --scenario helix --duration 0.001 --no-plots
expect_error "not a whole number of plant steps" run --scenario helix --dt 0.003 --no-plots
expect_error "control rate must be a positive number" run --scenario helix --control-hz 0 --no-plots
expect_error "plant steps" run --scenario helix --dt 1e-9 --duration 1e6 --no-plots
expect_error "cannot open parameter file" run --scenario helix --params "$work/missing.json" --no-plots
expect_error "is a directory" run --scenario helix --params "$work" --no-plots
printf '{"plant": {"m": 1e400}}' >"$work/huge.json"
expect_error "cannot be read as numbers" run --scenario helix --params "$work/huge.json" --no-plots
expect_error "samples (" run --scenario helix --duration 2000 --dt 1e-6 --control-hz 1e6 --no-plots
expect_error "samples (" run --scenario helix --duration 100000 --no-plots
printf 't,U1,U2,U3\n0,0,0,0\n19000000,0,0,0\n' >"$work/long_replay.csv"
expect_error "samples (" replay --inputs "$work/long_replay.csv" --x0 0,0,0,0,0,0,0,0,0,0
printf '{"plant": {"W": 1e300}}' >"$work/heavy.json"
err=$("$sim" run --scenario depth --duration 5 --params "$work/heavy.json" --no-plots --out "$work/heavy" 2>&1 >/dev/null)
rc=$?
if [ "$rc" -ne 1 ] || ! grep -qF "the run diverged at t = " <<<"$err" || [ ! -s "$work/heavy/trajectory.csv" ]; then
  echo "FAIL: a diverged run -> rc=$rc, stderr: $err (wanted rc 1, the time, and the trajectory kept)"
  failures=$((failures + 1))
else
  echo "ok: diverged run reported: $err"
fi
printf 't,U1,U2,U3\n0,1e300,0,0\n1,1e300,0,0\n' >"$work/huge_u.csv"
err=$("$sim" replay --inputs "$work/huge_u.csv" --x0 0,0,0,0,0,0,0,0,0,0 --out "$work/huge_u" 2>&1 >/dev/null)
rc=$?
if [ "$rc" -ne 1 ] || ! grep -qF "the replay diverged at t = " <<<"$err"; then
  echo "FAIL: a diverged replay -> rc=$rc, stderr: $err (wanted rc 1 and the time)"
  failures=$((failures + 1))
else
  echo "ok: diverged replay reported: $err"
fi

printf '{"controller": {"outer": {"k1": 1.0,}}}' >"$work/malformed.json"
expect_error "is not valid JSON" run --scenario helix --params "$work/malformed.json" --no-plots
printf '{"controller": {"outer": {"kk1": 1.0}}}' >"$work/typo.json"
expect_error "unknown key controller.outer.kk1" run --scenario helix --params "$work/typo.json" --no-plots
printf '{"plant": {"m": -3}}' >"$work/negative.json"
expect_error "plant.m must be positive" run --scenario helix --params "$work/negative.json" --no-plots
printf '{"controller": {"nitsmc": {"w": {"a": 4, "b": 3}}}}' >"$work/even.json"
expect_error "odd integers" run --scenario helix --params "$work/even.json" --no-plots
printf '{"controller": {"outer": {"k2": "fast"}}}' >"$work/string.json"
expect_error "controller.outer.k2 must be a number" run --scenario helix --params "$work/string.json" --no-plots
printf '[1, 2]' >"$work/array.json"
expect_error "must hold a JSON object" run --scenario helix --params "$work/array.json" --no-plots

printf 't,U1,U2,U3\n0,1,0,0\n0.01,nan,0,0\n' >"$work/nan.csv"
expect_error "line 3: column U1 is not a finite number" replay --inputs "$work/nan.csv" --x0 0,0,0,0,0,0,0,0,0,0
printf 't,U1,U2,U3\n0,1,0,0\n0,1,0,0\n' >"$work/still.csv"
expect_error "does not increase" replay --inputs "$work/still.csv" --x0 0,0,0,0,0,0,0,0,0,0
printf 'time,U1,U2,U3\n0,1,0,0\n' >"$work/header.csv"
expect_error "header has no column t" replay --inputs "$work/header.csv" --x0 0,0,0,0,0,0,0,0,0,0
printf 't,U1,U2,U3\n0,1,0,0\n1,1,0,0\n' >"$work/ok.csv"
expect_error "--x0 needs 10" replay --inputs "$work/ok.csv" --x0 0,0,0
expect_error "--x0 element 2" replay --inputs "$work/ok.csv" --x0 0,x,0,0,0,0,0,0,0,0
expect_error "cannot open input file" replay --inputs "$work/none.csv" --x0 0,0,0,0,0,0,0,0,0,0

# quv-sim campaign and campaign-merge
expect_error "--runs must be from 1" campaign --runs 0 --no-plots
expect_error "--runs must be from 1" campaign --runs -3 --no-plots
expect_error "--shard 3/2: K must be between 1 and N" campaign --shard 3/2 --no-plots
expect_error "--shard 0/2: K must be between 1 and N" campaign --shard 0/2 --no-plots
expect_error "--shard must be K/N" campaign --shard x --no-plots
expect_error "--shard must be K/N" campaign --shard 1/ --no-plots
expect_error "--shard must be K/N" campaign --shard 1/2/3 --no-plots
expect_error "--jobs must be a whole number" campaign --jobs 0 --no-plots
expect_error "--jobs must be a whole number" campaign --jobs two --no-plots
expect_error "--seed must be a whole number" campaign --seed -1 --no-plots
expect_error "unknown scenario 'spiral'" campaign --scenario spiral --no-plots
expect_error "--current-max must be a speed" campaign --current-max 9 --no-plots
expect_error "--current-max must be a speed" campaign --current-max nan --no-plots
expect_error "unknown actuators 'magic'" campaign --actuators magic --no-plots
expect_error "unknown outer law 'pid' (expected one of paper, flatness)" run --scenario helix --outer-law pid --no-plots
expect_error "unknown outer law 'Paper' (expected one of paper, flatness)" compare --scenario helix --outer-law Paper --no-plots
expect_error "unknown outer law 'flat' (expected one of paper, flatness)" campaign --outer-law flat --runs 1 --no-plots
expect_error "unknown scalar 'int' (expected one of double, float, fixed)" run --scenario helix --scalar int --no-plots
expect_error "unknown scalar 'Fixed' (expected one of double, float, fixed)" compare --scenario helix --scalar Fixed --no-plots
expect_error "unknown scalar 'q16' (expected one of double, float, fixed)" campaign --scalar q16 --runs 1 --no-plots
printf '{"controller": {"scalar": 16}}' >"$work/scalar.json"
expect_error "controller.scalar must be one of double, float, fixed (a string)" run --scenario helix --params "$work/scalar.json" --no-plots
expect_error "unknown yaw 'loose' (expected held or free)" run --scenario helix --yaw loose --no-plots
expect_error "unknown yaw 'Free' (expected held or free)" compare --scenario helix --yaw Free --no-plots
expect_error "unknown yaw 'on' (expected held or free)" campaign --yaw on --runs 1 --no-plots
expect_error "unknown heading 'yes' (expected on or off)" run --scenario helix --yaw free --heading yes --no-plots
expect_error "unknown heading '1' (expected on or off)" campaign --heading 1 --runs 1 --no-plots
printf '{"controller": {"outer_law": "fast"}}' >"$work/law.json"
expect_error "controller.outer_law must be one of paper, flatness" run --scenario helix --params "$work/law.json" --no-plots
printf '{"controller": {"flatness": {"max_offset_rad": 2}}}' >"$work/offset.json"
expect_error "controller.flatness.max_offset_rad must be in (0, pi/2)" run --scenario helix --params "$work/offset.json" --no-plots
laws=$("$sim" outer-laws)
if [ "$laws" != $'paper\nflatness' ]; then
  echo "FAIL: quv-sim outer-laws printed '$laws' (wanted paper, then flatness, one a line)"
  failures=$((failures + 1))
else
  echo "ok: quv-sim outer-laws lists paper first"
fi
expect_error "--steady-from must be" campaign --duration 50 --no-plots
expect_error "duration must be a positive number" campaign --duration nan --steady-from 0 --no-plots
expect_error "plant.m must be positive" campaign --params "$work/negative.json" --no-plots
expect_error "no such file or folder" campaign-merge "$work/nowhere" --no-plots
expect_error "no campaign-part-" campaign-merge "$work" --no-plots
"$sim" campaign --runs 3 --duration 20 --steady-from 5 --shard 1/2 --out "$work/parts" >/dev/null 2>&1
expect_error "the campaign has 2 shards and 1 parts were given" campaign-merge "$work/parts" --no-plots
expect_error "is not JSON" campaign-merge "$work/malformed.json" --no-plots
expect_error "not a campaign part" campaign-merge "$work/array.json" --no-plots

if [ "$failures" -ne 0 ]; then
  echo "$failures bad-input case(s) failed"
  exit 1
fi
echo "all bad-input cases gave a one-line error and exit status 2"
