add_executable(can_nodes_tests node_core_test.cpp esc_node_test.cpp flight_controller_node_test.cpp
                               flight_controller_failsafe_test.cpp arming_supervisor_test.cpp
                               flight_controller_lockstep_clock_test.cpp
                               sensor_nodes_test.cpp
                               bus_monitor_test.cpp)
target_link_libraries(can_nodes_tests PRIVATE hilbench_can_nodes hilbench_fc_node
                                              hilbench_can_transport GTest::gtest GTest::gtest_main)
target_include_directories(can_nodes_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(can_nodes_tests PRIVATE HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(can_nodes_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS can)
