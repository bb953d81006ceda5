function(hilbench_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(sources)
    add_executable(${name} ${sources})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               HILBENCH_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${dir})
  endif()
endfunction()

hilbench_test_suite(controller_tests controller hilbench_controller)
hilbench_test_suite(plant_tests plant hilbench_plant)
