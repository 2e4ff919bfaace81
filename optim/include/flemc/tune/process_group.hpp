#pragma once
// The processes one flemc job runs as: all ranks of `mpirun -n R flemc ...` when flemc is built
// with MPI (FLEMC_WITH_MPI) and was started by mpirun, otherwise this process alone (size 1,
// where every operation below is a plain local call and no MPI function is touched).
//
// Determinism across rank counts: computeIndexed hands every rank a contiguous block of the
// indices, each index's result depends only on the index (never on the rank that computes it),
// and every rank receives the whole vector in index order. A reduction done afterwards on that
// vector, in index order, is therefore the same floating-point computation for any R.
//
// Lockstep: every rank must call the collective operations (computeIndexed, the broadcasts) in
// the same order. Decisions that depend on the wall clock or on signals (which differ between
// ranks) are taken on rank 0 and broadcast (broadcastCode), so they can never diverge.
//
// Results cross the wire as raw bytes: the ranks must run the same flemc build on machines of
// one architecture (the usual cluster); T must be trivially copyable.

#include <chrono>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace flemc {

/// Time spent in the operations of a ProcessGroup, per rank.
struct ProcessGroupTiming {
  std::size_t computations = 0;  ///< computeIndexed calls
  std::size_t indices = 0;       ///< results they computed, all ranks together
  double compute_s = 0.0;  ///< inside computeIndexed's compute callback (this rank's share)
  double gather_s = 0.0;   ///< inside the all-gather (transfer and waiting for slower ranks)
  std::size_t broadcasts = 0;
  double broadcast_s = 0.0;
};

/// The half-open index range [begin, end).
struct IndexRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
};

class ProcessGroup {
 public:
  /// The group of this process (size 1 until a ProcessGroupSession joined MPI).
  static ProcessGroup& world();
  /// A group of one process, for library callers that do not distribute.
  static ProcessGroup& serial();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool isRoot() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }

  /// The block of [0, n) that rank `rank` of `size` computes: sizes differ by at most one, the
  /// lower ranks get the larger blocks, a rank past n gets an empty block.
  static IndexRange share(std::size_t n, int rank, int size);

  /// Computes n results: `compute(range, out)` fills out[k] with the result of index
  /// range.begin + k for this rank's share; returns all n results, in index order, on every
  /// rank. Collective. compute is called (possibly with an empty range) on every rank.
  template <class T>
  std::vector<T> computeIndexed(std::size_t n,
                                const std::function<void(IndexRange, std::span<T>)>& compute) {
    static_assert(std::is_trivially_copyable_v<T>, "results cross the wire as bytes");
    std::vector<T> all(n);
    const IndexRange mine = share(n, rank_, size_);
    const auto start = std::chrono::steady_clock::now();
    compute(mine, std::span<T>(all.data() + mine.begin, mine.size()));
    timing_.compute_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++timing_.computations;
    timing_.indices += n;
    if (distributed() && n > 0) allGatherBlocks(all.data(), n, sizeof(T));
    return all;
  }

  /// Rank 0's value of `code` on every rank (a stop decision, a status). Collective.
  int broadcastCode(int code);
  /// Rank 0's vector (its size and contents) on every rank. Collective.
  template <class T>
  void broadcast(std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>, "values cross the wire as bytes");
    if (!distributed()) return;
    std::size_t count = values.size();
    broadcastBytes(&count, sizeof count);
    values.resize(count);
    broadcastBytes(values.data(), count * sizeof(T));
  }
  /// Rank 0's text on every rank (a file only rank 0 reads). Collective.
  void broadcast(std::string& text);

  const ProcessGroupTiming& timing() const { return timing_; }

 private:
  friend class ProcessGroupSession;
  ProcessGroup() = default;
  /// Every rank holds its own block of `all` (n elements of element_bytes); afterwards every
  /// rank holds all blocks.
  void allGatherBlocks(void* all, std::size_t n, std::size_t element_bytes);
  void broadcastBytes(void* data, std::size_t bytes);

  int rank_ = 0;
  int size_ = 1;
  ProcessGroupTiming timing_;
};

/// Joins MPI for the lifetime of the program when started by mpirun (and leaves it at the end).
/// Construct it first thing in main.
class ProcessGroupSession {
 public:
  /// Without MPI support but started by mpirun with several ranks, throws std::runtime_error
  /// (each rank would otherwise fly the whole job alone and race for the same output folder).
  ProcessGroupSession(int& argc, char**& argv);
  ~ProcessGroupSession();
  ProcessGroupSession(const ProcessGroupSession&) = delete;
  ProcessGroupSession& operator=(const ProcessGroupSession&) = delete;

  /// True when this process was started by an MPI launcher (mpirun, mpiexec, srun with PMIx).
  static bool launchedByMpirun();

  /// Ends a command that returned `exit_code`; `error` is the message a failed command printed
  /// or would print. Outside MPI: returns exit_code. Under MPI every rank waits for the others
  /// to end too and all return the largest exit code (the error was the same everywhere: a bad
  /// config, an interrupt decided by rank 0); rank 0 has printed its message, another rank
  /// prints its own only when rank 0 succeeded. A rank that fails while the others do not reach
  /// the end within kFailureGrace_s prints its message naming its rank and aborts the whole job
  /// (MPI_Abort), so one failing rank never leaves the others waiting forever.
  /// With FLEMC_MPI_TIMING=1 in the environment every rank first prints its ProcessGroupTiming
  /// to stderr (under mpirun only, -n 1 included).
  int finish(int exit_code, const std::string& error);

  /// How long a failed rank waits for the others to end as well [s].
  static constexpr double kFailureGrace_s = 20.0;

 private:
  bool joined_ = false;
  bool finished_ = false;
};

}  // namespace flemc
