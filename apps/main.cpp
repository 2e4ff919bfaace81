// flemc command-line entry point: one sub-command per file in apps/ (see flemc_app.cpp).
// Started by mpirun, the process joins its MPI job first (flemc/tune/process_group.hpp).
#include <iostream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "commands.hpp"
#include "flemc/tune/process_group.hpp"

int main(int argc, char** argv) {
  try {
    flemc::ProcessGroupSession ranks(argc, argv);
    std::string error;
    const int code = flemc::cli::run(*flemc::cli::makeFlemcApp(), argc, argv, &error);
    return ranks.finish(code, error);
  } catch (const std::runtime_error& e) {  // started by mpirun, but built without MPI
    std::cerr << "flemc: " << e.what() << "\n";
    return flemc::cli::kExitUsageError;
  }
}
