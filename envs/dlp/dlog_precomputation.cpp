#include "pqrl/envs/dlp/dlog_precomputation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>
#include <system_error>

#include "pqrl/core/random.hpp"

namespace pqrl::envs {

namespace {

// Parts of 24 bits or more are what dlp's automatic rule gives to index calculus;
// smaller ones cost rho at most ~2^12 steps.
constexpr long covered_part_bits = 24;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

bool needs_dlog_precomputation(const dlp::Group& group, const dlp::BigInt& g) {
  const long bits = NTL::NumBits(group.p());
  if (bits <= 16 || bits > 200) return false;
  for (const auto& pp : group.element_order_factorization(g)) {
    if (pp.exponent == 1 && NTL::NumBits(pp.prime) >= covered_part_bits) return true;
  }
  return false;
}

std::string dlog_precomputation_file_name(const dlp::Group& group, const dlp::BigInt& g) {
  const std::string key = dlp::to_string(group.p()) + ":" + dlp::to_string(g);
  return fmt::format("index-calculus-v1-{}-{:016x}.txt", NTL::NumBits(group.p()), fnv1a(key));
}

DlogPrecomputation cached_dlog_precomputation(const dlp::Group& group, const dlp::BigInt& g,
                                              const std::filesystem::path& cache_dir, int threads,
                                              const dlp::ProgressCallback& progress) {
  if (!needs_dlog_precomputation(group, g)) {
    throw std::domain_error(
        fmt::format("environment precomputation: p = {} needs no index-calculus table",
                    dlp::to_string(group.p())));
  }
  const auto start = std::chrono::steady_clock::now();
  DlogPrecomputation result;
  std::filesystem::path file;
  if (!cache_dir.empty()) {
    file = cache_dir / dlog_precomputation_file_name(group, g);
    std::error_code ec;
    if (std::filesystem::is_regular_file(file, ec)) {
      try {
        auto table = dlp::IndexCalculusTable::load(file, group, g);
        result.table = std::make_shared<const dlp::IndexCalculusTable>(std::move(table));
        result.cost.from_cache = true;
      } catch (const std::invalid_argument&) {
        // Torn, tampered or another instance's: built again below and replaced.
      }
    }
  }
  if (!result.table) {
    dlp::IndexCalculusOptions options;
    options.threads = threads;
    options.seed = 0;
    options.min_part_bits = covered_part_bits;
    options.progress = progress;
    auto table = dlp::IndexCalculusTable::build(group, g, options);
    if (!file.empty()) {
      std::error_code made;
      std::filesystem::create_directories(cache_dir, made);
      if (made) {
        throw std::runtime_error(fmt::format("environment precomputation: cannot create '{}': {}",
                                             cache_dir.string(), made.message()));
      }
      table.save(file);
    }
    result.table = std::make_shared<const dlp::IndexCalculusTable>(std::move(table));
  }
  result.cost.work = result.table->cost().work;
  result.cost.known_primes = result.table->known_primes();
  result.cost.file = file;
  result.cost.seconds = seconds_since(start);
  return result;
}

}  // namespace pqrl::envs
