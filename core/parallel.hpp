#pragma once
/// \file
/// The one task pool of the project: parallel_for runs independent tasks on a few
/// threads and propagates their exceptions. Tasks are handed out dynamically (their
/// costs may differ by orders of magnitude); results stay independent of the thread
/// count as long as task i writes only to slot i and to the scratch of its worker.

#include <cstddef>
#include <functional>

namespace pqrl {

/// The most worker threads a pqrl call accepts (trainer threads, index-calculus
/// threads, separation jobs): 256 is more than any machine we target has cores, and
/// low enough that a typo (--threads 20000) is refused instead of exhausting the
/// process's memory for thread stacks.
constexpr int max_threads = 256;

/// Number of workers parallel_for uses for `count` tasks when `threads` are asked
/// for: min(threads, count), at least 1.
int worker_count(std::size_t count, int threads) noexcept;

/// Runs body(i, worker) for every i in [0, count), on worker_count(count, threads)
/// threads; the calling thread is worker 0, and `worker` < worker_count(...) names
/// the thread's scratch. Once a task throws no further task starts; after every
/// thread has stopped, the exception of the lowest failing index is rethrown (the
/// same one whatever the scheduling). Throws std::invalid_argument when threads is
/// outside [1, max_threads] and std::runtime_error when a worker thread cannot be started (no task
/// is left half-run: the tasks already started finish first).
void parallel_for(std::size_t count, int threads,
                  const std::function<void(std::size_t index, int worker)>& body);

}  // namespace pqrl
