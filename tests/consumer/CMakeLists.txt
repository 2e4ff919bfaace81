# A project outside flemc's build that uses the installed package: the README's "use as a
# library" example. CI (.ci/run) installs flemc, then configures, builds and runs this.
cmake_minimum_required(VERSION 3.20)
project(flemc_consumer LANGUAGES CXX)

find_package(flemc 0.1 REQUIRED)

add_executable(plan_square plan_square.cpp)
target_link_libraries(plan_square PRIVATE flemc::planners)
