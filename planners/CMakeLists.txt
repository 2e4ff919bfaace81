flemc_add_library(flemc_planners ALIAS flemc::planners
  DEPS flemc::core
  PRIVATE_DEPS NLopt::nlopt PkgConfig::IPOPT)
set_target_properties(flemc_planners PROPERTIES EXPORT_NAME planners OUTPUT_NAME flemc_planners)
