// flemc command-line entry point: one sub-command per file in apps/ (see flemc_app.cpp).
#include "cli.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  return flemc::cli::run(*flemc::cli::makeFlemcApp(), argc, argv);
}
