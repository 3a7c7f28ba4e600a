#include "pqrl/dlp/sieve.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pqrl::dlp::detail {

namespace {

uint128 to_u128(const BigInt& x) {
  const BigInt hi = x >> 64;
  const BigInt lo = x - (hi << 64);
  return (static_cast<uint128>(to_u64(hi)) << 64) | to_u64(lo);
}

int bits128(uint128 v) {
  const auto hi = static_cast<std::uint64_t>(v >> 64);
  if (hi != 0) return 128 - __builtin_clzll(hi);
  const auto lo = static_cast<std::uint64_t>(v);
  return lo == 0 ? 0 : 64 - __builtin_clzll(lo);
}

// a^{-1} mod m for gcd(a, m) = 1, a in [1, m).
std::uint32_t inverse_mod(std::uint32_t a, std::uint32_t m) {
  std::int64_t t = 0, new_t = 1;
  std::int64_t r = m, new_r = a;
  while (new_r != 0) {
    const std::int64_t quotient = r / new_r;
    std::int64_t tmp = t - quotient * new_t;
    t = new_t;
    new_t = tmp;
    tmp = r - quotient * new_r;
    r = new_r;
    new_r = tmp;
  }
  if (t < 0) t += m;
  return static_cast<std::uint32_t>(t);
}

std::vector<std::uint32_t> primes_up_to(std::uint32_t bound) {
  std::vector<bool> composite(bound + 1, false);
  std::vector<std::uint32_t> primes;
  for (std::uint64_t i = 2; i < bound; ++i) {
    if (composite[i]) continue;
    primes.push_back(static_cast<std::uint32_t>(i));
    for (std::uint64_t j = i * i; j <= bound; j += i) composite[j] = true;
  }
  return primes;
}

}  // namespace

LinearSieve::LinearSieve(const BigInt& p, const SieveParams& params) : params_(params) {
  h_big_ = NTL::SqrRoot(p);
  if (h_big_ * h_big_ < p) h_big_ += 1;
  h_ = to_u128(h_big_);
  j_ = to_u128(h_big_ * h_big_ - p);
  primes_ = primes_up_to(params_.smoothness_bound);
  const std::uint64_t b = params_.smoothness_bound;
  if (params_.large_prime_bound < b) params_.large_prime_bound = b;
  if (params_.large_prime_bound / b > b) params_.large_prime_bound = b * b;
  logs_.reserve(primes_.size());
  h_mod_.reserve(primes_.size());
  p_mod_.reserve(primes_.size());
  double allowance = 0;
  for (std::size_t i = 0; i < primes_.size(); ++i) {
    const std::uint32_t l = primes_[i];
    logs_.push_back(static_cast<std::uint8_t>(std::lround(std::log2(static_cast<double>(l)))));
    h_mod_.push_back(static_cast<std::uint32_t>(NTL::rem(h_big_, static_cast<long>(l))));
    p_mod_.push_back(static_cast<std::uint32_t>(NTL::rem(p, static_cast<long>(l))));
    // Primes below 32 hit too often to be worth sieving; a sieve value gets from
    // them on average Σ log2(ℓ)/(ℓ − 1) bits (with prime powers), allowed for below.
    if (l < 32) {
      first_sieved_ = i + 1;
      allowance += std::log2(static_cast<double>(l)) / (l - 1.0);
    }
  }
  small_prime_allowance_ = static_cast<int>(std::ceil(allowance));
}

std::uint32_t LinearSieve::chunk_count() const {
  return (params_.width + params_.lines_per_chunk - 1) / params_.lines_per_chunk;
}

std::vector<SieveRelation> LinearSieve::sieve_chunk(std::uint32_t chunk, SieveWork& work) const {
  const std::uint32_t width = params_.width;
  const std::uint32_t c1_lo = chunk * params_.lines_per_chunk;
  const std::uint32_t c1_hi = std::min(width, c1_lo + params_.lines_per_chunk);
  std::vector<SieveRelation> relations;
  if (c1_lo >= c1_hi) return relations;
  const std::uint32_t lines = c1_hi - c1_lo;
  const std::size_t np = primes_.size();
  constexpr std::uint32_t no_root = ~std::uint32_t{0};

  // Roots c2 ≡ p·(H + c1)^{-1} − H (mod ℓ) for every line of the chunk, by one
  // batched inversion per prime (Montgomery's trick) instead of one per line.
  std::vector<std::uint32_t> roots(static_cast<std::size_t>(lines) * np);
  std::vector<std::uint32_t> prefix(lines);
  for (std::size_t i = 0; i < np; ++i) {
    const std::uint32_t l = primes_[i];
    const std::uint64_t h = h_mod_[i];
    std::uint64_t acc = 1;
    for (std::uint32_t k = 0; k < lines; ++k) {
      std::uint64_t v = (h + c1_lo + k) % l;
      if (v == 0) v = 1;
      acc = acc * v % l;
      prefix[k] = static_cast<std::uint32_t>(acc);
    }
    std::uint64_t inv = inverse_mod(static_cast<std::uint32_t>(acc), l);
    for (std::uint32_t k = lines; k-- > 0;) {
      std::uint64_t v = (h + c1_lo + k) % l;
      const bool zero = v == 0;
      if (zero) v = 1;
      const std::uint64_t inv_k = k == 0 ? inv : inv * prefix[k - 1] % l;
      inv = inv * v % l;
      roots[static_cast<std::size_t>(k) * np + i] =
          zero ? no_root : static_cast<std::uint32_t>((p_mod_[i] * inv_k % l + l - h) % l);
    }
  }
  work.roots += static_cast<std::uint64_t>(lines) * np;

  const int lp_bits = 64 - __builtin_clzll(params_.large_prime_bound);
  const int slack = lp_bits + small_prime_allowance_ + 2;
  std::vector<std::uint8_t> sieve(width);
  std::vector<std::int32_t> survivor_of(width, -1);
  std::vector<std::uint32_t> survivors;
  std::vector<std::vector<std::uint32_t>> hits;  // factor-base indices per survivor
  for (std::uint32_t c1 = c1_lo; c1 < c1_hi; ++c1) {
    const std::uint32_t len = width - c1;
    const std::uint32_t* line_roots = &roots[static_cast<std::size_t>(c1 - c1_lo) * np];
    std::memset(sieve.data(), 0, len);
    for (std::size_t i = first_sieved_; i < np; ++i) {
      const std::uint32_t r = line_roots[i];
      if (r == no_root) continue;
      const std::uint32_t l = primes_[i];
      const std::uint8_t lg = logs_[i];
      for (std::uint32_t j = (r + l - c1 % l) % l; j < len; j += l) sieve[j] += lg;
    }
    work.cells += len;
    // The value grows with c2: one threshold per block of 256, from the block's start.
    survivors.clear();
    const uint128 base = j_ + static_cast<uint128>(c1) * h_;
    const uint128 step = h_ + c1;
    for (std::uint32_t j0 = 0; j0 < len; j0 += 256) {
      const uint128 value = base + static_cast<uint128>(c1 + j0) * step;
      const int target = std::max(0, bits128(value) - slack);
      const std::uint32_t j1 = std::min(len, j0 + 256);
      for (std::uint32_t j = j0; j < j1; ++j) {
        if (sieve[j] >= target) survivors.push_back(j);
      }
    }
    if (survivors.empty()) continue;
    work.survivors += survivors.size();
    hits.assign(survivors.size(), {});
    for (std::size_t s = 0; s < survivors.size(); ++s) {
      survivor_of[survivors[s]] = static_cast<std::int32_t>(s);
    }
    for (std::size_t i = first_sieved_; i < np; ++i) {
      const std::uint32_t r = line_roots[i];
      if (r == no_root) continue;
      const std::uint32_t l = primes_[i];
      for (std::uint32_t j = (r + l - c1 % l) % l; j < len; j += l) {
        if (survivor_of[j] >= 0) hits[survivor_of[j]].push_back(static_cast<std::uint32_t>(i));
      }
    }
    work.cells += len;
    for (std::size_t s = 0; s < survivors.size(); ++s) {
      const std::uint32_t j = survivors[s];
      survivor_of[j] = -1;
      const std::uint32_t c2 = c1 + j;
      uint128 value = base + static_cast<uint128>(c2) * step;
      SieveRelation rel;
      rel.c1 = c1;
      rel.c2 = c2;
      auto divide_out = [&](std::uint32_t l) {
        std::int32_t e = 0;
        while (value % l == 0) {
          value /= l;
          ++e;
        }
        if (e > 0) rel.factors.emplace_back(l, e);
      };
      for (std::size_t i = 0; i < first_sieved_; ++i) divide_out(primes_[i]);
      for (const std::uint32_t i : hits[s]) divide_out(primes_[i]);
      if (value != 1) {
        if (value > params_.large_prime_bound) continue;
        rel.factors.emplace_back(static_cast<std::uint64_t>(value), 1);
      }
      relations.push_back(std::move(rel));
    }
  }
  return relations;
}

}  // namespace pqrl::dlp::detail
