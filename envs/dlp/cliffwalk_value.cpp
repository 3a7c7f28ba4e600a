#include "pqrl/envs/dlp/cliffwalk_value.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>

#include <stdexcept>

#include "pqrl/envs/dlp/concept_env.hpp"

namespace pqrl::envs {

namespace {

void check_probabilities(std::span<const double> pi, const char* who) {
  if (pi.empty()) throw std::invalid_argument(fmt::format("{}: no states", who));
  for (std::size_t i = 0; i < pi.size(); ++i) {
    if (!(pi[i] >= 0.0 && pi[i] <= 1.0)) {
      throw std::invalid_argument(fmt::format("{}: pi({}) = {} outside [0, 1]", who, i + 1, pi[i]));
    }
  }
}

void check_discount(double gamma, double delta, const char* who) {
  check_unit_interval(who, "gamma", gamma);
  check_unit_interval(who, "delta", delta);
  if (gamma >= 1.0)
    throw std::invalid_argument(
        fmt::format("{}: gamma {} must be < 1 for a finite linear system", who, gamma));
}

double mean(std::span<const double> v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

double cliffwalk_random_value(double gamma) {
  check_unit_interval("cliffwalk_random_value", "gamma", gamma);
  return -1.0 / (2.0 - gamma);
}

double cliffwalk_upper_bound(double accuracy, double gamma, double delta) {
  const char* who = "cliffwalk_upper_bound";
  check_unit_interval(who, "accuracy", accuracy);
  check_unit_interval(who, "gamma", gamma);
  check_unit_interval(who, "delta", delta);
  const double denominator = 1.0 - accuracy * gamma * delta;
  if (denominator <= 0.0) {
    throw std::domain_error(fmt::format("{}: Acc*gamma*delta = 1 (accuracy {}, gamma {}, delta {})",
                                        who, accuracy, gamma, delta));
  }
  return (accuracy - 1.0) / denominator;
}

double cliffwalk_lower_bound(double accuracy, double gamma) {
  const char* who = "cliffwalk_lower_bound";
  check_unit_interval(who, "accuracy", accuracy);
  check_unit_interval(who, "gamma", gamma);
  if (gamma >= 1.0)
    throw std::invalid_argument(fmt::format("{}: gamma {} must be < 1", who, gamma));
  return (accuracy - 1.0) / (1.0 - gamma);
}

double cliffwalk_hardness_gap(double x, double delta, double gamma) {
  const char* who = "cliffwalk_hardness_gap";
  check_unit_interval(who, "x", x);
  check_unit_interval(who, "delta", delta);
  check_unit_interval(who, "gamma", gamma);
  if (x == 1.0 && delta == 1.0 && gamma == 1.0)
    throw std::domain_error(fmt::format("{}: undefined at (1, 1, 1)", who));
  return (x - 1.0) / (1.0 - delta * gamma * x) + 1.0 / (2.0 - gamma);
}

CliffwalkValues cliffwalk_exact_values(std::span<const double> pi, double gamma, double delta) {
  const char* who = "cliffwalk_exact_values";
  check_probabilities(pi, who);
  check_discount(gamma, delta, who);
  const std::size_t n = pi.size();
  // V_i = a_i V_{i+1} + b_i m + c_i with m = mean V. Write V_i = α_i + β_i m.
  auto a = [&](std::size_t i) { return pi[i] * gamma * (1.0 - delta); };
  auto b = [&](std::size_t i) { return pi[i] * gamma * delta; };
  auto c = [&](std::size_t i) { return -(1.0 - pi[i]); };
  // Unroll the cycle from V_0: V_0 = Σ_j (Π_{l<j} a_l)(b_j m + c_j) + (Π_l a_l) V_0.
  double prod = 1.0, c0 = 0.0, b0 = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    c0 += prod * c(j);
    b0 += prod * b(j);
    prod *= a(j);
  }
  std::vector<double> alpha(n), beta(n);
  alpha[0] = c0 / (1.0 - prod);
  beta[0] = b0 / (1.0 - prod);
  for (std::size_t i = n; i-- > 1;) {
    const std::size_t next = (i + 1) % n;
    alpha[i] = a(i) * alpha[next] + c(i);
    beta[i] = a(i) * beta[next] + b(i);
  }
  const double m = mean(alpha) / (1.0 - mean(beta));
  CliffwalkValues result;
  result.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.values[i] = alpha[i] + beta[i] * m;
  result.initial_value = mean(result.values);
  result.accuracy = mean(pi);
  return result;
}

CliffwalkValues cliffwalk_exact_values_dense(std::span<const double> pi, double gamma,
                                             double delta) {
  const char* who = "cliffwalk_exact_values_dense";
  check_probabilities(pi, who);
  check_discount(gamma, delta, who);
  const auto n = static_cast<Eigen::Index>(pi.size());
  if (n > 4096) throw std::invalid_argument(fmt::format("{}: {} states > 4096", who, n));
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double p = pi[static_cast<std::size_t>(i)];
    A(i, (i + 1) % n) -= p * gamma * (1.0 - delta);
    for (Eigen::Index j = 0; j < n; ++j) A(i, j) -= p * gamma * delta / static_cast<double>(n);
    rhs(i) = p - 1.0;
  }
  const Eigen::VectorXd v = A.partialPivLu().solve(rhs);
  CliffwalkValues result;
  result.values.assign(v.data(), v.data() + n);
  result.initial_value = v.mean();
  result.accuracy = mean(pi);
  return result;
}

std::vector<int> all_labels(const dlp::Concept& target) {
  const dlp::BigInt& p = target.group().p();
  if (NTL::NumBits(p) > 26) {
    throw std::invalid_argument(
        fmt::format("all_labels: p = {} too large (p < 2^26)", dlp::to_string(p)));
  }
  const std::uint64_t pw = dlp::to_u64(p);
  const std::uint64_t g = dlp::to_u64(target.g());
  const std::uint64_t s = dlp::to_u64(target.s());
  const std::uint64_t order = pw - 1;
  std::vector<int> labels(order, 0);
  std::uint64_t x = 1;
  for (std::uint64_t y = 0; y < order; ++y) {
    // f_s: +1 iff (y − s) mod (p−1) < (p−1)/2 (the same convention as dlp::Concept).
    const std::uint64_t offset = (y + order - s) % order;
    labels[x - 1] = offset < order / 2 ? +1 : -1;
    x = x * g % pw;
  }
  return labels;
}

}  // namespace pqrl::envs
