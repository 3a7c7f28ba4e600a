#include "pqrl/learners/agents/boosting.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pqrl::learners::agents {

namespace {

constexpr int max_votes = 100001;

void check_domain(const char* who, double p, double delta_prime) {
  if (!(p > 0.5 && p <= 1.0) || !(delta_prime > 0.0 && delta_prime < 1.0)) {
    throw std::invalid_argument(
        fmt::format("{}: success probability {} must be in (1/2, 1] and delta' {} in (0, 1)", who,
                    p, delta_prime));
  }
}

}  // namespace

double majority_failure_probability(int votes, double p) {
  if (votes < 1 || votes % 2 == 0 || !(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument(fmt::format(
        "majority failure probability: votes {} must be odd and >= 1, p {} in [0, 1]", votes, p));
  }
  if (p == 1.0) return 0.0;
  if (p == 0.0) return 1.0;
  // Σ_{j ≤ (M−1)/2} C(M, j) p^j (1−p)^(M−j), each term in log space (M up to 10^5),
  // from the previous one (lgamma is not thread-safe in glibc).
  const double lp = std::log(p), lq = std::log1p(-p);
  double log_term = votes * lq;  // j = 0
  double sum = 0.0;
  for (int j = 0; j <= (votes - 1) / 2; ++j) {
    sum += std::exp(log_term);
    log_term += std::log(static_cast<double>(votes - j)) - std::log(j + 1.0) + lp - lq;
  }
  return std::min(1.0, sum);
}

int boosting_votes(double p, double delta_prime) {
  check_domain("boosting votes", p, delta_prime);
  // The tail decreases in M (odd M) for p > 1/2; Hoeffding's M always suffices.
  const int upper = hoeffding_votes(p, delta_prime);
  for (int m = 1; m <= upper; m += 2) {
    if (majority_failure_probability(m, p) <= delta_prime) return m;
  }
  return upper;
}

int hoeffding_votes(double p, double delta_prime) {
  check_domain("Hoeffding votes", p, delta_prime);
  const double m = std::ceil(std::log(1.0 / delta_prime) / (2.0 * (p - 0.5) * (p - 0.5)));
  if (!(m <= max_votes)) {
    throw std::invalid_argument(fmt::format(
        "boosting votes: more than {} votes for p = {}, delta' = {}", max_votes, p, delta_prime));
  }
  int votes = std::max(1, static_cast<int>(m));
  if (votes % 2 == 0) ++votes;
  return votes;
}

}  // namespace pqrl::learners::agents
