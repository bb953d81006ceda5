#!/usr/bin/env bash
# bench.system.campaign_stall_mcast: a run during which the real-time bench falls behind real
# time is not judged but run again (campaign_runner.hpp, realtime_validity.hpp). The host's
# hold-up is made real: the test stops `hilbench serve` (SIGSTOP) for 0.4 s during the run's
# hover, as a hypervisor that takes the vCPU away would; hexa-fc meanwhile hears no IMU for
# longer than its 0.25 s failsafe here, so that attempt's no_failsafe check would fail.
#   1. --realtime-reruns 3 (default): exit 0, the run passed on its second attempt; the store
#      notes the re-run with the lateness and the limit, and the judged attempt's lateness;
#   2. --realtime-reruns 0: exit 3, the run an error that names the lateness;
#   3. --max-lateness-ms 0 (not checked): the held-up attempt is judged, and fails (exit 1).
#   campaign_stall_mcast.sh BIN_DIR OUT_DIR DOMAIN BUS [--overlay FILE | --set k=v ...]
# shellcheck source=tests/bench_system/common.sh
source "$(dirname "$0")/common.sh"
start_serve --no-record --duration 600
sleep 0.5
start_fc "$out/fc.log"
campaign=$here/campaigns/stall.yaml

# stall_during_hover LOG ATTEMPTS: SIGSTOP serve for 0.4 s, 1.5 s into the step of the first
# ATTEMPTS attempts (the progress line "step hover" in LOG marks each).
stall_during_hover() {
  local log=$1 attempts=$2 seen=0 n deadline
  deadline=$((SECONDS + 90))
  while ((seen < attempts && SECONDS < deadline)); do
    n=$(tr '\r' '\n' <"$log" 2>/dev/null | grep -c ': step hover$' || true)
    if ((n > seen)); then
      seen=$n
      sleep 1.5
      kill -STOP "$serve_pid"
      sleep 0.4
      kill -CONT "$serve_pid"
      echo "(held hilbench serve up for 0.4 s in attempt $seen)"
    fi
    sleep 0.05
  done
}

notes() {
  python3 -c "import sqlite3,sys; db=sqlite3.connect(sys.argv[1]); print('\n'.join(r[0] for r in db.execute('select text from notes order by seq')))" "$1/campaign.sqlite"
}

# held_up_campaign LABEL [runner options]: the campaign into $out/LABEL, serve held up in its
# first attempt; its exit status in $status.
held_up_campaign() {
  local label=$1 runner
  shift
  status=0
  "$hilbench" campaign run "$campaign" --bench "$bench_id" --no-plots --out "$out/$label" \
    "$@" "${cfg[@]}" >"$out/$label.log" 2>&1 &
  runner=$!
  stall_during_hover "$out/$label.log" 1
  wait "$runner" || status=$?
  tr '\r' '\n' <"$out/$label.log"
}

# 1. Run again, then judged.
held_up_campaign rerun
[ "$status" -eq 0 ] && pass "held up once: exit 0" || fail "held up once: exit $status (expected 0)"
n=$(notes "$out/rerun")
echo "$n"
grep -q "run again (1 of at most 3): bench $bench_id: the bench fell behind real time" <<<"$n" &&
  pass "the re-run is noted with its reason" || fail "no note of the re-run"
# Late ticks are caught up at most realtime.max_catch_up_ticks (20) back to back, then the
# schedule is re-based: a 0.4 s hold-up shows as a tick about 20 ms late and hundreds skipped.
grep -Eq "woke [0-9.]+ ms after its deadline \(limit 10 ms\).*; [0-9]{3} tick\(s\) skipped" <<<"$n" &&
  pass "the note names the lateness, the limit and the ticks skipped (hundreds)" ||
  fail "the note does not name the lateness, the limit and hundreds of ticks skipped"
grep -q "kept real time over the run" <<<"$n" && pass "the judged attempt kept real time" ||
  fail "no note that the judged attempt kept real time"
python3 "$here/check_campaign_results.py" "$out/rerun" "$campaign" --expect passed --runs 1 ||
  fail "re-run campaign results"

# 2. No re-run allowed: an error, not a failure of the flight controller.
held_up_campaign error --realtime-reruns 0
[ "$status" -eq 3 ] && pass "held up, no re-run: exit 3" ||
  fail "held up, no re-run: exit $status (expected 3)"
grep -Eq "ERROR hover: bench $bench_id: the bench fell behind real time: .* \(run 1 times" \
  "$out/error.log" && pass "the error names the lateness" || fail "no error naming the lateness"

# 3. Not checked: the held-up attempt is judged as it flew.
held_up_campaign unchecked --max-lateness-ms 0
[ "$status" -eq 1 ] && pass "held up, not checked: the attempt is judged and fails (exit 1)" ||
  fail "held up, not checked: exit $status (expected 1: the hold-up fails the hover)"

show_log "hilbench serve ($bus)" "$out/serve.log"
show_log "hexa-fc" "$out/fc.log"
finish
