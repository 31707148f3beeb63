find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per area, so a broken area does not hide the others' results.
function(fleetform_area_tests area)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(fleetform_tests_${area} ${sources})
  target_link_libraries(fleetform_tests_${area} PRIVATE fleetform_${area} ${ARGN} GTest::gtest_main fleetform_warnings)
  if(TARGET fleetform_cli)
    add_dependencies(fleetform_tests_${area} fleetform_cli)  # CLI tests call the program
  endif()
  target_include_directories(fleetform_tests_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fleetform_tests_${area} PRIVATE
    FLEETFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEETFORM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(fleetform_tests_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
endfunction()

fleetform_area_tests(common)
fleetform_area_tests(model)
fleetform_area_tests(reference)
fleetform_area_tests(control)
fleetform_area_tests(formation)
fleetform_area_tests(slam)
fleetform_area_tests(world)
fleetform_area_tests(nav)
fleetform_area_tests(scenario)
fleetform_area_tests(io)
fleetform_area_tests(plot)
fleetform_area_tests(sim fleetform)
fleetform_area_tests(study fleetform)

# ROS 2 over DDS (docs/ros2.md): fleetform_tests_ros2 and the played ROS 2 nodes it starts
# (tests/ros2/players/, plain Cyclone C API, none of the bridge's code). Every participant of these
# tests uses the loopback-only Cyclone configuration (CYCLONEDDS_URI), never Cyclone's defaults.
if(TARGET fleetform_ros2)
  add_executable(fleetform_ros2_player ${CMAKE_CURRENT_SOURCE_DIR}/ros2/players/player.cpp)
  target_link_libraries(fleetform_ros2_player PRIVATE fleetform_ros2_wire fleetform_warnings)
  file(GLOB ros2_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ros2/*.cpp)
  add_executable(fleetform_tests_ros2 ${ros2_test_sources})
  target_link_libraries(fleetform_tests_ros2 PRIVATE fleetform_ros2 fleetform GTest::gtest_main
                                                     fleetform_warnings)
  add_dependencies(fleetform_tests_ros2 fleetform_ros2_player fleetform_cli)
  target_include_directories(fleetform_tests_ros2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fleetform_tests_ros2 PRIVATE
    FLEETFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEETFORM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FLEETFORM_ROS2_PLAYER="$<TARGET_FILE:fleetform_ros2_player>")
  gtest_discover_tests(fleetform_tests_ros2 DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ros2 ENVIRONMENT "CYCLONEDDS_URI=file://${FLEETFORM_ROS2_LOOPBACK_XML}"
               TIMEOUT 60)
endif()
