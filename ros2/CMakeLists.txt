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

# The generated C sources are compiled into the library itself (not linked through idlc's
# INTERFACE target, whose sources name this build tree), so that it installs and exports as
# fleetform::ros2_wire (cmake/install.cmake); its headers install under
# <prefix>/include/fleetform/ros2/wire/ (geometry_msgs/msg/Twist.h, ...).
get_target_property(fleetform_ros2_generated fleetform_ros2_idl INTERFACE_SOURCES)
add_library(fleetform_ros2_wire STATIC ${fleetform_loopback_c} ${fleetform_ros2_generated})
target_link_libraries(fleetform_ros2_wire PUBLIC CycloneDDS::ddsc)
target_include_directories(fleetform_ros2_wire PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fleetform/ros2/wire>)
set_target_properties(fleetform_ros2_wire PROPERTIES EXPORT_NAME ros2_wire)
set(FLEETFORM_ROS2_LOOPBACK_XML ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml PARENT_SCOPE)
