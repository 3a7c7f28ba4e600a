#include "pqrl/core/task_farm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

#include "pqrl/core/parallel.hpp"

#if PQRL_HAVE_MPI
#include <mpi.h>
#endif

namespace pqrl {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// How long a scheduler sleeps when nothing arrived: short next to any real task, long
// enough that a waiting rank costs no CPU (a blocking MPI receive would spin a core,
// which on an oversubscribed node takes it from the ranks that compute).
constexpr auto idle_wait = std::chrono::milliseconds(1);

// Message tags of the protocol (see the header).
enum Tag : int { start = 1, hello, task, result, error, end, exit_farm };

// The standard category of a failure, so a worker's exception is thrown on rank 0 as
// the same kind (the command line maps kinds to exit codes).
enum class ErrorKind : char {
  invalid_argument = 'a',
  domain = 'd',
  out_of_range = 'o',
  other = 'r'
};

ErrorKind kind_of(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const std::invalid_argument&) {
    return ErrorKind::invalid_argument;
  } catch (const std::domain_error&) {
    return ErrorKind::domain;
  } catch (const std::out_of_range&) {
    return ErrorKind::out_of_range;
  } catch (...) {
    return ErrorKind::other;
  }
}

std::string message_of(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown failure";
  }
}

[[noreturn]] void throw_as(ErrorKind kind, const std::string& message) {
  switch (kind) {
    case ErrorKind::invalid_argument:
      throw std::invalid_argument(message);
    case ErrorKind::domain:
      throw std::domain_error(message);
    case ErrorKind::out_of_range:
      throw std::out_of_range(message);
    case ErrorKind::other:
      break;
  }
  throw std::runtime_error(message);
}

void check_jobs(int jobs) {
  if (jobs < 1 || jobs > max_threads) {
    throw std::invalid_argument(
        fmt::format("task farm: jobs {} outside [1, {}]", jobs, max_threads));
  }
}

// One finished task of a local thread.
struct Finished {
  std::size_t index = 0;
  std::string result;
  std::exception_ptr failure;
  double seconds = 0.0;
};

// `slots` threads computing submitted tasks with the current compute function; the
// scheduling thread submits, collects what finished, and sleeps on wait() in between.
class LocalPool {
 public:
  LocalPool(int slots, TaskCompute compute) : compute_(std::move(compute)) {
    threads_.reserve(static_cast<std::size_t>(slots));
    try {
      for (int s = 0; s < slots; ++s) threads_.emplace_back([this] { work(); });
    } catch (const std::system_error& e) {
      shut_down();
      throw std::runtime_error(fmt::format("cannot start {} worker threads ({} started): {}", slots,
                                           threads_.size(), e.code().message()));
    }
  }
  ~LocalPool() { shut_down(); }
  LocalPool(const LocalPool&) = delete;
  LocalPool& operator=(const LocalPool&) = delete;

  int slots() const { return static_cast<int>(threads_.size()); }
  int free_slots() const {
    std::lock_guard lock(mutex_);
    return slots() - busy_;
  }
  void submit(std::size_t index) {
    std::lock_guard lock(mutex_);
    ++busy_;
    todo_.push_back(index);
    wake_workers_.notify_one();
  }
  // The tasks finished since the last call.
  std::vector<Finished> collect() {
    std::lock_guard lock(mutex_);
    std::vector<Finished> out(std::make_move_iterator(done_.begin()),
                              std::make_move_iterator(done_.end()));
    done_.clear();
    busy_ -= static_cast<int>(out.size());
    return out;
  }
  // Sleeps until a task finishes or `timeout` passes.
  void wait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    wake_scheduler_.wait_for(lock, timeout, [this] { return !done_.empty(); });
  }

 private:
  void work() {
    for (;;) {
      std::size_t index = 0;
      {
        std::unique_lock lock(mutex_);
        wake_workers_.wait(lock, [this] { return stopping_ || !todo_.empty(); });
        if (todo_.empty()) return;
        index = todo_.front();
        todo_.pop_front();
      }
      Finished finished;
      finished.index = index;
      const auto begin = Clock::now();
      try {
        finished.result = compute_(index);
      } catch (...) {
        finished.failure = std::current_exception();
      }
      finished.seconds = seconds_since(begin);
      std::lock_guard lock(mutex_);
      done_.push_back(std::move(finished));
      wake_scheduler_.notify_one();
    }
  }
  void shut_down() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
      todo_.clear();
    }
    wake_workers_.notify_all();
    for (auto& t : threads_) {
      if (t.joinable()) t.join();
    }
  }

  TaskCompute compute_;
  mutable std::mutex mutex_;
  std::condition_variable wake_workers_, wake_scheduler_;
  std::deque<std::size_t> todo_;
  std::vector<Finished> done_;
  int busy_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

// One received message.
struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};

// Fixed-size fields of a message, in host byte order (every rank runs the same binary).
template <class T>
void append(std::string& bytes, const T& value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <class T>
T read_at(const std::string& bytes, std::size_t offset) {
  if (offset + sizeof(T) > bytes.size())
    throw std::runtime_error("task farm: a message is shorter than its fields");
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

#if PQRL_HAVE_MPI
constexpr int any_source = MPI_ANY_SOURCE;
void check_mpi(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(fmt::format("MPI: {} failed", what));
}
void send(int dest, Tag tag, const std::string& bytes) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("task farm: a message above 2 GiB");
  check_mpi(
      MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD),
      "send");
}
// The next message from `source` (MPI_ANY_SOURCE for any), without waiting.
std::optional<Message> try_receive(int source) {
  int flag = 0;
  MPI_Status status;
  check_mpi(MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "probe");
  if (flag == 0) return std::nullopt;
  int count = 0;
  check_mpi(MPI_Get_count(&status, MPI_BYTE, &count), "count");
  Message message{status.MPI_SOURCE, status.MPI_TAG,
                  std::string(static_cast<std::size_t>(count), '\0')};
  check_mpi(MPI_Recv(message.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG,
                     MPI_COMM_WORLD, MPI_STATUS_IGNORE),
            "receive");
  return message;
}
#else
constexpr int any_source = -1;
// A group of one never sends or receives.
void send(int, Tag, const std::string&) {}
std::optional<Message> try_receive(int) { return std::nullopt; }
#endif

Message receive_waiting(int source) {
  for (;;) {
    if (auto message = try_receive(source)) return std::move(*message);
    std::this_thread::sleep_for(idle_wait);
  }
}

// The lowest-index failure of a run, local or remote.
struct Failure {
  bool set = false;
  std::size_t index = 0;
  std::exception_ptr local;
  ErrorKind kind = ErrorKind::other;
  std::string message;
  void record(std::size_t at, std::exception_ptr failure) {
    if (set && at >= index) return;
    set = true;
    index = at;
    local = std::move(failure);
  }
  void record(std::size_t at, ErrorKind remote_kind, std::string remote_message) {
    if (set && at >= index) return;
    set = true;
    index = at;
    local = nullptr;
    kind = remote_kind;
    message = std::move(remote_message);
  }
  [[noreturn]] void rethrow() const {
    if (local) std::rethrow_exception(local);
    throw_as(kind, message);
  }
};

}  // namespace

bool mpi_built() noexcept { return PQRL_HAVE_MPI != 0; }

bool launched_by_mpi() noexcept {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

namespace {
// MPI is initialised at most once per process, so the group is process-wide state.
bool group_exists = false;
}  // namespace

ProcessGroup::ProcessGroup() {
  if (!launched_by_mpi()) return;
#if PQRL_HAVE_MPI
  if (group_exists) throw std::runtime_error("MPI: a process group exists already");
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI: MPI_Init_thread failed");
  group_exists = true;
  joined_ = true;
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MPI: the library does not allow threads beside MPI (funneled)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (size == nullptr) size = std::getenv("PMI_SIZE");
  if (size != nullptr && std::string(size) != "1") {
    throw std::invalid_argument(
        "started by an MPI launcher, but this pqrl was built without MPI (every process would run "
        "the whole job); rebuild with -DPQRL_MPI=ON or run it without mpirun");
  }
#endif
}

ProcessGroup::~ProcessGroup() {
#if PQRL_HAVE_MPI
  if (joined_) MPI_Finalize();
#endif
}

double busy_fraction(const RankLoad& load, double wall_seconds) noexcept {
  if (wall_seconds <= 0.0 || load.slots <= 0) return 0.0;
  return load.busy_seconds / (wall_seconds * load.slots);
}

TaskFarm::TaskFarm(const ProcessGroup& group, int jobs) : group_(group), jobs_(jobs) {
  check_jobs(jobs);
  if (!group.is_root()) throw std::invalid_argument("task farm: only rank 0 schedules tasks");
}

TaskFarm::~TaskFarm() {
  for (int w = 1; w < group_.size(); ++w) {
    try {
      send(w, exit_farm, {});
    } catch (...) {
      // Nothing more can be done for a worker that cannot be reached.
    }
  }
}

FarmStats TaskFarm::run(const std::string& context, const std::vector<std::size_t>& tasks,
                        const ComputeFactory& factory, const TaskDeliver& deliver) {
  const int workers = group_.size() - 1;
  for (int w = 1; w <= workers; ++w) send(w, start, context);
  FarmStats stats;
  stats.ranks.resize(static_cast<std::size_t>(group_.size()));
  for (int r = 0; r < group_.size(); ++r) stats.ranks[static_cast<std::size_t>(r)].rank = r;
  LocalPool local(jobs_, factory(context));
  stats.ranks[0].slots = jobs_;

  std::deque<std::size_t> pending(tasks.begin(), tasks.end());
  std::vector<int> free_slots(static_cast<std::size_t>(group_.size()), 0);
  int greeted = 0;
  std::size_t in_flight = 0;
  Failure failure;
  const auto begin = Clock::now();

  auto accept = [&](std::size_t index, const std::string& result, int rank, double seconds) {
    auto& load = stats.ranks[static_cast<std::size_t>(rank)];
    ++load.tasks;
    load.busy_seconds += seconds;
    try {
      deliver(index, result, rank, seconds);
    } catch (...) {
      failure.record(index, std::current_exception());
    }
  };
  while (!pending.empty() || in_flight > 0 || greeted < workers) {
    bool active = false;
    for (auto& done : local.collect()) {
      active = true;
      --in_flight;
      if (done.failure) {
        failure.record(done.index, done.failure);
      } else {
        accept(done.index, done.result, 0, done.seconds);
      }
    }
    // A group of one never joined MPI: nothing to receive.
    while (auto message = workers > 0 ? try_receive(any_source) : std::nullopt) {
      active = true;
      const int w = message->source;
      auto& slots = free_slots[static_cast<std::size_t>(w)];
      const std::string& bytes = message->bytes;
      if (message->tag == hello) {
        ++greeted;
        slots = read_at<std::int32_t>(bytes, 0);
        stats.ranks[static_cast<std::size_t>(w)].slots = slots;
      } else if (message->tag == result) {
        --in_flight;
        ++slots;
        const auto index = static_cast<std::size_t>(read_at<std::uint64_t>(bytes, 0));
        const double seconds = read_at<double>(bytes, 8);
        accept(index, bytes.substr(16), w, seconds);
      } else if (message->tag == error) {
        const auto index = read_at<std::uint64_t>(bytes, 0);
        const auto kind = static_cast<ErrorKind>(read_at<char>(bytes, 8));
        // A worker whose compute function could not be made has no task under way.
        if (index != std::numeric_limits<std::uint64_t>::max()) {
          --in_flight;
          ++slots;
        }
        failure.record(static_cast<std::size_t>(index), kind,
                       fmt::format("rank {}: {}", w, bytes.substr(9)));
      }
    }
    if (failure.set) pending.clear();
    // Hand out: rank 0's own threads first (no message needed), then the workers.
    for (int n = local.free_slots(); n > 0 && !pending.empty(); --n) {
      local.submit(pending.front());
      pending.pop_front();
      ++in_flight;
      active = true;
    }
    for (int w = 1; w <= workers && !pending.empty(); ++w) {
      auto& slots = free_slots[static_cast<std::size_t>(w)];
      while (slots > 0 && !pending.empty()) {
        std::string bytes;
        append(bytes, static_cast<std::uint64_t>(pending.front()));
        send(w, task, bytes);
        pending.pop_front();
        --slots;
        ++in_flight;
        active = true;
      }
    }
    if (!active) local.wait(idle_wait);
  }
  stats.wall_seconds = seconds_since(begin);
  for (int w = 1; w <= workers; ++w) send(w, end, {});
  if (failure.set) failure.rethrow();
  return stats;
}

void serve_tasks(const ProcessGroup& group, int jobs, const ComputeFactory& factory) {
  check_jobs(jobs);
  if (group.is_root())
    throw std::invalid_argument("task farm: rank 0 schedules, it does not serve");
  for (;;) {
    Message message = receive_waiting(0);
    if (message.tag == exit_farm) return;
    if (message.tag != start) continue;
    std::optional<LocalPool> local;
    std::string slots;
    try {
      local.emplace(jobs, factory(message.bytes));
      append(slots, static_cast<std::int32_t>(jobs));
    } catch (...) {
      const auto failure = std::current_exception();
      append(slots, std::int32_t{0});
      std::string bytes;
      append(bytes, std::numeric_limits<std::uint64_t>::max());
      append(bytes, static_cast<char>(kind_of(failure)));
      bytes += message_of(failure);
      send(0, hello, slots);
      send(0, error, bytes);
    }
    if (!local) {
      // Rank 0 ends the run once it learns of the failure.
      while (receive_waiting(0).tag != end) {
      }
      continue;
    }
    send(0, hello, slots);
    bool ended = false;
    int running = 0;
    while (!ended || running > 0) {
      bool active = false;
      for (auto& done : local->collect()) {
        active = true;
        --running;
        std::string bytes;
        append(bytes, static_cast<std::uint64_t>(done.index));
        if (done.failure) {
          append(bytes, static_cast<char>(kind_of(done.failure)));
          bytes += message_of(done.failure);
          send(0, error, bytes);
        } else {
          append(bytes, done.seconds);
          bytes += done.result;
          send(0, result, bytes);
        }
      }
      while (auto next = try_receive(0)) {
        active = true;
        if (next->tag == task) {
          local->submit(static_cast<std::size_t>(read_at<std::uint64_t>(next->bytes, 0)));
          ++running;
        } else if (next->tag == end) {
          ended = true;
        }
      }
      if (!active) local->wait(idle_wait);
    }
  }
}

}  // namespace pqrl
