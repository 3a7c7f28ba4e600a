#pragma once
/// \file
/// The project's random-number primitives, at the bottom of the module graph so that
/// every module draws from the same generator. Standard engines are portable
/// but standard distributions are not, so all samplers below are our own: the
/// same seed gives the same numbers on every platform and compiler.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

namespace pqrl {

/// One step of splitmix64: advances `state` and returns a well-mixed 64-bit word.
constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// 64-bit FNV-1a of a text: stable across platforms and compilers, so it can name seed
/// streams and settings hashes that are written into result files.
constexpr std::uint64_t fnv1a(std::string_view text) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// Child seed of `parent` for stream `stream`: splitmix64 of both, so children of
/// one parent are independent and reproducible. Experiments log every child seed.
constexpr std::uint64_t derive_seed(std::uint64_t parent, std::uint64_t stream) noexcept {
  std::uint64_t s = parent;
  std::uint64_t a = splitmix64(s);
  std::uint64_t t = a ^ (stream * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
  return splitmix64(t);
}

/// xoshiro256** generator (Blackman & Vigna). Satisfies UniformRandomBitGenerator.
/// Its full state is four words, so checkpoints can save and restore it exactly.
class Rng {
 public:
  using result_type = std::uint64_t;

  /// Seeds the four state words from splitmix64(seed).
  explicit Rng(std::uint64_t seed) noexcept;

  /// Restores a generator from a saved state(); throws std::invalid_argument for the all-zero
  /// state.
  static Rng from_state(const std::array<std::uint64_t, 4>& state);

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return ~std::uint64_t{0}; }

  /// Next 64 random bits.
  result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// The full state, for checkpoints.
  const std::array<std::uint64_t, 4>& state() const noexcept { return s_; }

  friend bool operator==(const Rng&, const Rng&) = default;

 private:
  Rng() = default;
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  std::array<std::uint64_t, 4> s_{};
};

/// Uniform integer in [0, n) without modulo bias (Lemire's method); throws
/// std::invalid_argument when n == 0.
std::uint64_t uniform_below(Rng& rng, std::uint64_t n);

/// Uniform double in [0, 1) with 53 random bits.
inline double uniform01(Rng& rng) noexcept { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform double in [low, high).
inline double uniform(Rng& rng, double low, double high) noexcept {
  return low + (high - low) * uniform01(rng);
}

/// Standard normal draw by the Box–Muller transform (one draw per call, no cache,
/// so the stream position depends only on the number of calls).
double standard_normal(Rng& rng) noexcept;

/// Bernoulli(p) draw; p outside [0, 1] is clamped.
inline bool bernoulli(Rng& rng, double p) noexcept { return uniform01(rng) < p; }

/// Index drawn from the categorical distribution `probabilities` (non-negative,
/// summing to about 1; the last index absorbs rounding). Throws
/// std::invalid_argument when the span is empty.
int sample_categorical(Rng& rng, std::span<const double> probabilities);

}  // namespace pqrl
