# Parts of the hilbench executable (server/app/) with behaviour of their own; its sources are no
# library, so app_tests compiles the ones it tests.
#   app.OwnedFlightController.*  the flight-controller process `hilbench serve --fc` owns: start,
#                                restart with a run's keys (a recording stand-in for hexa-fc),
#                                refusals, a process that exits at start or is killed
set(APP_DIR ${PROJECT_SOURCE_DIR}/server/app)
add_executable(app_tests owned_flight_controller_test.cpp ${APP_DIR}/owned_flight_controller.cpp
                         ${APP_DIR}/child_process.cpp)
target_link_libraries(app_tests PRIVATE hilbench_server GTest::gtest GTest::gtest_main)
target_include_directories(app_tests PRIVATE ${APP_DIR})
gtest_discover_tests(app_tests TEST_PREFIX app. DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)

# The parent's cost of starting a child (ChildProcess's vfork against fork): prints numbers.
add_executable(child_spawn_benchmark child_spawn_benchmark.cpp ${APP_DIR}/child_process.cpp)
target_include_directories(child_spawn_benchmark PRIVATE ${APP_DIR})
