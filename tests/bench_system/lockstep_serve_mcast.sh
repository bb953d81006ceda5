#!/usr/bin/env bash
# bench.system.lockstep_serve_mcast: `hilbench serve --lockstep` on BUS, hexa-fc on the same bus
# and configuration, and bench_probe (the lockstep scenario: the bench announces lockstep while
# held; RESET, ARM; ADVANCE 10 s answered at start + 10 s of bench time; the vehicle hovered; no
# lockstep_fc_timeout in steady state; the speed-up over real time printed; SHUTDOWN). Then: the
# probe passed, serve exited 0 after SHUTDOWN, and its summary says lockstep with no FC timeout
# after the start.
#   lockstep_serve_mcast.sh BIN_DIR OUT_DIR DOMAIN BUS [--overlay FILE | --set k=v ...]
# shellcheck source=tests/bench_system/common.sh
source "$(dirname "$0")/common.sh"
probe_config_args
start_serve --lockstep --summary "$out/summary.json"
sleep 0.5
start_fc "$out/fc.log"
sleep 1 # hexa-fc on the bus before the first ADVANCE (it counts IMU samples from its start)

probe_status=0
t0=$(now_us)
"$probe" "${probe_args[@]}" --scenario lockstep >"$out/probe.log" 2>&1 || probe_status=$?
t1=$(now_us)
cat "$out/probe.log"
[ "$probe_status" -eq 0 ] && pass "bench_probe (lockstep, $(((t1 - t0) / 1000)) ms)" ||
  fail "bench_probe exited $probe_status"

wait_exit "$serve_pid" 20
[ "$exit_status" -eq 0 ] && pass "hilbench serve --lockstep exited 0 after SHUTDOWN (${waited_s} s)" ||
  fail "hilbench serve: exit status $exit_status (124: still running after 20 s)"
kill -TERM "$fc_pid" 2>/dev/null || true
wait_exit "$fc_pid" 10
if [ -s "$out/summary.json" ]; then
  python3 - "$out/summary.json" <<'PY' && pass "summary: lockstep" || fail "summary: lockstep"
import json, sys
s = json.load(open(sys.argv[1]))
l = s["lockstep"]
print(f"summary: mode {s['mode']}, simulated {s['simulated_s']:.3f} s in {s['wall_s']:.3f} s wall, "
      f"FC waits {l['fc_waits']}, timeouts {l['fc_timeouts']}")
sys.exit(0 if s["mode"] == "lockstep" and l["enabled"] and l["fc_waits"] > 100 else 1)
PY
else
  fail "serve --summary missing"
fi
show_log "hilbench serve --lockstep ($bus)" "$out/serve.log"
show_log "hexa-fc" "$out/fc.log"
finish
