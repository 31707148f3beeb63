find_package(benchmark REQUIRED)
# Each benchmarks/bench_<area>.cpp becomes its own executable fleetform_bench_<area>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(fleetform_${name} ${src})
  target_link_libraries(fleetform_${name} PRIVATE fleetform benchmark::benchmark_main fleetform_warnings)
  target_compile_definitions(fleetform_${name} PRIVATE FLEETFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The study benchmark draws the study's figures too.
if(TARGET fleetform_bench_study)
  target_link_libraries(fleetform_bench_study PRIVATE fleetform_plot)
endif()
# The video benchmark draws with fleetform::plot and reuses the plot tests' synthetic run folders.
if(TARGET fleetform_bench_video)
  target_link_libraries(fleetform_bench_video PRIVATE fleetform_plot)
  target_include_directories(fleetform_bench_video PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endif()
