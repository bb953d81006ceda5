# Emulated DroneCAN nodes (the vehicle's ESCs, IMU, magnetometer, RC receiver, battery, AHRS)
# and the node core the flight controller's node shares; the bench's maintenance client and
# filler traffic (faults fc_restart, fc_overrun, babbling_node, bus_load).
file(GLOB HILBENCH_CAN_NODES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hilbench_can_nodes STATIC ${HILBENCH_CAN_NODES_SOURCES})
target_include_directories(hilbench_can_nodes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hilbench_can_nodes PUBLIC hilbench_can_core hilbench_can_codec
                                                hilbench_can_transfer hilbench_can_bus_model)
