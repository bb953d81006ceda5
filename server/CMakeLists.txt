add_subdirectory(dds)
# server/: composes controller/, plant_rt/, can_bridge/ and the DDS layer (dds/): configuration,
# lockstep runs, campaigns, the real-time bench server and its DDS front end, run folders, and
# the hilbench executable.
# Campaign results (src/campaign/): the SQLite results store, JUnit XML and reports; sha256 of the
# campaign file through OpenSSL's EVP API.
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
file(GLOB HILBENCH_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
                                                     ${CMAKE_CURRENT_SOURCE_DIR}/src/campaign/*.cpp)
add_library(hilbench_server STATIC ${HILBENCH_SERVER_SOURCES})
target_include_directories(hilbench_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hilbench_server PUBLIC hilbench_controller hilbench_plant hilbench_fc_node
                                             hilbench_can_nodes hilbench_can_transport hilbench_can_bus_model
                                             hilbench_dds
                                             yaml-cpp nlohmann_json::nlohmann_json
                                             SQLite::SQLite3 OpenSSL::Crypto)

file(GLOB HILBENCH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp
                                                  ${CMAKE_CURRENT_SOURCE_DIR}/app/timing/*.cpp)
add_executable(hilbench ${HILBENCH_APP_SOURCES})
target_include_directories(hilbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_link_libraries(hilbench PRIVATE hilbench_server hilbench_can_bus_model_log hilbench_can_bus_bridge CLI11::CLI11)
target_compile_definitions(hilbench PRIVATE
  HILBENCH_DEFAULT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  HILBENCH_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
  HILBENCH_FC_EXECUTABLE="$<TARGET_FILE:hexa-fc>")
add_dependencies(hilbench hexa-fc)
