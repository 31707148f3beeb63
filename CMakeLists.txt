cmake_minimum_required(VERSION 3.20)
project(fleetform VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FLEETFORM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLEETFORM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLEETFORM_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

# --- Python package (python/): on by default when pybind11 and NumPy are found for the
# interpreter (default /usr/bin/python3). The static libraries then need -fPIC to go into the
# extension module.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND AND NOT FLEETFORM_SANITIZE)
  set(fleetform_python_default ON)
else()
  set(fleetform_python_default OFF)
endif()
option(FLEETFORM_BUILD_PYTHON "Build the Python package (import fleetform)" ${fleetform_python_default})
if(FLEETFORM_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
# --- end Python package

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)  # oneTBB: the parallel tick of fleetform_sim
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # the frames of the videos (fleetform::plot)
# Occupancy-grid map images of the world area: PNG through libpng, PGM through netpbm (which has
# no CMake package: linked by name, so the installed package refers to no path of this machine).
find_package(PNG REQUIRED)
find_library(NETPBM_LIBRARY netpbm REQUIRED)
find_path(NETPBM_INCLUDE_DIR netpbm/pam.h REQUIRED)

add_library(fleetform_warnings INTERFACE)
target_compile_options(fleetform_warnings INTERFACE -Wall -Wextra -Wpedantic
  # GCC 12 reports std::string concatenations ("a" + s) as overlapping memcpy in libstdc++'s own
  # inlined code (GCC bug 105329, a false positive); the check is off for GCC only.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  # Clang fuses a*b + c into an FMA by default where the target has one (the AVX2/AVX-512F
  # kernels): the levels and the recorded outputs must give the same bits, as under GCC.
  # The kernels' optimize("fp-contract=off") attributes are GCC's; clang has the flag for every
  # file and ignores them (with a warning, unless told).
  $<$<CXX_COMPILER_ID:Clang>:-ffp-contract=off> $<$<CXX_COMPILER_ID:Clang>:-Wno-unknown-attributes>)
if(FLEETFORM_SANITIZE)
  target_compile_options(fleetform_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                      -fno-sanitize-recover=undefined)
  target_link_options(fleetform_warnings INTERFACE -fsanitize=address,undefined)
endif()

# One static library per stage of the data flow (docs/design.md §1); each is built from
# every source in src/<area>/ so that adding a component is adding a file pair.
# Public headers come from include/ in the build tree and <prefix>/include once installed; src/
# stays private, and so do the warning flags (build tree only: they are not exported).
include(GNUInstallDirs)
function(fleetform_area area)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${area}/*.cpp)
  set(public_includes $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(NOT sources)  # header-only so far
    add_library(fleetform_${area} INTERFACE)
    target_include_directories(fleetform_${area} INTERFACE ${public_includes})
    target_compile_features(fleetform_${area} INTERFACE cxx_std_20)
    target_link_libraries(fleetform_${area} INTERFACE Eigen3::Eigen ${ARG_DEPS})
  else()
    add_library(fleetform_${area} STATIC ${sources})
    target_include_directories(fleetform_${area} PUBLIC ${public_includes}
                                                  PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_compile_features(fleetform_${area} PUBLIC cxx_std_20)
    target_link_libraries(fleetform_${area} PUBLIC Eigen3::Eigen ${ARG_DEPS}
                                            PRIVATE $<BUILD_INTERFACE:fleetform_warnings>)
  endif()
  # Installed as fleetform::<area> (fleetform::plot, fleetform::sim, ...).
  set_target_properties(fleetform_${area} PROPERTIES EXPORT_NAME ${area})
endfunction()

fleetform_area(common)
fleetform_area(model DEPS fleetform_common)
fleetform_area(reference DEPS fleetform_common)
fleetform_area(control DEPS fleetform_model fleetform_reference nlohmann_json::nlohmann_json)
fleetform_area(formation DEPS fleetform_common fleetform_world)
fleetform_area(slam DEPS fleetform_common nlohmann_json::nlohmann_json fmt::fmt)
# World geometry, occupancy-grid maps and the 2-D lidar (docs/world.md).
fleetform_area(world DEPS fleetform_common yaml-cpp PNG::PNG)
target_link_libraries(fleetform_world PRIVATE netpbm)
target_include_directories(fleetform_world PRIVATE ${NETPBM_INCLUDE_DIR})
fleetform_area(scenario DEPS fleetform_reference fleetform_model fleetform_control fleetform_formation fleetform_slam fleetform_world yaml-cpp)
# A built-in scenario's relative `world.map` is read from $FLEETFORM_SCENARIO_DIR, the installed
# data beside the program (cmake/install.cmake) or the source tree's scenarios/
# (src/scenario/data_dirs.hpp).
include(GNUInstallDirs)
file(RELATIVE_PATH fleetform_scenario_dir_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/fleetform/scenarios)
target_compile_definitions(fleetform_scenario PRIVATE FLEETFORM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
                           FLEETFORM_SCENARIO_DIR_FROM_BIN="${fleetform_scenario_dir_from_bin}")
file(GLOB builtin_scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
set(builtin_scenarios_cpp ${PROJECT_BINARY_DIR}/generated/builtin_scenarios.cpp)
add_custom_command(
  OUTPUT ${builtin_scenarios_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${builtin_scenarios_cpp} -DSCENARIO_DIR=${PROJECT_SOURCE_DIR}/scenarios
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${builtin_scenario_files} ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Embedding built-in scenarios")
target_sources(fleetform_scenario PRIVATE ${builtin_scenarios_cpp})
fleetform_area(io DEPS fleetform_common nlohmann_json::nlohmann_json fmt::fmt)
# Navigation on the worlds' grids: log-odds mapping, A*, the dynamic window (docs/navigation.md).
fleetform_area(nav DEPS fleetform_world fleetform_io fmt::fmt)
fleetform_area(plot DEPS fleetform_common fleetform_io fleetform_slam fleetform_world nlohmann_json::nlohmann_json yaml-cpp fmt::fmt PkgConfig::PLPLOT PkgConfig::CAIRO)
fleetform_area(sim DEPS fleetform_scenario fleetform_io fleetform_nav nlohmann_json::nlohmann_json TBB::tbb)
# Studies (`fleetform sweep`): plans, a thread pool over Simulation, statistics, result files; the
# built-in studies of studies/ are embedded like the scenarios.
fleetform_area(study DEPS fleetform_sim yaml-cpp nlohmann_json::nlohmann_json)
file(GLOB builtin_study_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/studies/*.yaml)
set(builtin_studies_cpp ${PROJECT_BINARY_DIR}/generated/builtin_studies.cpp)
add_custom_command(
  OUTPUT ${builtin_studies_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${builtin_studies_cpp} -DSCENARIO_DIR=${PROJECT_SOURCE_DIR}/studies
          -DFUNCTION=embedded_studies -DNAMESPACE=fleetform::study
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${builtin_study_files} ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Embedding built-in studies")
target_sources(fleetform_study PRIVATE ${builtin_studies_cpp})
# Studies over MPI ranks (`mpirun -n N fleetform sweep`), with Debian's OpenMPI when found.
find_package(MPI COMPONENTS CXX QUIET)
option(FLEETFORM_WITH_MPI "Build the MPI study driver (mpirun -n N fleetform sweep)" ${MPI_CXX_FOUND})
if(FLEETFORM_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  fleetform_area(cluster DEPS fleetform_study MPI::MPI_CXX)
endif()

# ROS 2 over DDS (docs/ros2.md): the bridge fleetform::ros2 and `fleetform run --ros2`, with
# Cyclone DDS (Debian's cyclonedds-dev) and its IDL compiler idlc (cyclonedds-tools).
set(FLEETFORM_ROS2 AUTO CACHE STRING "ROS 2 bridge over Cyclone DDS: AUTO (when found), ON, OFF")
set_property(CACHE FLEETFORM_ROS2 PROPERTY STRINGS AUTO ON OFF)
set(fleetform_with_ros2 OFF)
if(NOT FLEETFORM_ROS2 STREQUAL "OFF")
  find_package(CycloneDDS CONFIG QUIET)
  find_program(FLEETFORM_IDLC idlc)
  if(CycloneDDS_FOUND AND FLEETFORM_IDLC)
    set(fleetform_with_ros2 ON)
  elseif(FLEETFORM_ROS2 STREQUAL "ON")
    message(FATAL_ERROR "FLEETFORM_ROS2=ON needs Cyclone DDS and idlc: apt-get install "
                        "cyclonedds-dev cyclonedds-tools (scripts/setup.sh)")
  else()
    message(STATUS "fleetform: the ROS 2 bridge is off (Cyclone DDS or idlc not found; "
                   "apt-get install cyclonedds-dev cyclonedds-tools)")
  endif()
endif()
if(fleetform_with_ros2)
  enable_language(C)
  add_subdirectory(ros2)
  fleetform_area(ros2 DEPS fleetform_sim fleetform_ros2_wire)
endif()

# The library users link: everything but the figures and videos (fleetform::plot, which needs
# PLplot and cairo).
add_library(fleetform INTERFACE)
target_link_libraries(fleetform INTERFACE fleetform_sim fleetform_study fleetform_world fleetform_nav)
add_library(fleetform::fleetform ALIAS fleetform)
add_library(fleetform::plot ALIAS fleetform_plot)

add_executable(fleetform_cli apps/fleetform/main.cpp apps/fleetform/sweep_command.cpp
                             apps/fleetform/figure_files.cpp apps/fleetform/video_command.cpp
                             apps/fleetform/slam_command.cpp apps/fleetform/ros2_option.cpp
                             apps/fleetform/set_option.cpp)
set_target_properties(fleetform_cli PROPERTIES OUTPUT_NAME fleetform RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(fleetform_cli PRIVATE fleetform::fleetform fleetform::plot CLI11::CLI11 fmt::fmt fleetform_warnings)
# `fleetform --version` (and fleetform.__version__, python/CMakeLists.txt) is project()'s VERSION.
target_compile_definitions(fleetform_cli PRIVATE FLEETFORM_VERSION="${PROJECT_VERSION}")
if(fleetform_with_ros2)
  target_link_libraries(fleetform_cli PRIVATE fleetform_ros2)
  target_compile_definitions(fleetform_cli PRIVATE FLEETFORM_WITH_ROS2=1)
endif()
if(FLEETFORM_WITH_MPI)
  target_link_libraries(fleetform_cli PRIVATE fleetform_cluster)
  target_compile_definitions(fleetform_cli PRIVATE FLEETFORM_WITH_MPI=1)
endif()

if(FLEETFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLEETFORM_BUILD_BENCHMARKS AND NOT FLEETFORM_SANITIZE)
  add_subdirectory(benchmarks)
endif()
# The Python package: <build>/python/fleetform (PYTHONPATH=<build>/python).
if(FLEETFORM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Installation: headers, libraries, the program and the CMake package (find_package(fleetform)).
include(cmake/install.cmake)
