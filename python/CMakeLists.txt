# The Python module `granforce`: pybind11 bindings to the C++ library (python/bindings.cc, the
# compiled part `granforce._core`) under a thin pure-Python layer (python/granforce/__init__.py:
# keyword defaults, pandas, per-R columns as numpy). The build assembles the package in
# BUILD/python/granforce/, so `PYTHONPATH=BUILD/python python3 -c 'import granforce'` works;
# `cmake --install` puts it in the interpreter's site-packages under CMAKE_INSTALL_PREFIX.
#
# Debian's python3 (/usr/bin/python3) is preferred over any other interpreter on PATH (pyenv):
# pybind11-dev and python3-numpy are installed for it.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# The static libraries go into a shared object: position-independent code.
set_target_properties(granforce_core granforce_models granforce_dem granforce_fit PROPERTIES
  POSITION_INDEPENDENT_CODE ON)

set(GRANFORCE_PY_DIR ${CMAKE_BINARY_DIR}/python/granforce)
# NO_EXTRAS: no link-time optimisation (a minute of linking on a shared machine for nothing measurable).
pybind11_add_module(granforce_python MODULE NO_EXTRAS ${CMAKE_CURRENT_SOURCE_DIR}/bindings.cc)
target_link_libraries(granforce_python PRIVATE granforce_fit granforce_models granforce_dem granforce_core)
set_target_properties(granforce_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${GRANFORCE_PY_DIR})

# The pure-Python files, copied beside _core at build time (edits reach BUILD/python on the next build).
set(GRANFORCE_PY_SOURCES __init__.py)
set(GRANFORCE_PY_COPIES "")
foreach(f ${GRANFORCE_PY_SOURCES})
  add_custom_command(OUTPUT ${GRANFORCE_PY_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/granforce/${f} ${GRANFORCE_PY_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/granforce/${f})
  list(APPEND GRANFORCE_PY_COPIES ${GRANFORCE_PY_DIR}/${f})
endforeach()
add_custom_target(granforce_python_files ALL DEPENDS ${GRANFORCE_PY_COPIES})
add_dependencies(granforce_python granforce_python_files)

# site-packages of that interpreter, relative to the install prefix (so `cmake --install --prefix P`
# works): Debian's python3 (scheme posix_local) reads local installs from
# PREFIX/lib/python3.X/dist-packages, elsewhere the interpreter's platlib under PREFIX.
if(NOT GRANFORCE_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
    "import os, sysconfig; print('lib/python' + sysconfig.get_python_version() + '/dist-packages' if 'posix_local' in sysconfig.get_scheme_names() else os.path.relpath(sysconfig.get_path('platlib', vars={'platbase': '/P', 'base': '/P'}), '/P'))"
    OUTPUT_VARIABLE GRANFORCE_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
set(GRANFORCE_PYTHON_INSTALL_DIR ${GRANFORCE_PYTHON_INSTALL_DIR} CACHE STRING
  "where cmake --install puts the granforce package (relative: under CMAKE_INSTALL_PREFIX)")
install(TARGETS granforce_python LIBRARY DESTINATION ${GRANFORCE_PYTHON_INSTALL_DIR}/granforce)
install(FILES ${GRANFORCE_PY_COPIES} DESTINATION ${GRANFORCE_PYTHON_INSTALL_DIR}/granforce)

# The pytest suite, run by ctest (so by scripts/test.sh and .ci/run); it compares with the program.
# No bytecode: the source tree stays clean.
add_test(NAME python_pytest
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
# The example, small and without the figure, so it keeps working.
add_test(NAME python_example
  COMMAND ${Python3_EXECUTABLE} ${GRANFORCE_ROOT}/examples/packing_walls.py --particles 300 --out "")
set_tests_properties(python_example PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python")
set_tests_properties(python_pytest PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRANFORCE_BIN=${CMAKE_BINARY_DIR}/bin/granforce;GRANFORCE_TEST_DATA=${GRANFORCE_ROOT}/tests/data")
