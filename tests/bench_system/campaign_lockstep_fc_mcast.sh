#!/usr/bin/env bash
# bench.system.campaign_lockstep_fc_mcast: a lockstep bench that owns its flight controller
# (`hilbench serve --lockstep --fc hexa-fc`) driven by `hilbench campaign run --lockstep`:
#   1. campaigns/lockstep_fc.yaml passes: a run on the true state with the nominal LQR at 1 kHz,
#      one with the moderate compensator (keys valid only together: staged, committed), IMU
#      silence latching hexa-fc's failsafe within 60 ms of bench time (its clock is the bench's
#      hilbench.debug.BenchClock); the store, JUnit and report complete;
#   2. hexa-fc was started again for the runs with controller keys (its banner in serve.log);
#   3. serve --fc ends on SIGTERM and its hexa-fc with it;
#   4. the same campaign on a lockstep bench that does not own its flight controller ends in a
#      run error (exit 3) that says so.
#   campaign_lockstep_fc_mcast.sh BIN_DIR OUT_DIR DOMAIN BUS [--overlay FILE | --set k=v ...]
# shellcheck source=tests/bench_system/common.sh
source "$(dirname "$0")/common.sh"
cfg+=(--set failsafe.imu_timeout_s=0.05) # bench time: a host stall is no IMU silence here
campaign=$here/campaigns/lockstep_fc.yaml
start_serve --lockstep --fc "$hexa_fc" --no-record --duration 3600

status=0
t0=$(now_us)
"$hilbench" campaign run "$campaign" --lockstep --bench "$bench_id" --no-plots \
  --out "$out/owned" "${cfg[@]}" >"$out/owned.log" 2>&1 || status=$?
t1=$(now_us)
cat "$out/owned.log"
[ "$status" -eq 0 ] && pass "lockstep campaign on a bench owning hexa-fc: exit 0 ($(((t1 - t0) / 1000)) ms)" ||
  fail "lockstep campaign on a bench owning hexa-fc: exit $status"
python3 "$here/check_campaign_results.py" "$out/owned" "$campaign" --expect passed --runs 3 ||
  fail "lockstep campaign results"
starts=$(grep -c "^hexa-fc: node .*lockstep: clock on the bench's BenchClock" "$out/serve.log" || true)
# The bench's own start, a restart for each of the two runs with controller keys, and one back
# to the startup configuration for the last run.
[ "$starts" -ge 4 ] && pass "hexa-fc started $starts times, on the bench's clock" ||
  fail "hexa-fc started $starts times (expected 4 or more, each on the bench's clock)"

# One bench on the bus at a time: the first (and the hexa-fc it owns) go first.
kill -TERM "$serve_pid" 2>/dev/null || true
wait_exit "$serve_pid" 10
[ "$exit_status" -eq 0 ] && pass "serve --fc stopped on SIGTERM (${waited_s} s)" ||
  fail "serve --fc: exit status $exit_status after SIGTERM (124: still running)"
pgrep -f "hexa-fc --bus $bus .*dds.domain_id=$domain" >/dev/null &&
  fail "the owned hexa-fc outlived its bench" || pass "the owned hexa-fc ended with its bench"
start_bg "$out/plain.serve.log" "$hilbench" serve --bus "$bus" --bench-id "${bench_id}p" \
  "${cfg[@]}" --lockstep --no-record --duration 3600
status=0
"$hilbench" campaign run "$campaign" --lockstep --bench "${bench_id}p" --no-plots \
  --out "$out/plain" "${cfg[@]}" >"$out/plain.log" 2>&1 || status=$?
cat "$out/plain.log"
[ "$status" -eq 3 ] && pass "a bench without --fc: exit 3" || fail "a bench without --fc: exit $status (expected 3)"
grep -q "which this bench does not own" "$out/plain.log" &&
  pass "the run error says the bench does not own its flight controller" ||
  fail "the run error does not say why"

show_log "hilbench serve --lockstep --fc ($bus)" "$out/serve.log"
finish
