# The Python module (python/) is built for Debian's interpreter, where scripts/dev installs
# pybind11, numpy, pytest and matplotlib (a pyenv or virtualenv python3 first on PATH has none
# of them). Sets FLEMC_PYTHON_ENABLED when the interpreter, its headers, pybind11 and numpy are
# all there; otherwise the build goes on without the module and says why.
set(FLEMC_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "Python interpreter the module is built for and tested with")
set(FLEMC_PYTHON_ENABLED OFF)
if(FLEMC_BUILD_PYTHON AND FLEMC_SANITIZE)
  # An extension built with -fsanitize=address cannot be loaded into an uninstrumented python3.
  message(STATUS "flemc: Python module off in the sanitizer build")
elseif(FLEMC_BUILD_PYTHON)
  set(Python3_EXECUTABLE ${FLEMC_PYTHON_EXECUTABLE})
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                    RESULT_VARIABLE flemc_numpy_status OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND AND flemc_numpy_status EQUAL 0)
    set(FLEMC_PYTHON_ENABLED ON)
    message(STATUS "flemc: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
                   "pybind11 ${pybind11_VERSION}")
  else()
    message(STATUS "flemc: Python module off: ${FLEMC_PYTHON_EXECUTABLE} needs python3-dev, "
                   "pybind11-dev and python3-numpy (scripts/dev setup installs them)")
  endif()
endif()
