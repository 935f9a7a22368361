# The Python module: the package `underact` (underact/__init__.py) around the compiled core
# `_underact` (pybind11 from Debian's pybind11-dev), built for /usr/bin/python3 unless
# -DPython_EXECUTABLE=... says otherwise (the python3 first on PATH may be an interpreter
# without Debian's numpy). After the build the package is importable with
# PYTHONPATH=<build>/python; `cmake --install` puts it in UNDERACT_PYTHON_INSTALL_DIR.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "the Python module needs python3-dev and pybind11-dev (apt-get install "
                      "python3-dev pybind11-dev python3-numpy), or -DUNDERACT_BUILD_PYTHON=OFF")
endif()

set(UNDERACT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(UNDERACT_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the package underact (relative to the prefix)")

pybind11_add_module(_underact MODULE NO_EXTRAS src/module.cpp src/bind_model.cpp src/bind_control.cpp
  src/calls.cpp)
target_link_libraries(_underact PRIVATE underact::underact)
target_compile_options(_underact PRIVATE ${UNDERACT_WARNINGS})
set_target_properties(_underact PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${UNDERACT_PYTHON_DIR}/underact)
configure_file(underact/__init__.py ${UNDERACT_PYTHON_DIR}/underact/__init__.py COPYONLY)

install(TARGETS _underact LIBRARY DESTINATION ${UNDERACT_PYTHON_INSTALL_DIR}/underact)
install(FILES underact/__init__.py DESTINATION ${UNDERACT_PYTHON_INSTALL_DIR}/underact)

if(UNDERACT_BUILD_TESTS AND TARGET underact_cli)
  # pytest (python3-pytest) on the built package; the CLI for the comparisons with it.
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES LABELS "python" TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${UNDERACT_PYTHON_DIR};UNDERACT_ROOT=${PROJECT_SOURCE_DIR};UNDERACT_CLI=$<TARGET_FILE:underact_cli>;UNDERACT_TEST_OUT=${PROJECT_BINARY_DIR}/python_test_out")
endif()
if(UNDERACT_BUILD_TESTS)
  # cmake --install puts the package where UNDERACT_PYTHON_INSTALL_DIR says, importable there.
  add_test(NAME install.python_module
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_check.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_BINARY_DIR}/python_install_work ${Python_EXECUTABLE} ${UNDERACT_PYTHON_INSTALL_DIR})
  set_tests_properties(install.python_module PROPERTIES LABELS "install" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "installed underact imported from .*/prefix/")
endif()
