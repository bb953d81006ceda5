# System tests of the bench server (hilbench serve / run) as a user runs it: the bench, hexa-fc
# and a DDS client (bench_probe) as separate processes on a real bus, with the run folder checked
# afterwards. Every test opens sockets: CTest runs inside `unshare -n` with lo up (scripts/test).
#   bench.system.serve_mcast         serve + hexa-fc + bench_probe: telemetry rates, hover sanity,
#                                    statistics, every command's acknowledgement, SHUTDOWN; the
#                                    run folder (serve_mcast.sh)
#   bench.system.fc_kill_mcast       kill -9 hexa-fc mid-hover: ESC timeouts in time, the bench
#                                    keeps running, a restarted hexa-fc arms only on DISARM, ARM
#   bench.system.serve_kill9_mcast   kill -9 hilbench serve, then hilbench run: the run folder is
#                                    complete up to the last second, no process left behind
#   bench.system.run_mcast           hilbench run: the default mission, its summary table, Ctrl-C
#   bench.system.campaign_mcast      hilbench campaign run: the fault matrix passes, an impossible
#                                    check fails with exit 1; store, JUnit, report (campaign_mcast.sh)
#   bench.system.campaign_benches_netns  hilbench campaign run over three benches (serve + hexa-fc
#                                    each) in network namespaces on a private bridge, DDS over
#                                    the veths: runs spread, a kill -9'd bench's run re-queued
#                                    (campaign_benches_netns.sh)
#   bench.system.lockstep_serve_mcast  serve --lockstep + hexa-fc + bench_probe (lockstep):
#                                    ADVANCE 10 s answered at start + 10 s, hover, no FC
#                                    timeout, the speed-up printed (lockstep_serve_mcast.sh)
#   bench.system.campaign_lockstep_fc_mcast  serve --lockstep --fc hexa-fc + campaign run
#                                    --lockstep: runs restart hexa-fc with their controller keys,
#                                    IMU failsafe within 60 ms of bench time; a bench without
#                                    --fc refuses such runs (campaign_lockstep_fc_mcast.sh)
#   bench.system.campaign_stall_mcast  hilbench serve held up (SIGSTOP) during a run: the run is
#                                    run again, an error with no re-run left, judged (and failed)
#                                    with the check off (campaign_stall_mcast.sh)
#   bench.system.serve_socketcan_uml serve_mcast's checks on SocketCAN vcan0 in the UML guest
add_executable(bench_probe bench_probe.cpp probe_link.cpp telemetry_checks.cpp command_checks.cpp
                           fc_kill_checks.cpp lockstep_checks.cpp ${PROJECT_SOURCE_DIR}/tests/dds/asan_default_options.cpp)
target_link_libraries(bench_probe PRIVATE hilbench_dds CLI11::CLI11)

set(BENCH_SYSTEM_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(BENCH_SYSTEM_OUT ${PROJECT_BINARY_DIR}/bench_system)
set(BENCH_SYSTEM_HOVER ${PROJECT_SOURCE_DIR}/config/overlays/hover-experiment.yaml)
# Each test on its own DDS domain (clear of 0, the default, and of tests/dds's 20..99).
function(bench_system_test name domain script)
  add_test(NAME bench.system.${name}
           COMMAND ${BENCH_SYSTEM_DIR}/${script} ${PROJECT_BINARY_DIR} ${BENCH_SYSTEM_OUT}/${name}
                   ${domain} ${ARGN})
  set_tests_properties(bench.system.${name} PROPERTIES LABELS "system" TIMEOUT 240 RUN_SERIAL TRUE)
endfunction()

bench_system_test(serve_mcast 110 serve_mcast.sh mcast:0 --overlay ${BENCH_SYSTEM_HOVER})
bench_system_test(fc_kill_mcast 111 fc_kill_mcast.sh mcast:0 --overlay ${BENCH_SYSTEM_HOVER})
bench_system_test(serve_kill9_mcast 112 serve_kill9_mcast.sh mcast:0 --overlay ${BENCH_SYSTEM_HOVER})
bench_system_test(run_mcast 113 run_mcast.sh mcast:0)
bench_system_test(lockstep_serve_mcast 122 lockstep_serve_mcast.sh mcast:0
                  --overlay ${BENCH_SYSTEM_HOVER})
bench_system_test(campaign_mcast 116 campaign_mcast.sh mcast:0 --overlay ${BENCH_SYSTEM_HOVER})
bench_system_test(campaign_benches_netns 121 campaign_benches_netns.sh mcast:0
                  --overlay ${BENCH_SYSTEM_HOVER})
set_tests_properties(bench.system.campaign_benches_netns PROPERTIES TIMEOUT 200 SKIP_RETURN_CODE 77)
bench_system_test(campaign_lockstep_fc_mcast 124 campaign_lockstep_fc_mcast.sh mcast:0)
bench_system_test(campaign_stall_mcast 125 campaign_stall_mcast.sh mcast:0
                  --overlay ${BENCH_SYSTEM_HOVER})

# The serve test on real SocketCAN (vcan0) in the User-Mode Linux guest, registered where
# tests/can/system registers its UML tests (not under ASan: its shadow memory does not fit a
# guest process). The guest's one slow CPU runs bench, hexa-fc and probe at the reduced rates of
# config/overlays/uml-guest.yaml; DDS runs on the guest's own loopback (uml-run brings lo up).
# Rates are measured in bench time (a real-time factor below 1 does not count against them;
# the guest ran at 0.44); their tolerance is 30 % there instead of 20 %, the attitude bound
# 3 deg instead of 2 as tests/can/system allows the guest, the window 8 s (more of the 1 Hz
# samples at that pace), and the wall-clock silences allowed on the bus twice as long. The bench
# starts so slowly there that hexa-fc listens from its first frame; on the guest's jittery clock
# it can then arm on the start-of-run flick, disarm for a frame or two and arm again
# (vehicle_bus_side.cpp), which the 2 Hz ArmingStatus may show: one arming is not required.
if(NOT HILBENCH_SANITIZE)
  add_test(NAME bench.system.serve_socketcan_uml
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/uml-run --timeout 200 --
                   ${BENCH_SYSTEM_DIR}/serve_mcast.sh ${PROJECT_BINARY_DIR}
                   ${BENCH_SYSTEM_OUT}/serve_socketcan_uml 114 socketcan:vcan0
                   --overlay ${BENCH_SYSTEM_HOVER}
                   --overlay ${PROJECT_SOURCE_DIR}/config/overlays/uml-guest.yaml)
  set_tests_properties(bench.system.serve_socketcan_uml PROPERTIES
                       LABELS "system" TIMEOUT 300 RUN_SERIAL TRUE
                       ENVIRONMENT "PROBE_ARGS=--rate-tolerance 0.3 --max-tilt-deg 3 --wait-flying 60 --window 8;GAP_SCALE=2;ONE_ARMING=0")
endif()
