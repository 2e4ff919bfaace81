flemc_add_library(flemc_core ALIAS flemc::core
  DEPS Eigen3::Eigen yaml-cpp Threads::Threads)
set_target_properties(flemc_core PROPERTIES EXPORT_NAME core OUTPUT_NAME flemc_core)
