flemc_add_library(flemc_optim ALIAS flemc::optim
  DEPS flemc::planners
  PRIVATE_DEPS NLopt::nlopt Ceres::ceres)
set_target_properties(flemc_optim PROPERTIES EXPORT_NAME optim OUTPUT_NAME flemc_optim)
