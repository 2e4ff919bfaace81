# The Python module `flemc`: a package folder holding __init__.py and the extension _flemc, in
# the build tree at <build>/python/flemc (PYTHONPATH=<build>/python) and installed into
# PREFIX/${FLEMC_PYTHON_INSTALL_DIR}.
# The module is a shared object holding the static flemc libraries, so they are compiled
# position-independent; -fno-semantic-interposition keeps GCC inlining and optimising the calls
# between their own functions as it does without -fPIC (the programs' speed does not change).
foreach(library flemc_core flemc_planners flemc_optim flemc_app_setup)
  set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${library} PRIVATE -fno-semantic-interposition)
endforeach()

file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (the libraries it links are compiled without it) and no
# stripping.
pybind11_add_module(flemc_python NO_EXTRAS ${module_sources})
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/flemc)
set_target_properties(flemc_python PROPERTIES OUTPUT_NAME _flemc
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(flemc_python PRIVATE flemc_app_setup flemc::optim flemc::planners
  flemc::core flemc_warnings)
# The package's Python files next to the extension, copied again whenever one changes.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flemc/*.py)
set(copied_package_files)
foreach(source ${package_files})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${source} ${package_dir}/${name}
                     DEPENDS ${source} VERBATIM)
  list(APPEND copied_package_files ${package_dir}/${name})
endforeach()
add_custom_target(flemc_python_files ALL DEPENDS ${copied_package_files})
add_dependencies(flemc_python flemc_python_files)

# Debian's python3 reads PREFIX/lib/python3.X/dist-packages for PREFIX = /usr/local (the default
# prefix); for any other prefix, point PYTHONPATH at that folder.
set(FLEMC_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "Install folder of the Python package, relative to the prefix")
install(TARGETS flemc_python LIBRARY DESTINATION ${FLEMC_PYTHON_INSTALL_DIR}/flemc)
install(FILES ${package_files} DESTINATION ${FLEMC_PYTHON_INSTALL_DIR}/flemc)
