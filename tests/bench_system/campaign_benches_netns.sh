#!/usr/bin/env bash
# bench.system.campaign_benches_netns: `hilbench campaign run` spreads a campaign over three real
# benches in three network namespaces, and survives losing one of them (kill -9) mid-run.
#   campaign_benches_netns.sh BIN_DIR OUT_DIR DOMAIN BUS [--overlay FILE | --set k=v ...]
# Must run in a private network namespace of its own (CTest runs inside `unshare -n` with lo up,
# scripts/test): it refuses (exit 77, skipped) where it sees any interface but lo at its start.
#
# Network: this script's namespace (the runner's) gets a bridge hb0, 10.77.0.1/24; each bench bN
# (N = 1..3) gets a namespace of its own, held by an `unshare -n sleep` process (entered with
# nsenter -t PID -n: no `ip netns`, nothing under /run/netns), with lo up and eth0 10.77.0.1N/24,
# the other end of a veth pair (hvN) on hb0. In bench bN's namespace run `hilbench serve
# --bench-id bN --bus BUS` and its own hexa-fc on BUS: mcast:0 is UDP multicast on that
# namespace's loopback, so each bench has a CAN bus of its own (checked below, with a listener on
# the bus's group in the other namespaces while only b1's pair runs). DDS runs over the veths
# only: dds/profiles-netns.xml, one participant profile per namespace (hilbench_netns_runner,
# _b1.._b3), each UDPv4 whitelisted to its own address and discovering the others by unicast.
#
#   A. the campaign campaigns/pitch_delta_grid.yaml (6 runs) on b1, b2 and b3: every run passes,
#      every bench takes a run;
#   B. the same on b1 alone (the throughput baseline);
#   C. the same on the three, and 1 s after b3 reports a run started, kill -9 b3's hilbench
#      serve: every run passes on b1 and b2, the store notes "re-queued: bench b3 lost ..." for
#      the run b3 lost, b3 takes no later run, the runner's output says "re-queued (...)";
#   then the throughput (runs per minute of wall time) of A, B and C, from the stores.
# Load on 2 shared cores: config/overlays/hover-experiment.yaml (50 Hz controller), physics and
# IMU at 500 Hz, telemetry at 50 Hz, no recording and no plots; hexa-fc's IMU-silence failsafe
# at 0.25 s (common.sh), hexa-fc under SCHED_FIFO 10 where permitted.
# shellcheck source=tests/bench_system/common.sh
source "$(dirname "$0")/common.sh"

benches=(b1 b2 b3)
declare -A addr=([runner]=10.77.0.1 [b1]=10.77.0.11 [b2]=10.77.0.12 [b3]=10.77.0.13)
campaign=$here/campaigns/pitch_delta_grid.yaml
profiles=$here/dds/profiles-netns.xml
t_start=$(now_us)

# Safety: only ever build the bridge inside a private network namespace (lo alone at the start).
others=$(ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }' | grep -vx lo || true)
if [ -n "$others" ]; then
  echo "SKIP: not in a private network namespace (interfaces besides lo: $(echo $others))"
  exit 77
fi
if ! unshare -n true 2>/dev/null; then
  echo "SKIP: cannot create network namespaces here (unshare -n)"
  exit 77
fi

cfg+=(--set "dds.profiles_file=$profiles"
  --set bench.physics_rate_hz=500 --set sensors.imu.rate_hz=500
  --set telemetry.vehicle_state_rate_hz=50 --set telemetry.imu_rate_hz=50
  --set telemetry.esc_rate_hz=50)
fc_prefix=()
if chrt -f 10 true 2>/dev/null; then fc_prefix=(chrt -f 10); fi

net_cleanup() {
  cleanup
  ip link del hb0 2>/dev/null || true
}
trap net_cleanup EXIT

# --- the network
ip link add hb0 type bridge stp_state 0 forward_delay 0
ip addr add "${addr[runner]}/24" dev hb0
ip link set hb0 up
declare -A ns_pid
for b in "${benches[@]}"; do
  start_bg "$out/ns-$b.log" unshare -n sleep 1000
  ns_pid[$b]=$last_pid
done
sleep 0.2
for b in "${benches[@]}"; do
  n=${b#b}
  p=${ns_pid[$b]}
  ip link add "hv$n" type veth peer name eth0 netns "$p"
  ip link set "hv$n" master hb0 up
  nsenter -t "$p" -n ip link set lo up
  nsenter -t "$p" -n ip addr add "${addr[$b]}/24" dev eth0
  nsenter -t "$p" -n ip link set eth0 up
done
# Every bench namespace reaches the runner's address over its veth (a UDP datagram from each,
# heard in the runner's namespace with the bench's address as its source).
cat >"$out/udp_reach.py" <<'EOF'
import socket, sys, time
if sys.argv[1] == "listen":
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind((sys.argv[2], 47999))
    s.settimeout(0.2)
    heard, end = set(), time.time() + float(sys.argv[3])
    while time.time() < end and len(heard) < int(sys.argv[4]):
        try:
            heard.add(s.recvfrom(64)[1][0])
        except socket.timeout:
            pass
    print(" ".join(sorted(heard)))
else:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for _ in range(5):
        s.sendto(b"reach", (sys.argv[2], 47999))
        time.sleep(0.1)
EOF
python3 "$out/udp_reach.py" listen "${addr[runner]}" 10 "${#benches[@]}" >"$out/udp_reach.txt" &
listener=$!
sleep 0.5
for b in "${benches[@]}"; do
  nsenter -t "${ns_pid[$b]}" -n python3 "$out/udp_reach.py" send "${addr[runner]}" &
done
wait "$listener" || true
heard=" $(cat "$out/udp_reach.txt") "
for b in "${benches[@]}"; do
  [[ $heard == *" ${addr[$b]} "* ]] && pass "$b (${addr[$b]}) reaches the runner (${addr[runner]}) over its veth" ||
    fail "$b (${addr[$b]}) does not reach the runner (${addr[runner]}): heard from$heard"
done
for b in "${benches[@]}"; do
  echo "--- namespace of $b (held by pid ${ns_pid[$b]})"
  nsenter -t "${ns_pid[$b]}" -n ip -brief addr
done
echo "--- the runner's namespace"
ip -brief addr

# mcast_listen [nsenter ARGS]: datagrams heard in 1 s on BUS's multicast group
# (239.65.82.0:57732) on the loopback of this namespace, or of the one nsenter enters.
cat >"$out/mcast_listen.py" <<'EOF'
import socket, time
group, port = "239.65.82.0", 57732
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
s.bind((group, port))
s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
             socket.inet_aton(group) + socket.inet_aton("127.0.0.1"))
s.settimeout(0.05)
n, end = 0, time.time() + 1.0
while time.time() < end:
    try:
        s.recv(256)
        n += 1
    except socket.timeout:
        pass
print(n)
EOF
mcast_listen() { "$@" python3 "$out/mcast_listen.py"; }
[ "$bus" = mcast:0 ] || { fail "this test is written for bus mcast:0, not $bus"; finish; }

# --- the benches: serve + hexa-fc in each namespace
start_bench() {
  local b=$1 p=${ns_pid[$1]}
  start_bg "$out/serve-$b.log" nsenter -t "$p" -n -- "$hilbench" serve --bus "$bus" \
    --bench-id "$b" "${cfg[@]}" --set "dds.participant_profile=hilbench_netns_$b" \
    --no-record --duration 600
  serve_pids[$b]=$last_pid
  sleep 0.3
  start_bg "$out/fc-$b.log" nsenter -t "$p" -n -- "${fc_prefix[@]}" "$hexa_fc" --bus "$bus" \
    "${cfg[@]}" --set "dds.bench_id=$b"
  fc_pids[$b]=$last_pid
}
declare -A serve_pids fc_pids
start_bench b1
sleep 1.5
# Separate buses: b1's bus is busy in its own namespace, silent in every other one.
heard_b1=$(mcast_listen nsenter -t "${ns_pid[b1]}" -n)
heard_b2=$(mcast_listen nsenter -t "${ns_pid[b2]}" -n)
heard_b3=$(mcast_listen nsenter -t "${ns_pid[b3]}" -n)
heard_runner=$(mcast_listen)
echo "CAN frames (datagrams on $bus) in 1 s with only b1's pair running: b1 $heard_b1, b2 $heard_b2, b3 $heard_b3, runner $heard_runner"
[ "${heard_b1:-0}" -gt 100 ] && pass "$bus in b1's namespace carries b1's bus ($heard_b1 frames/s)" ||
  fail "$bus in b1's namespace: $heard_b1 frames in 1 s"
for w in b2 b3 runner; do
  v=heard_$w
  [ "${!v}" = 0 ] && pass "$bus in $w's namespace does not hear b1's bus" ||
    fail "$bus in $w's namespace heard ${!v} frames of b1's bus"
done
start_bench b2
start_bench b3
sleep 1
for b in "${benches[@]}"; do
  alive "${serve_pids[$b]}" || fail "$b: hilbench serve exited at its start"
  alive "${fc_pids[$b]}" || fail "$b: hexa-fc exited at its start"
done

runner_cfg=("${cfg[@]}" --set dds.participant_profile=hilbench_netns_runner)
# run_campaign LABEL BENCH...: the campaign on these benches, in the background; pid in $camp_pid.
run_campaign() {
  local label=$1
  shift
  local args=()
  for b in "$@"; do args+=(--bench "$b"); done
  start_bg "$out/$label.log" "$hilbench" campaign run "$campaign" "${args[@]}" --no-plots \
    --bench-wait 30 --out "$out/$label" "${runner_cfg[@]}"
  camp_pid=$last_pid
}
# finish_campaign LABEL: waits for it (150 s at most); its exit status must be 0.
finish_campaign() {
  wait_exit "$camp_pid" 150
  tr '\r' '\n' <"$out/$1.log" | sed 's/\x1b\[2K//g' | grep -v '^$' || true
  [ "$exit_status" -eq 0 ] && pass "$1: campaign run exit 0 (${waited_s} s)" ||
    fail "$1: campaign run exit $exit_status"
  python3 "$here/check_campaign_results.py" "$out/$1" "$campaign" --expect passed --runs 6 ||
    fail "$1: results"
}

echo "=== A: the campaign on b1, b2, b3"
run_campaign three b1 b2 b3
finish_campaign three
python3 "$here/check_campaign_benches.py" "$out/three" --benches b1,b2,b3 || fail "A: spread"

echo "=== B: the campaign on b1 alone"
run_campaign one b1
finish_campaign one
python3 "$here/check_campaign_benches.py" "$out/one" --benches b1 || fail "B: one bench"

echo "=== C: the campaign on b1, b2, b3; kill -9 b3's hilbench serve in its run"
run_campaign lost b1 b2 b3
killed_at=
deadline=$(($(now_us) + 60000000))
while alive "$camp_pid" && (($(now_us) < deadline)); do
  if tr '\r' '\n' <"$out/lost.log" | grep -q " on b3: started"; then
    sleep 1
    killed_at=$(date +%s.%N)
    kill -KILL "${serve_pids[b3]}"
    echo "killed b3's hilbench serve (pid ${serve_pids[b3]}) at $killed_at"
    break
  fi
  sleep 0.1
done
[ -n "$killed_at" ] || fail "C: b3 never reported a step, nothing was killed"
finish_campaign lost
wait_exit "${serve_pids[b3]}" 2
[ "$exit_status" -eq 137 ] && pass "C: b3's hilbench serve died of the kill" ||
  fail "C: b3's hilbench serve: exit status $exit_status"
python3 "$here/check_campaign_benches.py" "$out/lost" --benches b1,b2,b3 --lost b3 \
  --log "$out/lost.log" ${killed_at:+--killed-at "$killed_at"} || fail "C: bench loss"

for b in b1 b2; do
  alive "${serve_pids[$b]}" || fail "$b: hilbench serve died during the test"
  alive "${fc_pids[$b]}" || fail "$b: hexa-fc died during the test"
done
for b in "${benches[@]}"; do
  grep -qi "failsafe" "$out/fc-$b.log" && echo "note: $b's hexa-fc log mentions a failsafe" || true
done

echo "=== throughput"
python3 "$here/check_campaign_benches.py" --throughput "B: 1 bench (b1)=$out/one" \
  "A: 3 benches=$out/three" "C: 3 benches, b3 lost=$out/lost"
echo "DDS over the bridge hb0 (the runner's side): RX $(cat /sys/class/net/hb0/statistics/rx_bytes) bytes, TX $(cat /sys/class/net/hb0/statistics/tx_bytes) bytes"
echo "test time: $(awk -v a="$t_start" -v b="$(now_us)" 'BEGIN { printf "%.1f", (b - a) / 1e6 }') s"
if [ "$failed" -ne 0 ]; then
  for b in "${benches[@]}"; do
    show_log "hilbench serve $b" "$out/serve-$b.log"
    show_log "hexa-fc $b" "$out/fc-$b.log"
  done
fi
finish
