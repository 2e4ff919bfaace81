flemc_add_library(flemc_core ALIAS flemc::core
  DEPS Eigen3::Eigen yaml-cpp Threads::Threads)
set_target_properties(flemc_core PROPERTIES EXPORT_NAME core OUTPUT_NAME flemc_core)
# Presets (data/vehicles/*.yaml) are found in the source tree's data/ when FLEMC_DATA_DIR does
# not name a folder, then in <prefix>/share/flemc/data (installed by the top level). Only the
# file that needs the paths gets them, so the other objects do not depend on the checkout path.
set_property(SOURCE src/schema/reader.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  FLEMC_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  FLEMC_INSTALLED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/flemc/data")
