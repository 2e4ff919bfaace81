// The cost of the collectives of one candidate evaluation, without any scenario: an all-gather
// of `results` doubles (one cost per scenario) and the broadcast of the stop decision, repeated
// after a barrier so every rank enters together. Run under mpirun (experiments/mpi_scaling):
//   mpirun -n R flemc_mpi_collectives [RESULTS=1024] [REPEATS=2000]
// Prints, on rank 0, the mean and the median time per evaluation's collectives [us].
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "flemc/tune/process_group.hpp"

int main(int argc, char** argv) {
  flemc::ProcessGroupSession session(argc, argv);
  flemc::ProcessGroup& group = flemc::ProcessGroup::world();
  const std::size_t results = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 1024;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 2000;
  std::vector<double> elapsed_us;
  elapsed_us.reserve(static_cast<std::size_t>(repeats));
  // The broadcast doubles as a barrier before each timed pair.
  for (int i = 0; i < repeats; ++i) {
    group.broadcastCode(0);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<double> costs = group.computeIndexed<double>(
        results, [](flemc::IndexRange mine, std::span<double> out) {
          for (std::size_t k = 0; k < out.size(); ++k) out[k] = static_cast<double>(mine.begin + k);
        });
    group.broadcastCode(costs.empty() ? 0 : 1);
    elapsed_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
  }
  if (group.isRoot() && repeats > 0) {
    double sum = 0.0;
    for (double t : elapsed_us) sum += t;
    std::sort(elapsed_us.begin(), elapsed_us.end());
    std::printf("ranks %d, %zu results (%zu bytes): collectives per evaluation mean %.2f us, "
                "median %.2f us\n",
                group.size(), results, results * sizeof(double), sum / repeats,
                elapsed_us[elapsed_us.size() / 2]);
  }
  return session.finish(0, "");
}
