flemc_add_library(flemc_core ALIAS flemc::core
  DEPS Eigen3::Eigen yaml-cpp Threads::Threads)
set_target_properties(flemc_core PROPERTIES EXPORT_NAME core OUTPUT_NAME flemc_core)
# Presets (data/vehicles/*.yaml) are found here when FLEMC_DATA_DIR does not name a folder.
target_compile_definitions(flemc_core PRIVATE FLEMC_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
