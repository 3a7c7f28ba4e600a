// A downstream program using every public target of the installed (or build-tree)
// package, with headers under the pqrl/ prefix.
#include <pqrl/core/random.hpp>
#include <pqrl/dlp/bigint.hpp>
#include <pqrl/dlp/dlog.hpp>
#include <pqrl/dlp/group.hpp>
#include <pqrl/dlp/primality.hpp>
#include <pqrl/envs/registry.hpp>
#include <pqrl/learners/policies/pqc_policy.hpp>
#include <pqrl/learners/policies/presets.hpp>
#include <pqrl/quantum/simulator.hpp>

#include <cmath>
#include <iostream>

int main() {
  pqrl::Rng rng(7);
  const pqrl::dlp::BigInt bound = pqrl::dlp::parse_bigint("1000000000000000000000");
  const pqrl::dlp::BigInt value = pqrl::dlp::random_below(rng, bound);
  if (value < 0 || value >= bound) return 1;
  // 2^61 − 1 is prime; ψ13 = 3317044064679887385961981 is a strong pseudoprime to bases 2..41.
  if (!pqrl::dlp::is_prime(pqrl::dlp::parse_bigint("2305843009213693951"))) return 2;
  if (pqrl::dlp::is_prime(pqrl::dlp::parse_bigint("3317044064679887385961981"))) return 3;
  const pqrl::dlp::Group group(pqrl::dlp::parse_bigint("1000000007"));
  const pqrl::dlp::BigInt g = group.smallest_generator();  // 5
  const pqrl::dlp::BigInt x = group.pow(g, pqrl::dlp::BigInt(123456789));
  if (g != 5 || pqrl::dlp::dlog(group, g, x) != 123456789) return 4;

  // CartPole's first observation from seed 0 lies in Gymnasium's ±0.05 reset box.
  auto env = pqrl::envs::make("CartPole-v1");
  const Eigen::VectorXd obs = env->reset(0);
  if (obs.size() != 4 || obs.cwiseAbs().maxCoeff() > 0.05) return 5;

  // The paper's CartPole policy: two actions whose probabilities sum to 1.
  const auto model = pqrl::learners::policies::preset_model("cartpole-softmax");
  pqrl::Rng init(1);
  auto policy = pqrl::learners::policies::make_pqc_policy(model, init);
  Eigen::VectorXd probabilities;
  policy->probabilities(obs, probabilities);
  if (probabilities.size() != 2 || std::abs(probabilities.sum() - 1.0) > 1e-12) return 6;

  std::cout << "consumer ok " << pqrl::dlp::to_string(bound) << " g=" << g << '\n';
  return 0;
}
