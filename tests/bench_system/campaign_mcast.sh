#!/usr/bin/env bash
# bench.system.campaign_mcast: `hilbench campaign run` drives a real-time bench (hilbench serve +
# hexa-fc on BUS) over DDS only:
#   1. config/campaigns/fault_matrix.yaml must pass: an ESC that goes silent times out within
#      its command timeout, IMU silence latches the flight controller's failsafe within 60 ms of
#      bench time, a lost rotor's outcome is recorded, frames dropped at 20 % are flown through;
#      exit status 0, the store, JUnit and report complete (check_campaign_results.py);
#   2. campaigns/failing.yaml (an impossible check) must exit 1 with that failure in JUnit.
#   campaign_mcast.sh BIN_DIR OUT_DIR DOMAIN BUS [--overlay FILE | --set k=v ...]
# The IMU failsafe runs at its default 50 ms here (common.sh stretches it to 0.25 s for tests
# that are not about it), so hexa-fc runs under SCHED_FIFO 10 where permitted: a host stall of
# an ordinary process would otherwise trip it.
# shellcheck source=tests/bench_system/common.sh
source "$(dirname "$0")/common.sh"
cfg+=(--set failsafe.imu_timeout_s=0.05)
start_serve --no-record --duration 600
sleep 0.5
if chrt -f 10 true 2>/dev/null; then
  start_bg "$out/fc.log" chrt -f 10 "$hexa_fc" --bus "$bus" "${cfg[@]}" --set "dds.bench_id=$bench_id"
else
  start_fc "$out/fc.log"
fi

status=0
"$hilbench" campaign run "$source_dir/config/campaigns/fault_matrix.yaml" --bench "$bench_id" \
  --out "$out/fault_matrix" "${cfg[@]}" >"$out/fault_matrix.log" 2>&1 || status=$?
cat "$out/fault_matrix.log"
[ "$status" -eq 0 ] && pass "fault matrix: exit 0" || fail "fault matrix: exit $status"
python3 "$here/check_campaign_results.py" "$out/fault_matrix" \
  "$source_dir/config/campaigns/fault_matrix.yaml" --expect passed --runs 5 ||
  fail "fault matrix results"

status=0
"$hilbench" campaign run "$here/campaigns/failing.yaml" --bench "$bench_id" --no-plots \
  --out "$out/failing" "${cfg[@]}" >"$out/failing.log" 2>&1 || status=$?
cat "$out/failing.log"
[ "$status" -eq 1 ] && pass "failing campaign: exit 1" || fail "failing campaign: exit $status (expected 1)"
python3 "$here/check_campaign_results.py" "$out/failing" "$here/campaigns/failing.yaml" \
  --expect failed --runs 1 || fail "failing campaign results"
grep -q "FAIL impossible hover.max_abs_error_deg.pitch" "$out/failing.log" &&
  pass "the failed check is named on stdout" || fail "the failed check is not named on stdout"

show_log "hilbench serve ($bus)" "$out/serve.log"
show_log "hexa-fc" "$out/fc.log"
finish
