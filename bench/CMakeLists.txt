# One benchmark program per file: bench/<name>.cpp -> flemc_bench_<name>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(flemc_bench_${name} ${source})
  target_link_libraries(flemc_bench_${name} PRIVATE flemc::optim flemc::planners flemc::core
    benchmark::benchmark flemc_warnings)
endforeach()
# The MPI collectives of one evaluation, alone (experiments/mpi_scaling runs it under mpirun;
# not a Google Benchmark, so not named flemc_bench_*).
if(FLEMC_WITH_MPI)
  add_executable(flemc_mpi_collectives ${CMAKE_CURRENT_SOURCE_DIR}/mpi/collectives.cpp)
  target_link_libraries(flemc_mpi_collectives PRIVATE flemc::optim flemc_warnings)
endif()
