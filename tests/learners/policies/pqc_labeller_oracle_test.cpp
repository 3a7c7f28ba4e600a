// The independent oracle of the generating PQC: learners' RAW-PQC policy (its own
// state-vector simulator, circuit builder and parameter layout) with the same
// parameters must give the same π_env(·|s). envs/ cannot include learners/, but the
// tests may.
#include <gtest/gtest.h>

#include <numbers>

#include "pqrl/envs/cliffwalk_pqc.hpp"
#include "pqrl/envs/pqc_labeller.hpp"
#include "pqrl/envs/sl_pqc.hpp"
#include "pqrl/learners/policies/pqc_model.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"

namespace {

namespace policies = pqrl::learners::policies;
using pqrl::envs::PqcLabeller;

// RAW-PQC, 2 qubits, depth 4, CZ entanglement (one-to-one, not trainable), parity
// projectors: P_0 = |00⟩⟨00| + |11⟩⟨11|, P_1 = |01⟩⟨01| + |10⟩⟨10|.
policies::PqcModel generating_model() {
  policies::PqcModel model;
  model.qubits = 2;
  model.depth = 4;
  model.topology = policies::Topology::one_to_one;
  model.trainable_entanglement = false;
  model.kind = policies::PolicyKind::raw;
  model.projectors = {{0, 3}, {1, 2}};
  return model;
}

Eigen::VectorXd flat(const policies::PqcModel& model, const PqcLabeller& labeller) {
  const auto layout = policies::layout_of(model);
  EXPECT_EQ(layout.phi_size, PqcLabeller::num_phi);
  EXPECT_EQ(layout.lambda_size, PqcLabeller::num_lambda);
  EXPECT_EQ(layout.theta_size, 0);
  EXPECT_EQ(layout.w_size, 0);
  Eigen::VectorXd p(layout.total);
  p.segment(layout.phi_offset, layout.phi_size) = labeller.phi();
  p.segment(layout.lambda_offset, layout.lambda_size) = labeller.lambda();
  return p;
}

TEST(PqcLabellerOracle, ProbabilitiesEqualTheRawPqcPolicyOfLearners) {
  const auto model = generating_model();
  pqrl::Rng rng(31);
  for (int trial = 0; trial < 40; ++trial) {
    // Random φ and λ (not only the seeded λ = 1), so every parameter's position is checked.
    Eigen::VectorXd phi(20), lambda(16);
    for (auto& x : phi) x = pqrl::uniform(rng, -2 * std::numbers::pi, 2 * std::numbers::pi);
    for (auto& x : lambda) x = pqrl::uniform(rng, -1.5, 1.5);
    const PqcLabeller labeller(phi, lambda);
    policies::RawPqcPolicy policy(model, flat(model, labeller));
    for (int k = 0; k < 10; ++k) {
      Eigen::VectorXd s(2);
      s << pqrl::uniform(rng, 0, 2 * std::numbers::pi), pqrl::uniform(rng, 0, 2 * std::numbers::pi);
      Eigen::VectorXd want;
      policy.probabilities(s, want);
      const auto got = labeller.probabilities(s[0], s[1]);
      EXPECT_NEAR(got[0], want[0], 1e-12);
      EXPECT_NEAR(got[1], want[1], 1e-12);
    }
  }
}

TEST(PqcLabellerOracle, SeededGeneratorIsTheRawPqcPolicysDefaultInitialisation) {
  // PqcLabeller::from_seed(k) draws φ as learners' initial_parameters(model, Rng(k))
  // does (U[0, π) in layout order, λ = 1): the generating PQC is "a randomly
  // initialised RAW-PQC" of the agents' own family, literally.
  const auto model = generating_model();
  for (std::uint64_t seed : {0ull, 1ull, 42ull}) {
    pqrl::Rng init(seed);
    const Eigen::VectorXd p = policies::initial_parameters(model, init);
    const PqcLabeller labeller = PqcLabeller::from_seed(seed);
    EXPECT_EQ(flat(model, labeller), p);
    policies::RawPqcPolicy policy(model, p);
    // And the environments label with it: every Cliffwalk-PQC path state gets the
    // policy's most probable action.
    const pqrl::envs::CliffwalkPqc cliff(seed);
    for (std::size_t i = 0; i < cliff.path().size(); ++i) {
      Eigen::VectorXd probabilities;
      policy.probabilities(Eigen::VectorXd(cliff.path()[i]), probabilities);
      EXPECT_EQ(cliff.correct_actions()[i], probabilities[0] >= probabilities[1] ? 0 : 1);
      EXPECT_GE(std::abs(probabilities[0] - 0.5), 0.1 - 1e-12);
    }
  }
}

}  // namespace
