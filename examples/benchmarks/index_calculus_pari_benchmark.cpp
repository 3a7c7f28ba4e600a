// Timed example: index calculus against PARI/GP's znlog, side by side in one run on
// the same safe primes, generators and targets. For each size it prints the median
// over the primes of: our first log (precomputation included), each further log
// with the same precomputation, our peak memory; PARI's first log and a second log
// (PARI keeps its own precomputation between znlog calls on one p). Every answer of
// ours is checked against PARI's. Times are given as wall clock and as CPU time
// (ours: the process's CPU time over all threads; PARI's getabstime is CPU time,
// getwalltime wall clock): on a busy machine compare CPU on one thread, and wall
// clock when we use two threads.
//
//   build/examples/bench_index_calculus_pari [--bits 64,80,96] [--primes 3]
//        [--threads 1] [--further 10] [--no-pari] [--phases] [--cache DIR]
//
// --cache DIR saves each precomputation to DIR and loads it on the next run with the
// same arguments (then the first-log columns time the load, not a build): for
// timing further logs again without rebuilding.
// --phases prints each phase of the precomputation (sieve, linear algebra, descent)
// to stderr as it starts, with the elapsed wall and CPU time, and the sieve's
// progress every 10 %: the figures to project a run that cannot finish.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "pqrl/dlp/dlog.hpp"
#include "pqrl/dlp/index_calculus.hpp"
#include "pqrl/dlp/primes.hpp"

namespace {

using pqrl::dlp::BigInt;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Peak resident memory since the last reset, in MB (Linux: VmHWM, reset through
// /proc/self/clear_refs).
void reset_peak_memory() { std::ofstream("/proc/self/clear_refs") << "5"; }
double peak_memory_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return 0;
}

// CPU seconds of this process (all threads).
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct PariResult {
  bool ok = false;
  double first_ms = 0, second_ms = 0;  // CPU (getabstime)
  double first_wall_ms = 0;            // wall clock (getwalltime)
  std::string first_log, second_log;
};

// Runs gp on one prime: times znlog of x1 (its precomputation included), then x2.
PariResult pari_znlog(const BigInt& p, const BigInt& g, const BigInt& x1, const BigInt& x2) {
  const std::string path = fmt::format("/tmp/pqrl_ic_pari_{}.gp", ::getpid());
  std::ofstream(path) << "p = " << p << "; g = Mod(" << g << ", p);\n"
                      << "w = getwalltime(); t = getabstime(); y = znlog(Mod(" << x1 << ", p), g); "
                      << "print(getabstime() - t); print(y); print(getwalltime() - w);\n"
                      << "t = getabstime(); y = znlog(Mod(" << x2 << ", p), g); "
                      << "print(getabstime() - t); print(y);\nquit\n";
  const std::string command =
      "gp -q -f --default parisize=64000000 --default parisizemax=2000000000 < " + path;
  FILE* pipe = ::popen(command.c_str(), "r");
  PariResult r;
  if (pipe == nullptr) return r;
  std::vector<std::string> lines;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) {
    std::string line(buffer);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (!line.empty()) lines.push_back(line);
  }
  ::pclose(pipe);
  std::remove(path.c_str());
  if (lines.size() != 5) return r;
  r.ok = true;
  r.first_ms = std::atof(lines[0].c_str());
  r.first_log = lines[1];
  r.first_wall_ms = std::atof(lines[2].c_str());
  r.second_ms = std::atof(lines[3].c_str());
  r.second_log = lines[4];
  return r;
}

std::vector<long> parse_list(const std::string& text) {
  std::vector<long> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) out.push_back(std::atol(item.c_str()));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> sizes{64, 80, 96};
  int primes = 3, threads = 1, further = 10;
  bool pari = true;
  bool phases = false;
  std::string cache;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bits" && i + 1 < argc)
      sizes = parse_list(argv[++i]);
    else if (a == "--primes" && i + 1 < argc)
      primes = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (a == "--further" && i + 1 < argc)
      further = std::atoi(argv[++i]);
    else if (a == "--no-pari")
      pari = false;
    else if (a == "--phases")
      phases = true;
    else if (a == "--cache" && i + 1 < argc)
      cache = argv[++i];
    else {
      std::fprintf(
          stderr,
          "usage: %s [--bits 64,80,96] [--primes 3] [--threads 1] [--further 10] [--no-pari] "
          "[--phases] [--cache DIR]\n",
          argv[0]);
      return 2;
    }
  }
  std::printf(
      "| bits | primes | threads | ours: first log wall (s) | ours: first log CPU (s) | ours: "
      "further log wall (ms) | ours: further log CPU (ms) | ours: peak MB | ours: work (group ops) "
      "| PARI: first log wall (s) | "
      "PARI: first log CPU (s) | PARI: second log CPU (ms) | answers equal |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const long bits : sizes) {
    std::vector<double> first, first_cpu, next, next_cpu, next_work, memory, work, pari_first,
        pari_first_wall, pari_second;
    int equal = 0, compared = 0;
    for (int k = 0; k < primes; ++k) {
      pqrl::Rng rng(
          pqrl::derive_seed(static_cast<std::uint64_t>(bits), static_cast<std::uint64_t>(k)));
      const auto safe = pqrl::dlp::random_safe_prime(bits, rng);
      const pqrl::dlp::Group group(safe.p, safe.p_minus_1);
      const BigInt g = group.smallest_generator();
      const BigInt x1 = pqrl::dlp::random_below(rng, group.p() - 1) + 1;
      const BigInt x2 = pqrl::dlp::random_below(rng, group.p() - 1) + 1;
      // First log: the precomputation and one descent, as one would call it cold.
      reset_peak_memory();
      const auto started = std::chrono::steady_clock::now();
      const double cpu_started = cpu_seconds();
      pqrl::dlp::IndexCalculusOptions options;
      options.threads = threads;
      options.seed = static_cast<std::uint64_t>(k);
      std::string last_phase;
      double last_fraction = -1;
      if (phases) {
        options.progress = [&](std::string_view phase, double fraction) {
          if (phase == last_phase && fraction < last_fraction + 0.1) return;
          if (phase != last_phase) last_fraction = -1;
          last_phase = std::string(phase);
          last_fraction = fraction;
          std::fprintf(
              stderr, "  %ld bits, prime %d: %s %.0f %% at %.1f s wall, %.1f s CPU\n", bits, k,
              last_phase.c_str(), 100 * fraction,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
              cpu_seconds() - cpu_started);
        };
      }
      const std::filesystem::path cached =
          cache.empty() ? std::filesystem::path()
                        : std::filesystem::path(cache) / fmt::format("ic_{}_{}.table", bits, k);
      const bool from_cache = !cached.empty() && std::filesystem::exists(cached);
      const auto table = from_cache ? pqrl::dlp::IndexCalculusTable::load(cached, group, g)
                                    : pqrl::dlp::IndexCalculusTable::build(group, g, options);
      if (!cached.empty() && !from_cache) {
        std::filesystem::create_directories(cache);
        table.save(cached);
      }
      if (from_cache) std::fprintf(stderr, "  (table loaded from %s)\n", cached.c_str());
      pqrl::dlp::DlogOptions use;
      use.table = &table;
      const auto r1 = pqrl::dlp::solve_dlog(group, g, x1, use);
      first.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
      first_cpu.push_back(cpu_seconds() - cpu_started);
      memory.push_back(peak_memory_mb());
      work.push_back(static_cast<double>(table.cost().work + r1.work));
      // Further logs with the same precomputation.
      std::vector<double> each, each_cpu, each_work;
      BigInt y2;
      for (int i = 0; i < std::max(1, further); ++i) {
        const BigInt x = i == 0 ? x2 : pqrl::dlp::random_below(rng, group.p() - 1) + 1;
        use.seed = static_cast<std::uint64_t>(i);
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        const auto r = pqrl::dlp::solve_dlog(group, g, x, use);
        each.push_back(
            1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        each_cpu.push_back(1e3 * (cpu_seconds() - c0));
        each_work.push_back(static_cast<double>(r.work));
        if (i == 0) y2 = *r.y;
      }
      next.push_back(median(each));
      next_cpu.push_back(median(each_cpu));
      next_work.push_back(median(each_work));
      if (pari) {
        const PariResult pr = pari_znlog(group.p(), g, x1, x2);
        if (pr.ok) {
          pari_first.push_back(pr.first_ms / 1e3);
          pari_first_wall.push_back(pr.first_wall_ms / 1e3);
          pari_second.push_back(pr.second_ms);
          compared += 2;
          equal += (pr.first_log == pqrl::dlp::to_string(*r1.y)) +
                   (pr.second_log == pqrl::dlp::to_string(y2));
        }
      }
      std::fprintf(
          stderr,
          "%ld bits, prime %d: first %.3f s (CPU %.3f s), further %.2f ms (CPU %.2f ms), %.0f MB",
          bits, k, first.back(), first_cpu.back(), next.back(), next_cpu.back(), memory.back());
      if (pari_first.size() == first.size()) {
        std::fprintf(stderr, ", PARI first CPU %.3f s (wall %.3f s), second CPU %.1f ms",
                     pari_first.back(), pari_first_wall.back(), pari_second.back());
      }
      std::fprintf(stderr,
                   "\n  (further log work %.3g; build %.1f s: factor base %llu, relations %llu, "
                   "columns %llu after "
                   "pruning, %llu after merging, %llu known logs)\n",
                   next_work.back(), table.cost().seconds,
                   static_cast<unsigned long long>(table.cost().factor_base),
                   static_cast<unsigned long long>(table.cost().relations),
                   static_cast<unsigned long long>(table.cost().columns),
                   static_cast<unsigned long long>(table.cost().reduced_columns),
                   static_cast<unsigned long long>(table.cost().known_logs));
      if (phases) {
        std::fprintf(stderr,
                     "  (work by phase: sieve %.3g, linear algebra %.3g, descent of g %.3g)\n",
                     static_cast<double>(table.cost().sieve_work),
                     static_cast<double>(table.cost().linear_algebra_work),
                     static_cast<double>(table.cost().descent_work));
      }
    }
    const std::string pari_wall =
        pari_first_wall.empty() ? "-" : fmt::format("{:.3f}", median(pari_first_wall));
    const std::string pari_cpu =
        pari_first.empty() ? "-" : fmt::format("{:.3f}", median(pari_first));
    const std::string pari_next =
        pari_second.empty() ? "-" : fmt::format("{:.1f}", median(pari_second));
    const std::string agree = compared == 0 ? "-" : fmt::format("{}/{}", equal, compared);
    std::printf("| %ld | %d | %d | %.3f | %.3f | %.2f | %.2f | %.0f | %.3g | %s | %s | %s | %s |\n",
                bits, primes, threads, median(first), median(first_cpu), median(next),
                median(next_cpu), median(memory), median(work), pari_wall.c_str(), pari_cpu.c_str(),
                pari_next.c_str(), agree.c_str());
    std::fflush(stdout);
  }
  return 0;
}
