# Fuzz targets (README: "Fuzzing"). Each target's entry point is built twice:
#   flemc_fuzz_<target>_corpus  with every test build (g++ too): runs each file of
#                               corpus/<target>/ once, as the CTest Fuzz.<target>.Corpus;
#   flemc_fuzz_<target>         with FLEMC_BUILD_FUZZERS=ON (clang): the libFuzzer program.
set(flemc_fuzz_source_dir ${CMAKE_CURRENT_SOURCE_DIR})

function(flemc_fuzz_target name)
  set(source ${flemc_fuzz_source_dir}/${name}_fuzz.cpp)
  set(libs flemc::core)
  if(name STREQUAL "column_map")
    list(APPEND libs flemc::optim)
  endif()
  set(extra_inputs ${ARGN})
  if(FLEMC_BUILD_TESTS)
    set(driver flemc_fuzz_${name}_corpus)
    add_executable(${driver} ${source} ${flemc_fuzz_source_dir}/corpus_driver.cpp)
    target_link_libraries(${driver} PRIVATE ${libs} flemc_warnings)
    target_include_directories(${driver} PRIVATE ${flemc_fuzz_source_dir})
    target_compile_definitions(${driver} PRIVATE FLEMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # Every input within 10 s and 2 GB (the bounds flemc promises for hostile input).
    add_test(NAME Fuzz.${name}.Corpus
             COMMAND ${driver} ${flemc_fuzz_source_dir}/corpus/${name} ${extra_inputs}
                     --max-seconds 10 --max-memory-mb 2048)
  endif()
  if(FLEMC_BUILD_FUZZERS)
    set(fuzzer flemc_fuzz_${name})
    add_executable(${fuzzer} ${source})
    target_link_libraries(${fuzzer} PRIVATE ${libs} flemc_warnings)
    target_include_directories(${fuzzer} PRIVATE ${flemc_fuzz_source_dir})
    target_compile_definitions(${fuzzer} PRIVATE FLEMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

flemc_fuzz_target(ulog ${PROJECT_SOURCE_DIR}/data/logs/cubeorange-mc-hop.ulg)
flemc_fuzz_target(config)
flemc_fuzz_target(csv ${PROJECT_SOURCE_DIR}/data/logs/crazyflie-motor_E8_log00.csv)
flemc_fuzz_target(column_map)
