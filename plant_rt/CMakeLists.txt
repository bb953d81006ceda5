# Hexarotor plant: rigid body, rotors/ESCs, sensors, disturbances, stepping loops.
# Knows nothing of CAN, DDS or the controller; reaches the outside through small sensor/actuator interfaces.
file(GLOB HILBENCH_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hilbench_plant STATIC ${HILBENCH_PLANT_SOURCES})
target_include_directories(hilbench_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hilbench_plant PUBLIC Eigen3::Eigen)
