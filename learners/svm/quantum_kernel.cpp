#include "pqrl/learners/svm/quantum_kernel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "pqrl/learners/svm/binomial.hpp"
#include "pqrl/learners/svm/geometry.hpp"

namespace pqrl::learners::svm {

using dlp::BigInt;

FeatureStates::FeatureStates(const SimulationOracle& oracle, const std::vector<BigInt>& xs, long k,
                             OverlapEngine engine)
    : engine_(engine), size_(xs.size()), k_(k), order_(oracle.group().order()) {
  const QsvmGeometry geometry(order_, k);  // checks k against p − 1
  for (const BigInt& x : xs) oracle.group().check_element(x, "quantum kernel", "x");
  if (engine_ == OverlapEngine::analytic) {
    logs_.reserve(xs.size());
    for (const BigInt& x : xs) logs_.push_back(oracle.log(x));
    words_ = NTL::NumBits(order_) <= 62;
    if (words_) {
      order64_ = dlp::to_u64(order_);
      length64_ = std::uint64_t{1} << k;  // 2^k ≤ (p − 1)/2 < 2^61
      for (const BigInt& l : logs_) logs64_.push_back(dlp::to_u64(l));
      by_log_.resize(xs.size());
      std::iota(by_log_.begin(), by_log_.end(), std::size_t{0});
      std::sort(by_log_.begin(), by_log_.end(),
                [&](std::size_t a, std::size_t b) { return logs64_[a] < logs64_[b]; });
    }
  } else {
    const StateVectorEngine sv(oracle.group().p(), oracle.g(), k);
    states_.reserve(xs.size());
    for (const BigInt& x : xs) states_.push_back(sv.feature_state(x));
  }
}

double FeatureStates::overlap(std::size_t i, std::size_t j) const { return overlap(i, *this, j); }

double FeatureStates::overlap(std::size_t i, const FeatureStates& other, std::size_t j) const {
  if (engine_ == OverlapEngine::statevector) {
    const double amplitude = inner_product(states_[i], other.states_[j]);
    return amplitude * amplitude;
  }
  if (words_ && other.words_) {
    const std::uint64_t w =
        cyclic_intersection(logs64_[i], length64_, other.logs64_[j], length64_, order64_);
    const double ratio = std::ldexp(static_cast<double>(w), static_cast<int>(-k_));
    return ratio * ratio;
  }
  const BigInt length = NTL::power2_ZZ(k_);
  const BigInt I = cyclic_intersection(logs_[i], length, other.logs_[j], length, order_);
  if (NTL::IsZero(I)) return 0.0;
  // (|I|/2^k)² from the top bits of |I|, exact to rounding for any k.
  const long bits = NTL::NumBits(I);
  const long shift = bits > 60 ? bits - 60 : 0;
  const double ratio = std::ldexp(NTL::conv<double>(I >> shift), static_cast<int>(shift - k_));
  return ratio * ratio;
}

std::vector<std::size_t> FeatureStates::candidates(const FeatureStates& other,
                                                   std::size_t j) const {
  std::vector<std::size_t> out;
  if (!(words_ && other.words_)) {
    out.resize(size_);
    std::iota(out.begin(), out.end(), std::size_t{0});
    return out;
  }
  // Logs a with (a − b) mod N < 2^k or (b − a) mod N < 2^k: the cyclic window
  // (b − 2^k, b + 2^k) of the sorted logs, in at most two pieces.
  const std::uint64_t b = other.logs64_[j];
  const std::uint64_t width = 2 * length64_ - 1;  // < N
  const std::uint64_t start =
      b >= length64_ - 1 ? b - (length64_ - 1) : b + order64_ - (length64_ - 1);
  auto lower = [&](std::uint64_t v) {
    return static_cast<std::size_t>(
        std::lower_bound(by_log_.begin(), by_log_.end(), v,
                         [&](std::size_t i, std::uint64_t x) { return logs64_[i] < x; }) -
        by_log_.begin());
  };
  auto take = [&](std::uint64_t from, std::uint64_t to) {  // logs in [from, to)
    for (std::size_t u = lower(from); u < by_log_.size() && logs64_[by_log_[u]] < to; ++u)
      out.push_back(by_log_[u]);
  };
  if (start + width <= order64_) {
    take(start, start + width);
  } else {
    take(start, order64_);
    take(0, start + width - order64_);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double estimate_kernel_entry(double q, std::uint64_t shots, Rng& rng) {
  if (shots == 0) return q;
  // Rounding can put an exact overlap a few ulps outside [0, 1].
  const double clamped = q < 0.0 ? 0.0 : (q > 1.0 ? 1.0 : q);
  return static_cast<double>(sample_binomial(rng, shots, clamped)) / static_cast<double>(shots);
}

GramEstimate estimate_gram(const FeatureStates& states, std::uint64_t shots, std::uint64_t seed) {
  const std::size_t n = states.size();
  GramEstimate out;
  out.exact = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  out.estimated = out.exact;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double q = states.overlap(i, j);
      Rng rng(derive_seed(seed, i * n + j));
      const double e = estimate_kernel_entry(q, shots, rng);
      const auto a = static_cast<Eigen::Index>(i), b = static_cast<Eigen::Index>(j);
      out.exact(a, b) = out.exact(b, a) = q;
      out.estimated(a, b) = out.estimated(b, a) = e;
    }
  }
  out.cost.state_evolutions = n;
  out.cost.kernel_entries = n * (n - 1) / 2;
  out.cost.shots = shots * out.cost.kernel_entries;
  return out;
}

QuantumKernelSvm::QuantumKernelSvm(const SimulationOracle& oracle,
                                   const std::vector<TrainingPoint>& points,
                                   QuantumKernelConfig config)
    : oracle_(&oracle), config_(std::move(config)) {
  if (points.empty()) throw std::invalid_argument("quantum kernel SVM: empty training set");
  std::vector<BigInt> xs;
  std::vector<int> labels;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].label != 1 && points[i].label != -1) {
      throw std::invalid_argument(fmt::format(
          "quantum kernel SVM: label {} of point {} is neither +1 nor -1", points[i].label, i));
    }
    xs.push_back(points[i].x);
    labels.push_back(points[i].label);
  }
  const FeatureStates states(oracle, xs, config_.k, config_.engine);
  const GramEstimate gram = estimate_gram(states, config_.shots, config_.seed);
  training_cost_ = gram.cost;
  repair_ = repair_psd(gram.estimated, config_.repair);
  solution_ = train_smo(repair_.gram, labels, config_.smo);
  std::vector<BigInt> support;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double a = solution_.alpha[static_cast<Eigen::Index>(i)];
    if (a > 0.0) {
      support.push_back(xs[i]);
      support_weight_.push_back(a * labels[i]);
    }
  }
  support_x_ = support;
  support_states_ = FeatureStates(oracle, support, config_.k, config_.engine);
  // Training accuracy on the matrix SMO saw.
  const Eigen::Index n = repair_.gram.rows();
  Eigen::VectorXd ya(n);
  for (Eigen::Index i = 0; i < n; ++i)
    ya[i] = solution_.alpha[i] * labels[static_cast<std::size_t>(i)];
  const Eigen::VectorXd f = repair_.gram * ya;
  long correct = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    correct += ((f[i] + solution_.bias >= 0.0) ? 1 : -1) == labels[static_cast<std::size_t>(i)];
  training_accuracy_ = static_cast<double>(correct) / static_cast<double>(n);
}

double QuantumKernelSvm::decision(const BigInt& x, Rng* rng) const {
  const FeatureStates probe(*oracle_, {x}, config_.k, config_.engine);  // one evolution
  double f = solution_.bias;
  for (const std::size_t i : support_states_.candidates(probe, 0)) {
    const double q = support_states_.overlap(i, probe, 0);
    f += support_weight_[i] * (rng ? estimate_kernel_entry(q, config_.shots, *rng) : q);
  }
  return f;
}

double QuantumKernelSvm::decision_value(const BigInt& x, Rng& rng) const {
  return decision(x, &rng);
}

int QuantumKernelSvm::predict(const BigInt& x, Rng& rng) const {
  return decision(x, &rng) >= 0.0 ? +1 : -1;
}

int QuantumKernelSvm::predict_noiseless(const BigInt& x) const {
  return decision(x, nullptr) >= 0.0 ? +1 : -1;
}

KernelCost QuantumKernelSvm::prediction_cost() const {
  KernelCost c;
  c.state_evolutions = 1;
  c.kernel_entries = support_x_.size();
  c.shots = config_.shots * c.kernel_entries;
  return c;
}

}  // namespace pqrl::learners::svm
