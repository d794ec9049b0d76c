# The motiondb Python module (pybind11, numpy arrays in and out), on the
# public C++ API only. Built when MOTIONDB_PYTHON is ON, or AUTO (the
# default) and pybind11 and Python's headers are found; tested by pytest
# under ctest (test `python`).
#
# The interpreter is Debian's /usr/bin/python3 unless -DPython_EXECUTABLE
# says otherwise: the numpy and pytest packages (python3-numpy,
# python3-pytest) are installed for it, and a PATH with pyenv shims first
# would otherwise give CMake an interpreter without them.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the motiondb module is built for")
endif()
if(MOTIONDB_PYTHON STREQUAL "ON")
  set(_required REQUIRED)
endif()
find_package(Python 3.8 ${_required} QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 CONFIG ${_required} QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "motiondb: the Python module is not built (install pybind11-dev and python3-dev)")
  return()
endif()

# NO_EXTRAS: no LTO (its serial-compilation warning) and no stripping.
pybind11_add_module(motiondb_python MODULE NO_EXTRAS
  module.cc errors.cc motion_binding.cc database_binding.cc)
set_target_properties(motiondb_python PROPERTIES
  OUTPUT_NAME motiondb
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(motiondb_python PRIVATE ${PROJECT_SOURCE_DIR})  # python/*.h
target_link_libraries(motiondb_python PRIVATE motiondb::motiondb)

if(MOTIONDB_TESTS)
  add_test(NAME python
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:motiondb_python>;MOTIONDB_CLI=$<TARGET_FILE:motiondb>")
  # A 1.5 s stretch of a multi-action take as the example, on 700 synthetic
  # captures (tests/eval/containment_test.py): a measurement of quality
  # through the module, ~1 min for the index build (this tree is never a
  # sanitizer one).
  add_test(NAME containment_test
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/eval/containment_test.py $<TARGET_FILE:motiondb>
            ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:motiondb_python>)
endif()
