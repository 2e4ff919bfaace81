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
flemc_add_test_suite(apps flemc::core flemc_figures)
# The CLI tests run the flemc executable.
if(TARGET flemc_apps_tests)
  add_dependencies(flemc_apps_tests flemc)
endif()
# The dependency direction of the folders (README, Layout).
add_test(NAME Layout.IncludeDirection
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/include_direction.cmake)
