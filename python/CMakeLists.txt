# The Python module `ratslam` (pybind11): target ratslam_python, built into
# ${PROJECT_BINARY_DIR}/python; its pytest suite (python/tests) is the CTest test python_tests.
#
# Debian's python3-numpy, python3-pytest and pybind11-dev are for Debian's own interpreter, so
# /usr/bin/python3 is the default even where another python3 (pyenv, a venv) comes first on PATH;
# pass -DPython3_EXECUTABLE=... to build for another interpreter.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the ratslam module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)  # pybind11 uses the Python3 found above
find_package(pybind11 CONFIG REQUIRED)

file(GLOB RATSLAM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(ratslam_python MODULE ${RATSLAM_PYTHON_SOURCES})
target_link_libraries(ratslam_python PRIVATE ratslam_host)
target_compile_definitions(ratslam_python PRIVATE RATSLAM_VERSION="${PROJECT_VERSION}")
set_target_properties(ratslam_python PROPERTIES
    OUTPUT_NAME ratslam
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

if(RATSLAM_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 600 LABELS python)
endif()
