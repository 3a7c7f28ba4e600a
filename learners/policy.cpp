#include "pqrl/learners/policy.hpp"

#include <span>
#include <stdexcept>

namespace pqrl::learners {

void Policy::set_beta(double) {
  throw std::logic_error("policy: this policy has no inverse temperature beta");
}

int sample_action(Policy& policy, const Eigen::VectorXd& s, Rng& rng,
                  Eigen::VectorXd& probabilities) {
  policy.probabilities(s, probabilities);
  return sample_categorical(
      rng, std::span<const double>(probabilities.data(),
                                   static_cast<std::size_t>(probabilities.size())));
}

}  // namespace pqrl::learners
