# libFuzzer targets for the scenario and study readers (docs/testing.md, "Fuzzing").
# A separate project, so that the main build needs no clang:
#   CC=clang CXX=clang++ cmake -S fuzz -B build-fuzz -G Ninja && cmake --build build-fuzz -j2
# (scripts/fuzz.sh does this and runs the targets). It compiles the library sources the readers
# need straight from src/, instrumented for coverage and with ASan + UBSan. Studies only need their
# reader and planner (study_file, plan, builtin): no simulation, I/O, MPI, TBB or fmt.
cmake_minimum_required(VERSION 3.20)
project(fleetform_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with CC=clang CXX=clang++")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# The flags below decide the optimisation level, not the build type.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "")

get_filename_component(FLEETFORM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)

set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
set(fuzz_flags -g -O1 -fno-omit-frame-pointer ${fuzz_sanitizers})

# The library sources, area by area as the root CMakeLists.txt builds them (every source of
# src/<area>/), plus the embedded built-in scenarios and studies.
set(library_sources)
foreach(area common model reference control formation slam world scenario)
  file(GLOB_RECURSE area_sources CONFIGURE_DEPENDS ${FLEETFORM_ROOT}/src/${area}/*.cpp)
  list(APPEND library_sources ${area_sources})
endforeach()
# Sources that only the simulation uses (SLAM filter and sensors, formation fields and metrics,
# the batched plant): not linked into any target, so not compiled (a quarter of the build time).
# Should a reader come to need one, the link fails and names it.
list(FILTER library_sources EXCLUDE REGEX
     "/src/(slam/(chi2|ekf_slam|map_match|models|sensors)|formation/(fields|metrics|neighbor_grid)|model/plant_batch)\\.cpp$")
list(APPEND library_sources ${FLEETFORM_ROOT}/src/study/study_file.cpp
                            ${FLEETFORM_ROOT}/src/study/plan.cpp
                            ${FLEETFORM_ROOT}/src/study/builtin.cpp)

function(embed output dir)
  file(GLOB inputs CONFIGURE_DEPENDS ${dir}/*.yaml)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} -DSCENARIO_DIR=${dir} ${ARGN}
            -P ${FLEETFORM_ROOT}/cmake/embed_scenarios.cmake
    DEPENDS ${inputs} ${FLEETFORM_ROOT}/cmake/embed_scenarios.cmake
    COMMENT "Embedding ${dir}")
endfunction()
set(builtin_scenarios_cpp ${PROJECT_BINARY_DIR}/generated/builtin_scenarios.cpp)
set(builtin_studies_cpp ${PROJECT_BINARY_DIR}/generated/builtin_studies.cpp)
embed(${builtin_scenarios_cpp} ${FLEETFORM_ROOT}/scenarios)
embed(${builtin_studies_cpp} ${FLEETFORM_ROOT}/studies -DFUNCTION=embedded_studies
      -DNAMESPACE=fleetform::study)

# Coverage instrumentation without libFuzzer's main in the library; the targets link libFuzzer.
add_library(fleetform_fuzz_lib STATIC ${library_sources} ${builtin_scenarios_cpp}
                                      ${builtin_studies_cpp})
target_include_directories(fleetform_fuzz_lib PUBLIC ${FLEETFORM_ROOT}/include
                                              PRIVATE ${FLEETFORM_ROOT}/src)
target_compile_options(fleetform_fuzz_lib PRIVATE ${fuzz_flags} -fsanitize=fuzzer-no-link)
# A relative world.map of a built-in scenario is read from the source tree's scenarios/.
target_compile_definitions(fleetform_fuzz_lib
                           PRIVATE FLEETFORM_SCENARIO_DIR="${FLEETFORM_ROOT}/scenarios")
target_link_libraries(fleetform_fuzz_lib PUBLIC Eigen3::Eigen yaml-cpp
                                                nlohmann_json::nlohmann_json fmt::fmt PNG::PNG
                                                netpbm)

foreach(target fuzz_scenario fuzz_study fuzz_key_path)
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE ${FLEETFORM_ROOT}/src)
  target_compile_options(${target} PRIVATE ${fuzz_flags} -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE ${fuzz_sanitizers} -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE fleetform_fuzz_lib)
endforeach()
