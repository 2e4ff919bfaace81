cmake_minimum_required(VERSION 3.20)
project(flemc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Feedback-linearized quadrotor planning, EMC tuning and identification")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLEMC_WERROR "Treat compiler warnings as errors" OFF)
option(FLEMC_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(FLEMC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FLEMC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FLEMC_BUILD_PYTHON "Build the Python module `flemc` (python/) when pybind11 and numpy are found"
       ON)
# The libFuzzer programs need clang; with clang they are built unless turned off (every object
# then carries libFuzzer's coverage instrumentation). The g++ build never has them.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(flemc_fuzzers_default ON)
else()
  set(flemc_fuzzers_default OFF)
endif()
option(FLEMC_BUILD_FUZZERS "Build the libFuzzer programs of tests/fuzz (needs clang)"
       ${flemc_fuzzers_default})

# Warnings apply to flemc's own targets only (not to the packages it finds).
add_library(flemc_warnings INTERFACE)
target_compile_options(flemc_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${FLEMC_WERROR}>:-Werror>)
if(FLEMC_SANITIZE)
  # The sanitizer pass hunts memory errors and undefined behaviour, not speed: -O1 compiles this
  # code base about twice as fast as -O3, and -g1 (line tables only) still gives file:line.
  string(REPLACE "-O3" "-O1" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -g1)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen switches to its hand-made aligned allocator, while the uninstrumented
  # libceres.a linked into the same program allocates Eigen storage with plain malloc; a vector
  # allocated by one and freed by the other is then a heap error. glibc's and ASan's malloc both
  # return 16-byte aligned blocks, so every object can use plain malloc like Ceres does.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

if(FLEMC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLEMC_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback for libFuzzer in every object; the fuzz programs link the fuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/FlemcLibrary.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(NLopt REQUIRED)
# BLAS and LAPACK through libblas.so.3 and liblapack.so.3, whichever implementation the system's
# alternatives put there (scripts/dev setup installs OpenBLAS: 1.6x per ipopt iteration on
# 300-segment plans, docs/performance.md). Ceres's SuiteSparse module would otherwise find
# ATLAS first (a generic, untuned build on Debian), and Debian's Ceres also exports ATLAS's
# libf77blas.so and libatlas.so by path. Either one, a direct dependency of every program, supplies
# dgemm_ to MUMPS (ipopt's linear solver) ahead of the libblas.so.3 it asks for.
# libblas.so and liblapack.so provide every symbol Ceres uses.
set(BLA_VENDOR Generic)
find_package(Ceres 2.1 REQUIRED)
get_target_property(flemc_ceres_links Ceres::ceres INTERFACE_LINK_LIBRARIES)
if(flemc_ceres_links)
  list(FILTER flemc_ceres_links EXCLUDE REGEX "/lib(f77blas|atlas)\\.so$")
  set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${flemc_ceres_links}")
endif()
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# MPI (Open MPI from Debian: libopenmpi-dev, openmpi-bin) lets `mpirun -n R flemc tune|campaign`
# split the scenarios over R processes; on by default when found, and everything works without.
find_package(MPI COMPONENTS CXX QUIET)
option(FLEMC_WITH_MPI "Distribute tune and campaign over MPI ranks (needs an MPI library)"
       ${MPI_CXX_FOUND})
if(FLEMC_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "FLEMC_WITH_MPI=ON but no MPI was found (apt-get install libopenmpi-dev)")
endif()
message(STATUS "flemc: MPI ${FLEMC_WITH_MPI}")
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# Sets FLEMC_PYTHON_ENABLED when the Python module can be built (python/).
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/FlemcPython.cmake)

add_subdirectory(lib)
add_subdirectory(planners)
add_subdirectory(optim)
add_subdirectory(apps)
if(FLEMC_PYTHON_ENABLED)
  add_subdirectory(python)
endif()

# Installation: headers, libraries, the flemc program, presets and configs, and the CMake package
# (find_package(flemc) -> flemc::core, flemc::planners, flemc::optim). tests/consumer uses it.
include(CMakePackageConfigHelpers)
install(DIRECTORY lib/include/ planners/include/ optim/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS flemc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY data/vehicles data/configs DESTINATION ${CMAKE_INSTALL_DATADIR}/flemc/data)
set(flemc_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/flemc)
install(EXPORT flemcTargets NAMESPACE flemc:: DESTINATION ${flemc_package_dir})
configure_package_config_file(cmake/flemcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flemcConfig.cmake INSTALL_DESTINATION ${flemc_package_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flemcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flemcConfig.cmake
        ${CMAKE_CURRENT_BINARY_DIR}/flemcConfigVersion.cmake DESTINATION ${flemc_package_dir})

if(FLEMC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(FLEMC_BUILD_TESTS OR FLEMC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(FLEMC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
