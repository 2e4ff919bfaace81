#include "flemc/tune/process_group.hpp"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <thread>

#if FLEMC_WITH_MPI
#include <mpi.h>
#endif

namespace flemc {

namespace {

using Clock = std::chrono::steady_clock;

[[maybe_unused]] double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The rank count an MPI launcher announced, 0 when none did.
[[maybe_unused]] int announcedSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* value = std::getenv(name)) return std::atoi(value);
  }
  return 0;
}

/// FLEMC_MPI_TIMING set (to anything but "0"): every rank reports its timing at the end.
[[maybe_unused]] bool timingRequested() {
  const char* value = std::getenv("FLEMC_MPI_TIMING");
  return value != nullptr && *value != '\0' && std::string(value) != "0";
}

#if FLEMC_WITH_MPI
/// A second communicator for the end-of-run agreement, so that it can never be matched with a
/// data collective that a rank is still blocked in.
MPI_Comm g_control = MPI_COMM_NULL;

/// MPI counts are int: a larger block is refused rather than truncated.
int mpiCount(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI: a transfer of " + std::to_string(bytes) +
                             " bytes exceeds MPI's int count");
  return static_cast<int>(bytes);
}
#endif

}  // namespace

ProcessGroup& ProcessGroup::world() {
  static ProcessGroup group;
  return group;
}

ProcessGroup& ProcessGroup::serial() {
  static ProcessGroup group;  // never joined: rank 0 of 1
  return group;
}

IndexRange ProcessGroup::share(std::size_t n, int rank, int size) {
  const auto r = static_cast<std::size_t>(rank);
  const auto s = static_cast<std::size_t>(size);
  const std::size_t base = n / s;
  const std::size_t extra = n % s;  // the first `extra` ranks take one more
  IndexRange range;
  range.begin = r * base + std::min(r, extra);
  range.end = range.begin + base + (r < extra ? 1 : 0);
  return range;
}

int ProcessGroup::broadcastCode(int code) {
  if (!distributed()) return code;
  broadcastBytes(&code, sizeof code);
  return code;
}

void ProcessGroup::broadcast(std::string& text) {
  if (!distributed()) return;
  std::vector<char> bytes(text.begin(), text.end());
  broadcast(bytes);
  text.assign(bytes.begin(), bytes.end());
}

#if FLEMC_WITH_MPI

void ProcessGroup::allGatherBlocks(void* all, std::size_t n, std::size_t element_bytes) {
  const auto start = Clock::now();
  std::vector<int> counts(static_cast<std::size_t>(size_));
  std::vector<int> offsets(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    const IndexRange block = share(n, r, size_);
    counts[static_cast<std::size_t>(r)] = mpiCount(block.size() * element_bytes);
    offsets[static_cast<std::size_t>(r)] = mpiCount(block.begin * element_bytes);
  }
  // In place: this rank's block already sits at its offset in `all`.
  MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, all, counts.data(), offsets.data(), MPI_BYTE,
                 MPI_COMM_WORLD);
  timing_.gather_s += secondsSince(start);
}

void ProcessGroup::broadcastBytes(void* data, std::size_t bytes) {
  const auto start = Clock::now();
  MPI_Bcast(data, mpiCount(bytes), MPI_BYTE, 0, MPI_COMM_WORLD);
  ++timing_.broadcasts;
  timing_.broadcast_s += secondsSince(start);
}

#else

// Without MPI a group is never distributed, so these are never reached.
void ProcessGroup::allGatherBlocks(void*, std::size_t, std::size_t) {}
void ProcessGroup::broadcastBytes(void*, std::size_t) {}

#endif

bool ProcessGroupSession::launchedByMpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

ProcessGroupSession::ProcessGroupSession([[maybe_unused]] int& argc,
                                         [[maybe_unused]] char**& argv) {
  if (!launchedByMpirun()) return;
#if FLEMC_WITH_MPI
  // Only the main thread calls MPI (the thread pools inside a rank never do).
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  joined_ = true;
  MPI_Comm_dup(MPI_COMM_WORLD, &g_control);
  ProcessGroup& group = ProcessGroup::world();
  MPI_Comm_rank(MPI_COMM_WORLD, &group.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &group.size_);
  // A stub MPI_Comm_rank bound in place of Open MPI's (see optim/CMakeLists.txt) would make
  // every rank rank 0: all would write the output folder and the results would be wrong.
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    const char* value = std::getenv(name);
    if (value == nullptr || std::atoi(value) == group.rank_) continue;
    std::fprintf(stderr,
                 "flemc: MPI_Comm_rank says rank %d but the launcher set %s=%s: the program "
                 "binds MPI functions to another library's stubs (link libmpi first)\n",
                 group.rank_, name, value);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
#else
  if (announcedSize() > 1)
    throw std::runtime_error(
        "this flemc was built without MPI (FLEMC_WITH_MPI=OFF) but started by mpirun with " +
        std::to_string(announcedSize()) +
        " ranks: every rank would run the whole job alone; run it without mpirun, or rebuild "
        "with libopenmpi-dev installed");
#endif
}

ProcessGroupSession::~ProcessGroupSession() {
#if FLEMC_WITH_MPI
  // An exception that escaped main's command: leave MPI so that the job ends.
  if (joined_ && !finished_) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
}

int ProcessGroupSession::finish(int exit_code, [[maybe_unused]] const std::string& error) {
  finished_ = true;
  if (!joined_) return exit_code;
#if FLEMC_WITH_MPI
  const ProcessGroup& group = ProcessGroup::world();
  if (timingRequested()) {
    const ProcessGroupTiming& t = group.timing();
    std::fprintf(stderr,
                 "flemc: rank %d of %d: %zu computations of %zu results, compute %.6f s, "
                 "all-gather %.6f s, %zu broadcasts %.6f s\n",
                 group.rank(), group.size(), t.computations, t.indices, t.compute_s, t.gather_s,
                 t.broadcasts, t.broadcast_s);
  }
  // {this rank's code, rank 0's code}, reduced by MAX: the job's code and rank 0's.
  int mine[2] = {exit_code, group.isRoot() ? exit_code : 0};
  int all[2] = {0, 0};
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Iallreduce(mine, all, 2, MPI_INT, MPI_MAX, g_control, &request);
  const auto start = Clock::now();
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done != 0) break;
    // A rank that succeeded waits as long as it takes: only a failed rank gives up.
    if (exit_code != 0 && secondsSince(start) > ProcessGroupSession::kFailureGrace_s) {
      std::fprintf(stderr,
                   "flemc: rank %d of %d failed (exit code %d)%s%s; the other ranks did not end "
                   "within %.0f s: aborting the job\n",
                   group.rank(), group.size(), exit_code, error.empty() ? "" : ": ",
                   error.c_str(), ProcessGroupSession::kFailureGrace_s);
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, exit_code);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!group.isRoot() && exit_code != 0 && all[1] == 0 && !error.empty())
    std::fprintf(stderr, "flemc: rank %d of %d: %s\n", group.rank(), group.size(), error.c_str());
  MPI_Comm_free(&g_control);
  MPI_Finalize();
  return all[0];
#else
  return exit_code;
#endif
}

}  // namespace flemc
