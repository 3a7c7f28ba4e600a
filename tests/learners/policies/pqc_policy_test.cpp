// SOFTMAX-PQC and RAW-PQC: probabilities against a dense evaluation, ∇log π
// against central finite differences of log π for every preset, numerical
// stability in β, the RAW zero-probability error, caching and cloning.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "tests/quantum/dense_oracle.hpp"

namespace {

using namespace pqrl::learners::policies;
using ::testing::HasSubstr;

Eigen::VectorXd random_input(int n, pqrl::Rng& rng) {
  Eigen::VectorXd s(n);
  for (auto& v : s) v = pqrl::uniform(rng, -1.2, 1.2);
  return s;
}

// Parameters with non-trivial λ and w so every group matters.
Eigen::VectorXd random_parameters(const PqcModel& m, pqrl::Rng& rng) {
  Eigen::VectorXd p = initial_parameters(m, rng);
  const PqcLayout l = layout_of(m);
  for (Eigen::Index k = l.lambda_offset; k < l.total; ++k) p[k] = pqrl::uniform(rng, -1.5, 1.5);
  return p;
}

std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// π(·|s) from the dense oracle state and dense observables, written from Def. 1.
Eigen::VectorXd dense_policy(const PqcModel& m, const Eigen::VectorXd& p,
                             const Eigen::VectorXd& s) {
  const auto psi = pqrl::testing::dense_state(build_circuit(m), to_std(p), to_std(s));
  const Eigen::Index dim = psi.size();
  Eigen::VectorXd out(m.num_actions());
  const PqcLayout l = layout_of(m);
  if (m.kind == PolicyKind::raw) {
    for (int a = 0; a < m.num_actions(); ++a) {
      double sum = 0;
      for (const auto i : m.projectors[static_cast<std::size_t>(a)])
        sum += std::norm(psi[static_cast<Eigen::Index>(i)]);
      out[a] = sum;
    }
    return out;
  }
  Eigen::VectorXd logits(m.num_actions());
  for (int a = 0; a < m.num_actions(); ++a) {
    Eigen::MatrixXcd o = Eigen::MatrixXcd::Zero(dim, dim);
    for (const auto& t : m.observables[static_cast<std::size_t>(a)]) {
      std::vector<Eigen::MatrixXcd> f(static_cast<std::size_t>(m.qubits),
                                      pqrl::testing::pauli('I'));
      for (const int q : t.qubits) f[static_cast<std::size_t>(q)] = pqrl::testing::pauli('Z');
      o += t.coefficient * (t.weight >= 0 ? p[l.w(t.weight)] : 1.0) * pqrl::testing::tensor(f);
    }
    logits[a] = m.beta * (psi.adjoint() * o * psi)(0).real();
  }
  const Eigen::VectorXd e = logits.array().exp();
  return e / e.sum();
}

TEST(PqcPolicy, ProbabilitiesMatchTheDenseDefinitionAndSumToOne) {
  pqrl::Rng rng(71);
  for (const auto& name : preset_names()) {
    PqcModel m = preset_model(name, 2);
    if (m.kind == PolicyKind::softmax) m.beta = 1.7;
    const Eigen::VectorXd p = random_parameters(m, rng);
    auto policy = make_pqc_policy(m, p);
    for (int trial = 0; trial < 2; ++trial) {
      const Eigen::VectorXd s = random_input(m.qubits, rng);
      Eigen::VectorXd probs;
      policy->probabilities(s, probs);
      ASSERT_EQ(probs.size(), m.num_actions());
      EXPECT_NEAR(probs.sum(), 1.0, 1e-13) << name;
      EXPECT_GE(probs.minCoeff(), 0.0) << name;
      EXPECT_LT((probs - dense_policy(m, p, s)).cwiseAbs().maxCoeff(), 1e-12) << name;
    }
  }
}

TEST(PqcPolicy, GradLogProbMatchesFiniteDifferencesForEveryPresetAndAction) {
  pqrl::Rng rng(72);
  for (const auto& name : preset_names()) {
    PqcModel m = preset_model(name, name.starts_with("acrobot") ? 2 : 0);
    if (m.kind == PolicyKind::softmax) m.beta = 1.3;
    const Eigen::VectorXd p = random_parameters(m, rng);
    auto policy = make_pqc_policy(m, p);
    auto probe = make_pqc_policy(m, p);
    const Eigen::VectorXd s = random_input(m.qubits, rng);
    for (int a = 0; a < m.num_actions(); ++a) {
      Eigen::VectorXd g;
      const double log_prob = policy->grad_log_prob(s, a, g);
      Eigen::VectorXd probs;
      probe->probabilities(s, probs);
      EXPECT_NEAR(log_prob, std::log(probs[a]), 1e-12) << name;
      ASSERT_EQ(g.size(), policy->num_parameters());
      constexpr double h = 1e-6;
      for (Eigen::Index k = 0; k < p.size(); ++k) {
        Eigen::VectorXd plus = p, minus = p;
        plus[k] += h;
        minus[k] -= h;
        Eigen::VectorXd pp, pm;
        probe->set_parameters(plus);
        probe->probabilities(s, pp);
        probe->set_parameters(minus);
        probe->probabilities(s, pm);
        const double fd = (std::log(pp[a]) - std::log(pm[a])) / (2 * h);
        EXPECT_NEAR(g[k], fd, 2e-7 * std::max(1.0, std::abs(fd)))
            << name << " action " << a << " parameter " << k;
      }
      probe->set_parameters(p);
    }
  }
}

TEST(PqcPolicy, SoftmaxIsStableForLargeBeta) {
  pqrl::Rng rng(73);
  PqcModel m = preset_model("mountaincar-softmax", 4);
  m.beta = 1e4;
  auto policy = make_pqc_policy(m, random_parameters(m, rng));
  const Eigen::VectorXd s = random_input(2, rng);
  Eigen::VectorXd probs, g, o;
  policy->probabilities(s, probs);
  EXPECT_TRUE(probs.allFinite());
  EXPECT_NEAR(probs.sum(), 1.0, 1e-12);
  policy->expectations(s, o);
  Eigen::Index best = 0;
  o.maxCoeff(&best);
  EXPECT_NEAR(probs[best], 1.0, 1e-9);  // distinct expectations, β = 10^4: greedy
  Eigen::Index worst = 0;
  o.minCoeff(&worst);
  const double log_prob = policy->grad_log_prob(s, static_cast<int>(worst), g);
  EXPECT_TRUE(std::isfinite(log_prob));
  EXPECT_NEAR(log_prob, 1e4 * (o[worst] - o[best]), 1e-6 * 1e4);
  EXPECT_TRUE(g.allFinite());
}

TEST(PqcPolicy, SetBetaScalesTheLogits) {
  pqrl::Rng rng(74);
  auto policy = make_pqc_policy(preset_model("cartpole-softmax", 1), rng);
  ASSERT_TRUE(policy->has_beta());
  const Eigen::VectorXd s = random_input(4, rng);
  Eigen::VectorXd p1, p2;
  policy->probabilities(s, p1);
  policy->set_beta(3.0);
  EXPECT_EQ(policy->beta(), 3.0);
  policy->probabilities(s, p2);
  // Two actions: log(π0/π1) scales with β.
  EXPECT_NEAR(std::log(p2[0] / p2[1]), 3.0 * std::log(p1[0] / p1[1]), 1e-12);
  EXPECT_THROW(policy->set_beta(0.0), std::invalid_argument);
  auto raw = make_pqc_policy(preset_model("cartpole-raw", 1), rng);
  EXPECT_FALSE(raw->has_beta());
  EXPECT_THROW(raw->set_beta(2.0), std::logic_error);
}

TEST(PqcPolicy, RawZeroProbabilityActionIsADomainErrorNotANan) {
  // Action 1 owns no basis state, so π(1|s) = 0 exactly.
  PqcModel m;
  m.qubits = 2;
  m.depth = 1;
  m.topology = Topology::one_to_one;
  m.kind = PolicyKind::raw;
  m.projectors = {{0, 1, 2, 3}, {}};
  pqrl::Rng rng(75);
  auto policy = make_pqc_policy(m, rng);
  Eigen::VectorXd g, s = Eigen::VectorXd::Constant(2, 0.3);
  try {
    policy->grad_log_prob(s, 1, g);
    FAIL();
  } catch (const std::domain_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("RAW-PQC policy: pi(1|s)"));
  }
  EXPECT_NEAR(policy->grad_log_prob(s, 0, g), 0.0, 1e-15);
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-13);  // log 1 has no gradient
}

TEST(PqcPolicy, BadInputsAndActionsThrowNamingTheValue) {
  pqrl::Rng rng(76);
  auto policy = make_pqc_policy(preset_model("cartpole-softmax", 1), rng);
  Eigen::VectorXd probs, g;
  try {
    policy->probabilities(Eigen::VectorXd::Zero(3), probs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("SOFTMAX-PQC policy: input of length 3, expected 4"));
  }
  try {
    policy->grad_log_prob(Eigen::VectorXd::Zero(4), 2, g);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("action 2 outside [0, 2)"));
  }
  Eigen::VectorXd nan_input = Eigen::VectorXd::Zero(4);
  nan_input[1] = std::nan("");
  EXPECT_THROW(policy->probabilities(nan_input, probs), std::invalid_argument);
  EXPECT_THROW(policy->set_parameters(Eigen::VectorXd::Zero(5)), std::invalid_argument);
  EXPECT_THROW(SoftmaxPqcPolicy(preset_model("cartpole-raw"), Eigen::VectorXd::Zero(118)),
               std::invalid_argument);
}

TEST(PqcPolicy, CachedForwardPassGivesTheSameResultsAsAFreshPolicy) {
  pqrl::Rng rng(77);
  const PqcModel m = preset_model("acrobot-softmax", 2);
  const Eigen::VectorXd p = random_parameters(m, rng);
  auto policy = make_pqc_policy(m, p);
  const Eigen::VectorXd s1 = random_input(6, rng), s2 = random_input(6, rng);
  Eigen::VectorXd probs, g1, g2, g_fresh;
  policy->probabilities(s1, probs);
  policy->grad_log_prob(s1, 2, g1);  // reuses the state of s1
  policy->grad_log_prob(s2, 0, g2);  // new input
  policy->grad_log_prob(s1, 2, g_fresh);
  EXPECT_EQ(g1, g_fresh);
  auto fresh = make_pqc_policy(m, p);
  Eigen::VectorXd g2_fresh;
  fresh->grad_log_prob(s2, 0, g2_fresh);
  EXPECT_EQ(g2, g2_fresh);
  // New parameters invalidate the cache.
  Eigen::VectorXd q = p;
  q[0] += 0.5;
  policy->set_parameters(q);
  Eigen::VectorXd after;
  policy->probabilities(s1, after);
  Eigen::VectorXd before;
  fresh->probabilities(s1, before);
  EXPECT_GT((after - before).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(PqcPolicy, CloneIsIndependentAndIdentical) {
  pqrl::Rng rng(78);
  auto policy = make_pqc_policy(preset_model("cartpole-softmax", 1), rng);
  auto copy = policy->clone();
  EXPECT_EQ(copy->parameters(), policy->parameters());
  const Eigen::VectorXd s = random_input(4, rng);
  Eigen::VectorXd a, b;
  policy->probabilities(s, a);
  copy->probabilities(s, b);
  EXPECT_EQ(a, b);
  copy->set_parameters(Eigen::VectorXd::Zero(copy->num_parameters()));
  EXPECT_NE(copy->parameters(), policy->parameters());
}

TEST(PqcPolicy, SeededSamplingFollowsTheProbabilities) {
  pqrl::Rng init(79);
  auto policy = make_pqc_policy(preset_model("mountaincar-raw", 4), init);
  const Eigen::VectorXd s = (Eigen::VectorXd(2) << 0.3, -0.4).finished();
  Eigen::VectorXd probs, buffer;
  policy->probabilities(s, probs);
  pqrl::Rng r1(5), r2(5);
  constexpr int draws = 20000;
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(3);
  for (int i = 0; i < draws; ++i) {
    const int a = pqrl::learners::sample_action(*policy, s, r1, buffer);
    EXPECT_EQ(a, pqrl::learners::sample_action(*policy, s, r2, buffer));
    counts[a] += 1;
  }
  for (int a = 0; a < 3; ++a) {
    const double sd = std::sqrt(probs[a] * (1 - probs[a]) / draws);
    EXPECT_NEAR(counts[a] / draws, probs[a], 5 * sd + 1e-12);
  }
}

TEST(PqcPolicy, GroupsAreNamedInTheDocumentedOrder) {
  pqrl::Rng rng(80);
  const auto names = [](const pqrl::learners::Policy& p) {
    std::vector<std::string> out;
    for (const auto& g : p.parameter_groups()) out.push_back(g.name);
    return out;
  };
  EXPECT_EQ(names(*make_pqc_policy(preset_model("cartpole-softmax"), rng)),
            (std::vector<std::string>{"phi", "theta", "lambda", "w"}));
  EXPECT_EQ(names(*make_pqc_policy(preset_model("cartpole-raw"), rng)),
            (std::vector<std::string>{"phi", "theta", "lambda"}));
  EXPECT_EQ(names(*make_pqc_policy(preset_model("mountaincar-softmax"), rng)),
            (std::vector<std::string>{"phi", "lambda", "w"}));
}

}  // namespace
