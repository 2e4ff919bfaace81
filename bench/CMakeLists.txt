# One benchmark program per file: bench/<name>.cpp -> flemc_bench_<name>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(flemc_bench_${name} ${source})
  target_link_libraries(flemc_bench_${name} PRIVATE flemc::optim flemc::planners flemc::core
    benchmark::benchmark flemc_warnings)
endforeach()
