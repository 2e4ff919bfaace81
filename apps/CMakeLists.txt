# Figures (apps/figures/): a library of their own so the app tests can check their data.
file(GLOB figure_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/figures/*.cpp)
add_library(flemc_figures STATIC ${figure_sources})
target_include_directories(flemc_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flemc_figures PUBLIC flemc::core CLI11::CLI11 PRIVATE flemc_warnings)

# What the commands build from a config (the reference, the controllers, the flights, the tuning
# sessions): a library of its own so that the Python module (python/) runs the same code.
set(setup_sources ${CMAKE_CURRENT_SOURCE_DIR}/simulation_setup.cpp
                  ${CMAKE_CURRENT_SOURCE_DIR}/tune_setup.cpp)
add_library(flemc_app_setup STATIC ${setup_sources})
target_include_directories(flemc_app_setup PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flemc_app_setup PUBLIC flemc::optim flemc::planners flemc::core CLI11::CLI11
  PRIVATE flemc_warnings)

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM app_sources ${setup_sources})
add_executable(flemc ${app_sources})
target_link_libraries(flemc PRIVATE flemc_app_setup flemc_figures flemc::optim flemc::planners
  flemc::core CLI11::CLI11 flemc_warnings)
target_compile_definitions(flemc PRIVATE FLEMC_VERSION="${PROJECT_VERSION}"
  FLEMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FLEMC_INSTALLED_SHARE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/flemc")
