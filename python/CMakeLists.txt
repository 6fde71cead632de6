# The Python module `pathdeform` (pybind11), for Debian's /usr/bin/python3 with numpy.
# The package lands in ${CMAKE_CURRENT_BINARY_DIR} (build/python/pathdeform/), so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import pathdeform"
# works from the checkout. Missing pybind11 or numpy: a STATUS message, and no module.

set(PATHDEFORM_PYTHON /usr/bin/python3 CACHE FILEPATH
  "Python interpreter the module is built for (needs numpy)")
set(Python_EXECUTABLE ${PATHDEFORM_PYTHON})
find_package(Python 3.7 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python_Interpreter_FOUND OR NOT Python_Development.Module_FOUND OR NOT Python_NumPy_FOUND)
  message(STATUS "pathdeform: Python module skipped: ${PATHDEFORM_PYTHON} with its development "
    "files and numpy not found (apt-get install python3-dev python3-numpy)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pathdeform: Python module skipped: pybind11 not found (apt-get install pybind11-dev)")
  return()
endif()
message(STATUS "pathdeform: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), "
  "pybind11 ${pybind11_VERSION}")

set(PATHDEFORM_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR})
pybind11_add_module(_pathdeform MODULE NO_EXTRAS
  src/module.cpp
  src/core.cpp
  src/sim.cpp
  src/io.cpp)
target_link_libraries(_pathdeform PRIVATE pathdeform_app pathdeform_render)
target_compile_definitions(_pathdeform PRIVATE PATHDEFORM_VERSION="${PROJECT_VERSION}")
target_compile_options(_pathdeform PRIVATE ${PATHDEFORM_WARNINGS})
set_target_properties(_pathdeform PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PATHDEFORM_PYTHON_DIR}/pathdeform)
configure_file(pathdeform/__init__.py ${PATHDEFORM_PYTHON_DIR}/pathdeform/__init__.py COPYONLY)

if(PATHDEFORM_BUILD_TESTS)
  # The top level enables testing after it adds this directory.
  enable_testing()
  set(_env
    "PYTHONPATH=${PATHDEFORM_PYTHON_DIR}"
    "PYTHONDONTWRITEBYTECODE=1"
    "MPLBACKEND=Agg"
    "PATHDEFORM_CLI=$<TARGET_FILE:pathdeform_cli>"
    "PATHDEFORM_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  # One ctest test per pytest file, so that ctest -j spreads them.
  file(GLOB _tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/tests CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(_test IN LISTS _tests)
    get_filename_component(_name ${_test} NAME_WE)
    add_test(NAME python_${_name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
        --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest_${_name}
        ${CMAKE_CURRENT_SOURCE_DIR}/tests/${_test}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${_name} PROPERTIES ENVIRONMENT "${_env}")
  endforeach()

  # Each example, as the README runs it, writing into the build tree.
  foreach(_example deform_scan two_trailers reactive_corridor)
    add_test(NAME python_example_${_example}
      COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/python/${_example}.py
        --out ${CMAKE_CURRENT_BINARY_DIR}/examples/${_example}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_example_${_example} PROPERTIES ENVIRONMENT "${_env}")
  endforeach()
endif()
