include(GoogleTest)
# One test program per source folder (tests/<folder>/ mirrors lib/, planners/, optim/, apps/);
# each file there is a suite. tests/support/ holds helpers shared by several folders.
function(flemc_add_test_suite folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target flemc_${folder}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest_main flemc_warnings)
  target_compile_definitions(${target} PRIVATE
    FLEMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLEMC_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    FLEMC_BINARY="$<TARGET_FILE:flemc>")
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endfunction()
foreach(folder model schema config control sim logs)
  flemc_add_test_suite(${folder} flemc::core)
endforeach()
flemc_add_test_suite(planners flemc::planners NLopt::nlopt PkgConfig::IPOPT)
flemc_add_test_suite(tune flemc::optim NLopt::nlopt)
flemc_add_test_suite(identify flemc::optim Ceres::ceres)
flemc_add_test_suite(campaign flemc::optim)
flemc_add_test_suite(apps flemc::core flemc_figures)
# The CLI tests run the flemc executable.
if(TARGET flemc_apps_tests)
  add_dependencies(flemc_apps_tests flemc)
endif()
# The dependency direction of the folders (README, Layout).
add_test(NAME Layout.IncludeDirection
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/include_direction.cmake)
# The Python module's tests (tests/python, pytest) and example, with Debian's python3: one CTest
# per test file.
if(TARGET flemc_python)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                  RESULT_VARIABLE flemc_pytest_status OUTPUT_QUIET ERROR_QUIET)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import matplotlib"
                  RESULT_VARIABLE flemc_matplotlib_status OUTPUT_QUIET ERROR_QUIET)
  set(python_environment PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
      FLEMC_BINARY=$<TARGET_FILE:flemc> MPLBACKEND=Agg)
  if(flemc_pytest_status EQUAL 0)
    file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
    foreach(test_file ${python_tests})
      get_filename_component(name ${test_file} NAME_WE)
      add_test(NAME Python.${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
      set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${python_environment}")
    endforeach()
  else()
    message(STATUS "flemc: Python tests off: ${Python3_EXECUTABLE} has no pytest "
                   "(python3-pytest)")
  endif()
  if(flemc_matplotlib_status EQUAL 0)
    add_test(NAME Python.example
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/fl_emc_vs_se3.py
                     -o ${CMAKE_CURRENT_BINARY_DIR}/python-example)
    set_tests_properties(Python.example PROPERTIES ENVIRONMENT "${python_environment}")
  endif()
endif()
# The process group (flemc/tune/process_group.hpp) alone, and with FLEMC_WITH_MPI under
# `mpirun -n 2` and `-n 3` on this machine (tests/mpi/mpirun.sh: shared memory only, ranks may
# outnumber cores), with tune and campaign compared bit for bit against one process.
add_executable(flemc_mpi_tests mpi/process_group_test.cpp)
target_link_libraries(flemc_mpi_tests PRIVATE flemc::optim GTest::gtest flemc_warnings)
add_test(NAME Mpi.ProcessGroup.alone COMMAND flemc_mpi_tests)
if(FLEMC_WITH_MPI)
  set(mpi_dir ${CMAKE_CURRENT_SOURCE_DIR}/mpi)
  set(mpi_work ${CMAKE_CURRENT_BINARY_DIR}/mpi)
  foreach(ranks 2 3)
    add_test(NAME Mpi.ProcessGroup.ranks${ranks}
             COMMAND ${mpi_dir}/mpirun.sh ${ranks} $<TARGET_FILE:flemc_mpi_tests>)
    set_tests_properties(Mpi.ProcessGroup.ranks${ranks} PROPERTIES PROCESSORS ${ranks} TIMEOUT 120)
    if(FLEMC_SANITIZE)
      # Open MPI keeps what MPI_Init allocates until exit: LeakSanitizer is told about those
      # allocations, and only those (tests/mpi/lsan.supp says why each setting is needed).
      set_tests_properties(Mpi.ProcessGroup.ranks${ranks} PROPERTIES ENVIRONMENT
        "LSAN_OPTIONS=suppressions=${mpi_dir}/lsan.supp:fast_unwind_on_malloc=0;OMPI_MCA_mca_base_component_disable_dlclose=1")
    endif()
  endforeach()
  # The flemc runs under mpirun are left out of the sanitizer build: the slow unwinder the
  # suppressions need (above) records every allocation's stack by DWARF, which makes the tune
  # and campaign runs minutes long and the kill-in-the-middle test's timing meaningless. flemc's
  # own code is checked by the sanitizers in the serial suite, and the only MPI code, the
  # process group, by Mpi.ProcessGroup.* above.
  if(NOT FLEMC_SANITIZE)
    foreach(ranks 2 3)
      add_test(NAME Mpi.Tune.ranks${ranks}
               COMMAND ${mpi_dir}/compare.sh $<TARGET_FILE:flemc> ${ranks} ${mpi_work}/tune${ranks}
                       "gains.yaml history.csv summary.yaml" -- tune ${mpi_dir}/tune.yaml -o OUT)
      add_test(NAME Mpi.Campaign.ranks${ranks}
               COMMAND ${mpi_dir}/compare.sh $<TARGET_FILE:flemc> ${ranks}
                       ${mpi_work}/campaign${ranks} "runs.csv summary.yaml" --
                       campaign ${mpi_dir}/campaign.yaml -o OUT)
      set_tests_properties(Mpi.Tune.ranks${ranks} Mpi.Campaign.ranks${ranks} PROPERTIES
                           PROCESSORS ${ranks} TIMEOUT 120)
    endforeach()
    add_test(NAME Mpi.StopAndResume
             COMMAND ${mpi_dir}/stop_and_resume.sh $<TARGET_FILE:flemc> ${mpi_work}/stop)
    set_tests_properties(Mpi.StopAndResume PROPERTIES PROCESSORS 3 TIMEOUT 300)
  endif()
endif()
