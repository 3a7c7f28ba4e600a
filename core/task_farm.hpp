#pragma once
/// \file
/// Tasks farmed out over the processes of an MPI job (and each process's threads), with
/// dynamic scheduling: rank 0 hands out task indices on demand, one per free thread of
/// any rank, and receives each task's result as an opaque byte string; it alone sees the
/// results (and so alone writes files). Task costs may differ by orders of magnitude (a
/// separation cell at 8 bits against one at 128), so a static split would leave ranks
/// idle while one finishes its share.
///
/// Without MPI (pqrl built without it, or a process not started by an MPI launcher) the
/// group has one process and the farm runs the tasks on that process's threads, so the
/// same code serves a laptop and a cluster.
///
/// Protocol (rank 0 ↔ worker w): START(context) → w; HELLO(slots) ← w; then TASK(i) → w
/// for each free slot and RESULT(i, seconds, bytes) or ERROR(i, kind, message) ← w; END
/// → w closes the run (w waits for the next START), EXIT → w returns from serve_tasks.
/// The context (e.g. a config as JSON) is everything a worker needs to compute task i,
/// so a worker never reads the files rank 0 was given.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace pqrl {

/// True when this pqrl was built with MPI (the CMake option PQRL_MPI).
bool mpi_built() noexcept;

/// True when this process was started by an MPI launcher (mpirun, mpiexec, srun): it
/// sees OMPI_COMM_WORLD_SIZE (Open MPI), PMI_SIZE (PMI-2, MPICH, Slurm) or PMIX_RANK.
bool launched_by_mpi() noexcept;

/// This process's place in the job: rank `rank()` of `size()` processes. Joins the MPI
/// job (MPI_Init_thread, funneled: only the thread that made the group calls MPI) when
/// built with MPI and launched by an MPI launcher; otherwise a group of one that never
/// touches MPI. At most one group per process; the destructor leaves MPI (MPI_Finalize).
class ProcessGroup {
 public:
  /// Throws std::invalid_argument when launched by an MPI launcher with several
  /// processes but built without MPI (each process would run the whole job), and
  /// std::runtime_error when MPI does not start or a group exists already.
  ProcessGroup();
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  /// This process's rank, 0 ≤ rank() < size().
  int rank() const noexcept { return rank_; }
  /// The number of processes in the job (1 without MPI).
  int size() const noexcept { return size_; }
  /// True when this process is rank 0: the one that schedules and writes.
  bool is_root() const noexcept { return rank_ == 0; }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool joined_ = false;
};

/// Computes task `index` and returns its result as bytes; thread-safe (called from
/// several threads at once). An exception fails the run (see TaskFarm::run).
using TaskCompute = std::function<std::string(std::size_t index)>;

/// Makes the compute function of a run from its context (the bytes rank 0 passed to
/// TaskFarm::run); called once per run on every rank.
using ComputeFactory = std::function<TaskCompute(const std::string& context)>;

/// Receives one finished task on rank 0, on the thread that called TaskFarm::run, one
/// at a time: its index, its result bytes, the rank that computed it and the seconds
/// it took there.
using TaskDeliver =
    std::function<void(std::size_t index, const std::string& result, int rank, double seconds)>;

/// One rank's share of a farmed run: what the load-balance report shows.
struct RankLoad {
  int rank = 0;
  /// Threads that computed tasks on this rank.
  int slots = 0;
  std::size_t tasks = 0;
  /// Sum of the seconds its tasks took.
  double busy_seconds = 0.0;
};

/// What one TaskFarm::run measured.
struct FarmStats {
  /// Wall-clock seconds from the first task handed out to the last result received.
  double wall_seconds = 0.0;
  /// One entry per rank, in rank order.
  std::vector<RankLoad> ranks;
};

/// Busy fraction of one rank: busy seconds / (wall seconds × slots), in [0, 1] up to
/// clock jitter; 0 when the run took no time.
double busy_fraction(const RankLoad& load, double wall_seconds) noexcept;

/// Rank 0's side of the farm. Other ranks call serve_tasks with the same `jobs`.
class TaskFarm {
 public:
  /// `group` must be rank 0 of its job and outlive the farm; `jobs` threads per rank
  /// (rank 0 included) compute tasks, 1 ≤ jobs ≤ max_threads (else std::invalid_argument).
  TaskFarm(const ProcessGroup& group, int jobs);
  /// Releases the workers (EXIT), so a rank 0 that fails before or between runs never
  /// leaves them waiting.
  ~TaskFarm();
  TaskFarm(const TaskFarm&) = delete;
  TaskFarm& operator=(const TaskFarm&) = delete;

  /// Runs every task of `tasks` (indices, each computed once) on the threads of every
  /// rank, each rank's compute function made by `factory(context)`, handing a task to
  /// whichever thread is free; calls `deliver` for each result as it arrives. When a
  /// task or `deliver` throws, no new task is handed out, the tasks under way finish and
  /// are delivered, and then the failure of the lowest task index is thrown: a local
  /// one as it was thrown, a worker's as the same standard category
  /// (std::invalid_argument, std::domain_error, std::out_of_range, else
  /// std::runtime_error) with its message.
  FarmStats run(const std::string& context, const std::vector<std::size_t>& tasks,
                const ComputeFactory& factory, const TaskDeliver& deliver);

 private:
  const ProcessGroup& group_;
  int jobs_;
};

/// A worker rank's side (rank > 0): serves the runs of rank 0's TaskFarm with `jobs`
/// threads, each run's compute function made by `factory` from the run's context,
/// until rank 0's farm is destroyed. Throws std::invalid_argument on rank 0 or for jobs
/// outside [1, max_threads].
void serve_tasks(const ProcessGroup& group, int jobs, const ComputeFactory& factory);

}  // namespace pqrl
