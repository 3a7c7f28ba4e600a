#include "pqrl/learners/svm/argmin_training.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>

#include "pqrl/core/parallel.hpp"
#include "pqrl/learners/svm/geometry.hpp"
#include "pqrl/learners/svm/state_vector_engine.hpp"

namespace pqrl::learners::svm {

using dlp::BigInt;

std::string to_string(OverlapEngine engine) {
  return engine == OverlapEngine::analytic ? "analytic" : "statevector";
}

OverlapEngine parse_overlap_engine(const std::string& text) {
  if (text == "analytic") return OverlapEngine::analytic;
  if (text == "statevector") return OverlapEngine::statevector;
  throw std::invalid_argument(
      fmt::format("parse_overlap_engine: engine '{}' is not analytic or statevector", text));
}

namespace {

// Word-size helpers so one kernel serves N < 2^63 (machine words) and any N (BigInt).
std::uint64_t word_of(const BigInt& v, std::uint64_t*) { return dlp::to_u64(v); }
BigInt word_of(const BigInt& v, BigInt*) { return v; }
BigInt big_of(std::uint64_t v) { return dlp::from_u64(v); }
const BigInt& big_of(const BigInt& v) { return v; }

// Pr[h̃ = +1] per |I|, memoised per thread (the law depends on |I| only).
template <class Word>
class ProbabilityCache {
 public:
  explicit ProbabilityCache(const NoisyDecision& decision)
      : decision_(decision),
        negative_up_to_(clamped(decision.certain_negative_up_to())),
        positive_from_(clamped(decision.certain_positive_from())),
        has_negative_(decision.certain_negative_up_to() >= 0) {}
  const std::optional<double>& get(const Word& intersection) {
    if (has_negative_ && intersection <= negative_up_to_) return zero_;
    if (intersection >= positive_from_) return one_;
    auto it = cache_.find(intersection);
    if (it == cache_.end())
      it = cache_.emplace(intersection, decision_.probability_positive(big_of(intersection))).first;
    return it->second;
  }
  // The adversarial law: Pr[h̃ = +1 | |I|, label], memoised for both labels.
  const std::optional<double>& get(const Word& intersection, int label) {
    auto it = labelled_.find(intersection);
    if (it == labelled_.end()) {
      const BigInt big = big_of(intersection);
      it = labelled_
               .emplace(
                   intersection,
                   std::array<std::optional<double>, 2>{decision_.probability_positive(big, -1),
                                                        decision_.probability_positive(big, +1)})
               .first;
    }
    return it->second[label > 0 ? 1 : 0];
  }

 private:
  // Thresholds as Words: −1 and 2^k + 1 never occur as |I|, so clamp them into range.
  static Word clamped(const BigInt& v) {
    if (v < 0) return word_of(BigInt(0), static_cast<Word*>(nullptr));
    return word_of(v, static_cast<Word*>(nullptr));
  }
  const NoisyDecision& decision_;
  Word negative_up_to_;
  Word positive_from_;
  bool has_negative_;
  std::optional<double> zero_ = 0.0;
  std::optional<double> one_ = 1.0;
  // Machine words hash; big integers (only above 2^62) use an ordered map.
  std::conditional_t<std::is_same_v<Word, std::uint64_t>,
                     std::unordered_map<Word, std::optional<double>>,
                     std::map<Word, std::optional<double>>>
      cache_;
  std::conditional_t<std::is_same_v<Word, std::uint64_t>,
                     std::unordered_map<Word, std::array<std::optional<double>, 2>>,
                     std::map<Word, std::array<std::optional<double>, 2>>>
      labelled_;
};

template <class Word>
int decide(const NoisyDecision& decision, const Word& intersection, const std::optional<double>& p,
           Rng& rng) {
  if (p) return NoisyDecision::draw(*p, rng);
  return decision.decide(big_of(intersection), std::nullopt, rng);
}

// The analytic engine over sorted logs (see the file comment of the header).
template <class Word>
class AnalyticKernel {
 public:
  AnalyticKernel(const QsvmGeometry& geometry, const NoisyDecision& decision,
                 std::vector<Word> logs, const std::vector<int>& labels)
      : decision_(decision), labels_(labels), logs_(std::move(logs)) {
    N_ = word_of(geometry.order(), static_cast<Word*>(nullptr));
    half_ = word_of(geometry.half(), static_cast<Word*>(nullptr));
    len_ = word_of(geometry.feature_length(), static_cast<Word*>(nullptr));
    const std::size_t m = logs_.size();
    perm_.resize(m);
    std::iota(perm_.begin(), perm_.end(), std::size_t{0});
    std::stable_sort(perm_.begin(), perm_.end(),
                     [&](std::size_t a, std::size_t b) { return logs_[a] < logs_[b]; });
    sorted_.resize(m);
    rank_.resize(m);
    negatives_.assign(m + 1, 0);
    for (std::size_t q = 0; q < m; ++q) {
      sorted_[q] = logs_[perm_[q]];
      rank_[perm_[q]] = q;
      negatives_[q + 1] = negatives_[q] + (labels_[perm_[q]] < 0 ? 1 : 0);
    }
    const auto& pf = decision_.probability_full();
    const auto& pz = decision_.probability_zero();
    deterministic_ = pf && pz && (*pf == 0.0 || *pf == 1.0) && (*pz == 0.0 || *pz == 1.0);
    adversarial_ = decision_.model().kind == NoiseKind::adversarial;
  }

  std::size_t mistakes(std::size_t j, Rng& rng, ProbabilityCache<Word>& cache) const {
    const std::size_t m = sorted_.size();
    const Word& b = logs_[j];
    const std::size_t base = lower(b);
    // Points sorted by d = (a - b) mod N are the sorted logs rotated to start at base.
    const std::size_t c_full = count_up_to(b, base, half_ - len_);  // d ≤ N/2 − 2^k: |I| = 2^k
    const std::size_t c_dec = count_up_to(b, base, half_ - 1);      // then |I| = N/2 − d
    const std::size_t c_zero =
        count_up_to(b, base, N_ - len_);  // then |I| = 0, then |I| = d − (N − 2^k)
    std::size_t errors = 0;
    if (adversarial_) {
      // The law depends on the label as well as |I|: every pair, in index order.
      Rng local = rng;
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t u = rank_[i] >= base ? rank_[i] - base : rank_[i] + m - base;
        const Word I = u < c_full                   ? len_
                       : (u >= c_dec && u < c_zero) ? Word(0)
                                                    : partial_intersection(logs_[i], b);
        if (decide(decision_, I, cache.get(I, labels_[i]), local) != labels_[i]) ++errors;
      }
      rng = local;
      return errors;
    }
    if (deterministic_) {
      const bool full_positive = *decision_.probability_full() == 1.0;
      const bool zero_positive = *decision_.probability_zero() == 1.0;
      const std::size_t neg_full = negatives_in(base, 0, c_full);
      const std::size_t neg_zero = negatives_in(base, c_dec, c_zero);
      errors += full_positive ? neg_full : (c_full - neg_full);
      errors += zero_positive ? neg_zero : (c_zero - c_dec - neg_zero);
      boundary_.clear();
      for (std::size_t u = c_full; u < c_dec; ++u) boundary_.push_back(perm_[(base + u) % m]);
      for (std::size_t u = c_zero; u < m; ++u) boundary_.push_back(perm_[(base + u) % m]);
      std::sort(boundary_.begin(), boundary_.end());
      for (std::size_t i : boundary_) {
        const Word I = partial_intersection(logs_[i], b);
        if (decide(decision_, I, cache.get(I), rng) != labels_[i]) ++errors;
      }
      return errors;
    }
    // A local copy of the generator keeps its state in registers in this hot loop.
    Rng local = rng;
    const std::optional<double>& p_full = decision_.probability_full();
    const std::optional<double>& p_zero = decision_.probability_zero();
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t u = rank_[i] >= base ? rank_[i] - base : rank_[i] + m - base;
      int label;
      if (u < c_full) {
        label = decide(decision_, len_, p_full, local);
      } else if (u >= c_dec && u < c_zero) {
        label = decide(decision_, Word(0), p_zero, local);
      } else {
        const Word I = partial_intersection(logs_[i], b);
        label = decide(decision_, I, cache.get(I), local);
      }
      if (label != labels_[i]) ++errors;
    }
    rng = local;
    return errors;
  }

 private:
  std::size_t lower(const Word& v) const {
    return static_cast<std::size_t>(std::lower_bound(sorted_.begin(), sorted_.end(), v) -
                                    sorted_.begin());
  }
  // Number of points with (a - b) mod N ≤ D, D ∈ [0, N).
  std::size_t count_up_to(const Word& b, std::size_t base, const Word& D) const {
    const Word hi = b + D + 1;  // ≤ 2N − 1
    if (hi <= N_) return lower(hi) - base;
    return (sorted_.size() - base) + lower(hi - N_);
  }
  // Labels −1 among d-ordered positions [u, v).
  std::size_t negatives_in(std::size_t base, std::size_t u, std::size_t v) const {
    if (v <= u) return 0;
    const std::size_t m = sorted_.size();
    const std::size_t start = (base + u) % m;
    const std::size_t length = v - u;
    if (start + length <= m) return negatives_[start + length] - negatives_[start];
    return (negatives_[m] - negatives_[start]) + negatives_[start + length - m];
  }
  // |I| for a point outside the full and zero regions.
  Word partial_intersection(const Word& a, const Word& b) const {
    const Word d = a >= b ? Word(a - b) : Word(a + N_ - b);
    if (d < half_) return half_ - d;
    return d - (N_ - len_);
  }

  const NoisyDecision& decision_;
  const std::vector<int>& labels_;
  std::vector<Word> logs_;
  std::vector<Word> sorted_;
  std::vector<std::size_t> perm_;
  std::vector<std::size_t> rank_;
  std::vector<std::size_t> negatives_;
  Word N_{}, half_{}, len_{};
  bool deterministic_ = false;
  bool adversarial_ = false;
  static thread_local std::vector<std::size_t> boundary_;
};

template <class Word>
thread_local std::vector<std::size_t> AnalyticKernel<Word>::boundary_;

// Runs `mistakes(j, rng, cache)` for every candidate over `threads` threads.
template <class Word, class Fn>
std::vector<std::size_t> for_all_candidates(std::size_t m, int threads, std::uint64_t seed,
                                            const NoisyDecision& decision, Fn&& mistakes) {
  std::vector<std::size_t> result(m, 0);
  std::vector<ProbabilityCache<Word>> caches;
  const int workers = worker_count(m, threads);
  caches.reserve(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) caches.emplace_back(decision);
  parallel_for(m, threads, [&](std::size_t j, int w) {
    Rng rng(derive_seed(seed, j));
    result[j] = mistakes(j, rng, caches[static_cast<std::size_t>(w)]);
  });
  return result;
}

}  // namespace

ArgminResult train_argmin(const SimulationOracle& oracle, const std::vector<TrainingPoint>& points,
                          const ArgminConfig& config) {
  if (points.empty()) throw std::invalid_argument("argmin training: empty training set");
  if (config.threads < 1) {
    throw std::invalid_argument(fmt::format("argmin training: threads {} < 1", config.threads));
  }
  const dlp::Group& group = oracle.group();
  std::vector<int> labels(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].label != 1 && points[i].label != -1) {
      throw std::invalid_argument(fmt::format(
          "argmin training: label {} of point {} is neither +1 nor -1", points[i].label, i));
    }
    group.check_element(points[i].x, "argmin training", "x");
    labels[i] = points[i].label;
  }
  const QsvmGeometry geometry(group.order(), config.k);
  const NoisyDecision decision(geometry, config.noise);
  const std::size_t m = points.size();

  std::vector<std::size_t> errors;
  if (config.engine == OverlapEngine::statevector) {
    const StateVectorEngine engine(group.p(), oracle.g(), config.k);
    std::vector<std::uint64_t> xs(m);
    for (std::size_t i = 0; i < m; ++i) xs[i] = dlp::to_u64(points[i].x);
    errors = for_all_candidates<std::uint64_t>(
        m, config.threads, config.seed, decision,
        [&](std::size_t j, Rng& rng, ProbabilityCache<std::uint64_t>& cache) {
          const std::vector<bool> support = engine.variational_support(xs[j]);
          const bool adversarial = config.noise.kind == NoiseKind::adversarial;
          std::size_t e = 0;
          for (std::size_t i = 0; i < m; ++i) {
            const std::uint64_t I = engine.common_support(xs[i], support);
            const auto& p = adversarial ? cache.get(I, labels[i]) : cache.get(I);
            if (decide(decision, I, p, rng) != labels[i]) ++e;
          }
          return e;
        });
  } else if (NTL::NumBits(group.order()) <= 62) {
    std::vector<std::uint64_t> logs(m);
    for (std::size_t i = 0; i < m; ++i) logs[i] = dlp::to_u64(oracle.log(points[i].x));
    const AnalyticKernel<std::uint64_t> kernel(geometry, decision, std::move(logs), labels);
    errors = for_all_candidates<std::uint64_t>(
        m, config.threads, config.seed, decision,
        [&](std::size_t j, Rng& rng, ProbabilityCache<std::uint64_t>& cache) {
          return kernel.mistakes(j, rng, cache);
        });
  } else {
    std::vector<BigInt> logs(m);
    for (std::size_t i = 0; i < m; ++i) logs[i] = oracle.log(points[i].x);
    const AnalyticKernel<BigInt> kernel(geometry, decision, std::move(logs), labels);
    errors =
        for_all_candidates<BigInt>(m, config.threads, config.seed, decision,
                                   [&](std::size_t j, Rng& rng, ProbabilityCache<BigInt>& cache) {
                                     return kernel.mistakes(j, rng, cache);
                                   });
  }

  ArgminResult result;
  result.index =
      static_cast<std::size_t>(std::min_element(errors.begin(), errors.end()) - errors.begin());
  result.g_s_prime = points[result.index].x;
  result.s_prime = oracle.log(result.g_s_prime);
  result.loss = static_cast<double>(errors[result.index]) / static_cast<double>(m);
  if (config.keep_losses) {
    result.losses.resize(m);
    for (std::size_t j = 0; j < m; ++j)
      result.losses[j] = static_cast<double>(errors[j]) / static_cast<double>(m);
  }
  return result;
}

QuantumSvmClassifier::QuantumSvmClassifier(const SimulationOracle& oracle, long k, BigInt s_prime,
                                           NoiseModel noise)
    : oracle_(&oracle),
      s_prime_(std::move(s_prime)),
      decision_(QsvmGeometry(oracle.group().order(), k), noise) {}

int QuantumSvmClassifier::predict(const BigInt& x, Rng& rng) const {
  return decision_.decide(decision_.geometry().intersection(oracle_->log(x), s_prime_), rng);
}

int QuantumSvmClassifier::predict(const BigInt& x, int true_label, Rng& rng) const {
  return decision_.decide(decision_.geometry().intersection(oracle_->log(x), s_prime_), true_label,
                          rng);
}

int QuantumSvmClassifier::predict_noiseless(const BigInt& x) const {
  return decision_.geometry().noiseless_label(oracle_->log(x), s_prime_);
}

}  // namespace pqrl::learners::svm
