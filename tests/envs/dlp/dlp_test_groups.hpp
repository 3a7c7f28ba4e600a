#pragma once
// Groups and concepts shared by the DLP-environment tests.
#include <cstdint>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/primes.hpp"

namespace pqrl::testing {

/// Z_p^* for a small prime, with its least generator.
struct SmallGroup {
  dlp::Group group;
  dlp::BigInt g;
  explicit SmallGroup(long p) : group(dlp::BigInt(p)), g(group.smallest_generator()) {}
};

struct LargeGroup {
  dlp::Group group;
  dlp::BigInt g;
};

inline LargeGroup smooth_group(long bits, std::uint64_t seed) {
  Rng rng(seed);
  auto prime = dlp::random_smooth_prime(bits, std::uint64_t{1} << 16, rng);
  dlp::Group group(prime.p, prime.p_minus_1);
  dlp::BigInt g = group.random_generator(rng);
  return {std::move(group), std::move(g)};
}

inline LargeGroup safe_group(long bits, std::uint64_t seed) {
  Rng rng(seed);
  auto prime = dlp::random_safe_prime(bits, rng);
  dlp::Group group(prime.p, prime.p_minus_1);
  dlp::BigInt g = group.random_generator(rng);
  return {std::move(group), std::move(g)};
}

}  // namespace pqrl::testing
