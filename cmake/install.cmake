# Installation of fleetform: the public headers, the static libraries, the `fleetform` program
# and a CMake package, so that another project can do
#
#   find_package(fleetform CONFIG REQUIRED)             # or: ... REQUIRED COMPONENTS plot
#   target_link_libraries(app PRIVATE fleetform::fleetform)   # everything but the figures
#   target_link_libraries(app PRIVATE fleetform::plot)        # the figures (PLplot/cairo)
#   target_link_libraries(app PRIVATE fleetform::ros2)        # the ROS 2 bridge (Cyclone DDS)
#
# Three export sets: fleetformTargets (the simulation library), fleetformPlotTargets (the
# figures) and, when the bridge was built, fleetformRos2Targets (the ROS 2 bridge). The package
# config loads the second only when PLplot is found through pkg-config and the third only when
# Cyclone DDS is found, so users without them still get fleetform::fleetform. Included at the end of
# the top-level CMakeLists.txt, after every target exists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# On by default when fleetform is the top-level project, off when it is added with
# add_subdirectory() / FetchContent.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(fleetform_install_default ON)
else()
  set(fleetform_install_default OFF)
endif()
option(FLEETFORM_INSTALL "Generate the install rules (headers, libraries, program, CMake package)"
       ${fleetform_install_default})
if(NOT FLEETFORM_INSTALL)
  return()
endif()

set(fleetform_install_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/fleetform)

# The libraries to export are found from the link graph, so that a new area is exported as soon as
# `fleetform` (or `fleetform_plot`) links it: fleetform_closure(libs deps target...) collects the
# given targets and every fleetform_* library they link, transitively, into `libs`, and the other
# libraries they link (Eigen3::Eigen, yaml-cpp, ...) into `deps`. Areas nothing exported links
# (e.g. the MPI driver of the program) are left out of the package.
function(fleetform_closure out_libs out_deps)
  set(seen "")
  set(deps "")
  set(todo ${ARGN})
  while(todo)
    list(POP_FRONT todo target)
    if(NOT TARGET ${target} OR target IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${target})
    get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
    get_target_property(type ${target} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(private_links ${target} LINK_LIBRARIES)
      list(APPEND links ${private_links})
    endif()
    foreach(link IN LISTS links)
      if(link MATCHES "^\\$<LINK_ONLY:([^$<>]+)>$")  # a static library's private dependency
        set(link ${CMAKE_MATCH_1})
      endif()
      if(link STREQUAL "fleetform_warnings" OR link MATCHES "^\\$<" OR link MATCHES "NOTFOUND$")
        continue()  # build-tree only
      elseif(link MATCHES "^fleetform(_[a-z0-9_]+)?$")
        list(APPEND todo ${link})
      elseif(TARGET ${link})
        list(APPEND deps ${link})
      endif()
    endforeach()
  endwhile()
  list(REMOVE_DUPLICATES deps)
  set(${out_libs} ${seen} PARENT_SCOPE)
  set(${out_deps} ${deps} PARENT_SCOPE)
endfunction()
fleetform_closure(fleetform_library_targets fleetform_library_deps fleetform)
fleetform_closure(fleetform_plot_targets fleetform_plot_deps fleetform_plot)
list(REMOVE_ITEM fleetform_plot_targets ${fleetform_library_targets})
list(REMOVE_ITEM fleetform_library_targets fleetform_plot)
list(REMOVE_ITEM fleetform_plot_deps ${fleetform_library_deps})
# The ROS 2 bridge (fleetform::ros2, with its wire types fleetform::ros2_wire), when it is built:
# a third export set, loaded by the package config when Cyclone DDS is found.
set(fleetform_ros2_targets "")
set(fleetform_ros2_deps "")
if(TARGET fleetform_ros2)
  fleetform_closure(fleetform_ros2_targets fleetform_ros2_deps fleetform_ros2)
  list(REMOVE_ITEM fleetform_ros2_targets ${fleetform_library_targets})
  list(REMOVE_ITEM fleetform_ros2_deps ${fleetform_library_deps})
endif()

# The find_dependency() calls of the package config, one per package of an imported target the
# exported libraries link (<Package>::<name>, or yaml-cpp), with the version the top-level
# CMakeLists.txt asks for. PkgConfig:: targets (PLplot, cairo) the config finds itself.
set(fleetform_dependency_args_Eigen3 "3.3 NO_MODULE")
set(fleetform_dependency_args_nlohmann_json "3")
function(fleetform_dependency_calls out macro)
  set(text "")
  set(packages "")
  foreach(dep IN LISTS ARGN)
    if(dep MATCHES "^PkgConfig::")
      continue()
    elseif(dep MATCHES "^([^:]+)::")
      set(package ${CMAKE_MATCH_1})
    else()
      set(package ${dep})
    endif()
    if(package IN_LIST packages)
      continue()
    endif()
    list(APPEND packages ${package})
    string(STRIP "${macro}(${package} ${fleetform_dependency_args_${package}}" call)
    string(APPEND text "${call})\n")
  endforeach()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
fleetform_dependency_calls(FLEETFORM_FIND_DEPENDENCIES find_dependency ${fleetform_library_deps})
# Further dependencies of the figures only (beyond PLplot), found quietly: without them the
# package still provides fleetform::fleetform.
set(fleetform_plot_extra_deps ${fleetform_plot_deps})
list(FILTER fleetform_plot_extra_deps EXCLUDE REGEX "^PkgConfig::")
fleetform_dependency_calls(FLEETFORM_FIND_PLOT_DEPENDENCIES "find_package" ${fleetform_plot_extra_deps})
string(REPLACE ")\n" " QUIET)\n" FLEETFORM_FIND_PLOT_DEPENDENCIES "${FLEETFORM_FIND_PLOT_DEPENDENCIES}")
set(FLEETFORM_PLOT_DEPENDENCY_TARGETS ${fleetform_plot_extra_deps})
fleetform_dependency_calls(FLEETFORM_FIND_ROS2_DEPENDENCIES "find_package" ${fleetform_ros2_deps})
string(REPLACE ")\n" " CONFIG QUIET)\n" FLEETFORM_FIND_ROS2_DEPENDENCIES "${FLEETFORM_FIND_ROS2_DEPENDENCIES}")
set(FLEETFORM_ROS2_DEPENDENCY_TARGETS ${fleetform_ros2_deps})

# The include directory of every library is its $<INSTALL_INTERFACE:...> (CMakeLists.txt).

# Headers: the whole public tree (fleetform.hpp and include/fleetform/<area>/*.hpp).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/fleetform
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT fleetform_development
        FILES_MATCHING PATTERN "*.hpp")

install(TARGETS ${fleetform_library_targets}
        EXPORT fleetformTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT fleetform_development)
install(TARGETS ${fleetform_plot_targets}
        EXPORT fleetformPlotTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT fleetform_development)
if(fleetform_ros2_targets)
  install(TARGETS ${fleetform_ros2_targets}
          EXPORT fleetformRos2Targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT fleetform_development)
  # The C types idlc made of ros2/idl/, which the bridge's public headers include.
  install(DIRECTORY ${PROJECT_BINARY_DIR}/ros2/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fleetform/ros2/wire
          COMPONENT fleetform_development
          FILES_MATCHING PATTERN "*.h"
          PATTERN "CMakeFiles" EXCLUDE)
  install(EXPORT fleetformRos2Targets
          NAMESPACE fleetform::
          FILE fleetformRos2Targets.cmake
          DESTINATION ${fleetform_install_cmakedir}
          COMPONENT fleetform_development)
endif()
install(TARGETS fleetform_cli
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT fleetform_runtime)
# The files the built-in scenarios refer to (office-map's occupancy map): the program finds them
# at <bin>/../share/fleetform/scenarios (src/scenario/data_dirs.hpp).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/maps
        DESTINATION ${CMAKE_INSTALL_DATADIR}/fleetform/scenarios
        COMPONENT fleetform_runtime)

install(EXPORT fleetformTargets
        NAMESPACE fleetform::
        FILE fleetformTargets.cmake
        DESTINATION ${fleetform_install_cmakedir}
        COMPONENT fleetform_development)
install(EXPORT fleetformPlotTargets
        NAMESPACE fleetform::
        FILE fleetformPlotTargets.cmake
        DESTINATION ${fleetform_install_cmakedir}
        COMPONENT fleetform_development)

configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/fleetformConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fleetformConfig.cmake
  INSTALL_DESTINATION ${fleetform_install_cmakedir})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/fleetformConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fleetformConfig.cmake
              ${PROJECT_BINARY_DIR}/fleetformConfigVersion.cmake
        DESTINATION ${fleetform_install_cmakedir}
        COMPONENT fleetform_development)
