#include "pqrl/core/parallel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

namespace pqrl {

int worker_count(std::size_t count, int threads) noexcept {
  if (threads < 1 || count == 0) return 1;
  return static_cast<int>(std::min<std::size_t>(count, static_cast<std::size_t>(threads)));
}

void parallel_for(std::size_t count, int threads,
                  const std::function<void(std::size_t index, int worker)>& body) {
  if (threads < 1)
    throw std::invalid_argument(fmt::format("threads {} must be at least 1", threads));
  if (threads > max_threads)
    throw std::invalid_argument(fmt::format("threads {} above the limit {}", threads, max_threads));
  if (count == 0) return;
  const int workers = worker_count(count, threads);
  if (workers == 1) {
    for (std::size_t i = 0; i < count; ++i) body(i, 0);
    return;
  }

  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::size_t failed_index = std::numeric_limits<std::size_t>::max();
  std::exception_ptr failure;
  auto work = [&](int worker) {
    while (!stop.load(std::memory_order_relaxed)) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        body(i, worker);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (i < failed_index) {
          failed_index = i;
          failure = std::current_exception();
        }
        stop.store(true, std::memory_order_relaxed);
      }
    }
  };

  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  std::string start_error;
  for (int w = 1; w < workers; ++w) {
    try {
      pool.emplace_back(work, w);
    } catch (const std::system_error& e) {
      start_error = fmt::format("cannot start {} worker threads ({} started): {}", workers - 1,
                                pool.size(), e.code().message());
      stop.store(true);
      break;
    }
  }
  if (start_error.empty()) work(0);
  for (auto& t : pool) t.join();
  if (!start_error.empty()) throw std::runtime_error(start_error);
  if (failure) std::rethrow_exception(failure);
}

}  // namespace pqrl
