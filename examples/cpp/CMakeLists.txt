# A program of your own built against an installed fleetform:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<fleetform's install prefix>
#   cmake --build build-example && ./build-example/step_fleet
cmake_minimum_required(VERSION 3.20)
project(fleetform_step_fleet LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(fleetform 0.1 CONFIG REQUIRED)

add_executable(step_fleet step_fleet.cpp)
# fleetform::fleetform brings its headers, C++20 and its dependencies (Eigen, nlohmann_json, ...).
target_link_libraries(step_fleet PRIVATE fleetform::fleetform)
