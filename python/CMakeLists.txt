# The Python package `fleetform`: the extension module fleetform._fleetform (pybind11) and the
# pure-Python files of python/fleetform/, assembled into <build>/python/fleetform/ so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import fleetform"
# works after a plain build. setup.py (pip install .) builds the target fleetform_python.
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(FATAL_ERROR "FLEETFORM_BUILD_PYTHON needs pybind11 (pybind11-dev) and Python 3 with "
                      "its headers and NumPy (python3-dev, python3-numpy)")
endif()

set(fleetform_python_dir ${PROJECT_BINARY_DIR}/python/fleetform)

file(GLOB fleetform_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(fleetform_python MODULE ${fleetform_python_sources})
set_target_properties(fleetform_python PROPERTIES
  OUTPUT_NAME _fleetform
  LIBRARY_OUTPUT_DIRECTORY ${fleetform_python_dir}
  # Multi-config generators: the same folder for every configuration.
  LIBRARY_OUTPUT_DIRECTORY_DEBUG ${fleetform_python_dir}
  LIBRARY_OUTPUT_DIRECTORY_RELEASE ${fleetform_python_dir}
  LIBRARY_OUTPUT_DIRECTORY_RELWITHDEBINFO ${fleetform_python_dir}
  LIBRARY_OUTPUT_DIRECTORY_MINSIZEREL ${fleetform_python_dir})
target_compile_definitions(fleetform_python PRIVATE FLEETFORM_VERSION="${PROJECT_VERSION}")
target_link_libraries(fleetform_python PRIVATE fleetform::fleetform yaml-cpp fleetform_warnings)
if(TARGET fleetform_ros2)  # Simulation.attach_ros2 (docs/ros2.md)
  target_link_libraries(fleetform_python PRIVATE fleetform_ros2)
  target_compile_definitions(fleetform_python PRIVATE FLEETFORM_WITH_ROS2=1)
endif()

# The pure-Python part (and the stubs), copied next to the module at build time.
file(GLOB fleetform_python_files CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/fleetform/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/fleetform/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/fleetform/py.typed)
set(fleetform_python_copies)
foreach(file IN LISTS fleetform_python_files)
  get_filename_component(name ${file} NAME)
  add_custom_command(
    OUTPUT ${fleetform_python_dir}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${fleetform_python_dir}/${name}
    DEPENDS ${file}
    COMMENT "Python package: ${name}"
    VERBATIM)
  list(APPEND fleetform_python_copies ${fleetform_python_dir}/${name})
endforeach()
add_custom_target(fleetform_python_files ALL DEPENDS ${fleetform_python_copies})
add_dependencies(fleetform_python fleetform_python_files)
