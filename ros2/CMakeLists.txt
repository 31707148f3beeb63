# The ROS 2 message types on the wire (docs/ros2.md): the IDL of idl/ (ROS 2's DDS mapping:
# modules <pkg>::msg::dds_, types <Type>_) compiled to C by Cyclone's idlc at build time, and the
# loopback Cyclone configuration every fleetform participant starts from, in one static library.
# idlc_generate comes with Cyclone's CMake package (find_package(CycloneDDS)).
file(GLOB_RECURSE fleetform_ros2_idl_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
idlc_generate(TARGET fleetform_ros2_idl FILES ${fleetform_ros2_idl_files}
              BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
              DEFAULT_EXTENSIBILITY final)

# The configuration file as a C string (one source of truth for the bridge's default and the
# tests' CYCLONEDDS_URI).
set(fleetform_loopback_c ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.c)
add_custom_command(
  OUTPUT ${fleetform_loopback_c}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml
          -DOUTPUT=${fleetform_loopback_c} -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the loopback Cyclone DDS configuration")

add_library(fleetform_ros2_wire STATIC ${fleetform_loopback_c})
target_link_libraries(fleetform_ros2_wire PRIVATE fleetform_ros2_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(fleetform_ros2_wire PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set(FLEETFORM_ROS2_LOOPBACK_XML ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml PARENT_SCOPE)
