# flemc_add_library(<name> ALIAS <ns::name> DEPS <targets...>)
# One library per top-level folder: public headers in include/, sources in src/. The warnings
# target is a build-only requirement, so the installed package does not carry it.
function(flemc_add_library name)
  cmake_parse_arguments(ARG "" "ALIAS" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(${name} ${sources})
  add_library(${ARG_ALIAS} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE $<BUILD_INTERFACE:flemc_warnings> ${ARG_PRIVATE_DEPS})
  # Part of the exported package flemc::<name> (cmake/flemcConfig.cmake.in).
  install(TARGETS ${name} EXPORT flemcTargets)
  target_compile_features(${name} PUBLIC cxx_std_20)
endfunction()
