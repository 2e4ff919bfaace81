flemc_add_library(flemc_optim ALIAS flemc::optim
  DEPS flemc::planners
  PRIVATE_DEPS NLopt::nlopt Ceres::ceres)
set_target_properties(flemc_optim PROPERTIES EXPORT_NAME optim OUTPUT_NAME flemc_optim)
# Only the process group (tune/process_group.cpp) calls MPI; the rest of flemc does not know it.
if(FLEMC_WITH_MPI)
  target_link_libraries(flemc_optim PRIVATE MPI::MPI_CXX)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/tune/process_group.cpp
                              PROPERTIES COMPILE_DEFINITIONS FLEMC_WITH_MPI=1)
  # Ipopt's MUMPS (libdmumps_seq) exports stub MPI_Comm_rank and MPI_Finalize (its sequential
  # "libmpiseq"): in a program that lists it before libmpi, the dynamic linker binds those names
  # to the stubs and every rank believes it is rank 0. Open MPI therefore goes first in the link
  # line of everything that links flemc::optim.
  get_target_property(optim_interface flemc_optim INTERFACE_LINK_LIBRARIES)
  list(REMOVE_ITEM optim_interface "$<LINK_ONLY:MPI::MPI_CXX>")
  set_property(TARGET flemc_optim PROPERTY INTERFACE_LINK_LIBRARIES
               "$<LINK_ONLY:MPI::MPI_CXX>" ${optim_interface})
endif()
