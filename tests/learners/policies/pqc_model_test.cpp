// The ansatz and its parameter layout: the circuit of build_circuit() against a
// dense unitary written directly from the issue's description with Kronecker
// products, the flat index of every gate, JSON round trips and validation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "tests/quantum/dense_oracle.hpp"

namespace {

using namespace pqrl::learners::policies;
using pqrl::testing::Matrix;
using pqrl::testing::on_qubit;
using pqrl::testing::pauli;
using ::testing::HasSubstr;

Matrix rot(int n, int q, char p, double theta) {
  const std::complex<double> i(0, 1);
  const Matrix id = Matrix::Identity(Eigen::Index{1} << n, Eigen::Index{1} << n);
  return std::cos(theta / 2) * id - i * std::sin(theta / 2) * on_qubit(n, q, pauli(p));
}

// U(p, s) of the paper's ansatz, written out from the issue text (not from build_circuit).
Matrix hand_built(const PqcModel& m, const Eigen::VectorXd& p, const Eigen::VectorXd& s) {
  const int n = m.qubits, d = m.depth;
  const std::complex<double> i(0, 1);
  const Eigen::Index dim = Eigen::Index{1} << n;
  const Matrix id = Matrix::Identity(dim, dim);
  Matrix u = id;
  for (int q = 0; q < n; ++q) u = on_qubit(n, q, pauli('H')) * u;
  const auto pairs = entangling_pairs(m.topology, n);
  const int np = static_cast<int>(pairs.size());
  const Eigen::Index theta0 = (d + 1) * n * 2;
  const Eigen::Index lambda0 = theta0 + (m.trainable_entanglement ? d * np : 0);
  const auto var = [&](int l) {
    for (int q = 0; q < n; ++q) {
      u = rot(n, q, 'Y', p[(l * n + q) * 2 + 0]) * u;
      u = rot(n, q, 'Z', p[(l * n + q) * 2 + 1]) * u;
    }
  };
  for (int l = 0; l < d; ++l) {
    var(l);
    for (int k = 0; k < np; ++k) {
      const auto [a, b] = pairs[static_cast<std::size_t>(k)];
      const Matrix zz = pqrl::testing::on_two(n, a, pauli('Z'), b, pauli('Z'));
      if (m.trainable_entanglement) {
        const double t = p[theta0 + l * np + k];
        u = (std::cos(t / 2) * id - i * std::sin(t / 2) * zz) * u;
      } else {
        u = (0.5 * (id + on_qubit(n, a, pauli('Z')) + on_qubit(n, b, pauli('Z')) - zz)) * u;  // CZ
      }
    }
    for (int q = 0; q < n; ++q) {
      u = rot(n, q, 'Y', p[lambda0 + (l * n + q) * 2 + 0] * s[q]) * u;
      u = rot(n, q, 'Z', p[lambda0 + (l * n + q) * 2 + 1] * s[q]) * u;
    }
  }
  var(d);
  return u;
}

TEST(Ansatz, CircuitEqualsTheHandBuiltUnitary) {
  pqrl::Rng rng(61);
  for (const char* preset :
       {"cartpole-softmax", "mountaincar-raw", "acrobot-softmax", "cognitive-radio-softmax"}) {
    const PqcModel m =
        preset_model(preset, 2, std::string_view(preset).starts_with("cognitive") ? 3 : 0);
    PqcInit init;
    init.lambda = 0.8;
    Eigen::VectorXd p = initial_parameters(m, rng, init);
    for (Eigen::Index k = layout_of(m).lambda_offset; k < layout_of(m).w_offset; ++k)
      p[k] = pqrl::uniform(rng, -2, 2);
    Eigen::VectorXd s(m.qubits);
    for (auto& v : s) v = pqrl::uniform(rng, -1.0, 1.0);
    auto policy = make_pqc_policy(m, p);
    const Eigen::VectorXcd expected = hand_built(m, p, s).col(0);
    EXPECT_LT((policy->state(s).amplitudes() - expected).norm(), 1e-12) << preset;
  }
}

TEST(Ansatz, EveryFlatIndexDrivesTheDocumentedGate) {
  const PqcModel m = preset_model("cartpole-softmax", 2);
  const PqcLayout l = layout_of(m);
  const auto c = build_circuit(m);
  using pqrl::quantum::AngleSource;
  using pqrl::quantum::Gate;
  const auto find = [&](Eigen::Index index) {
    int found = -1;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.ops()[k].angle.parameter == index) {
        EXPECT_EQ(found, -1) << "index " << index << " used twice";
        found = static_cast<int>(k);
      }
    }
    EXPECT_GE(found, 0) << "index " << index << " unused";
    return c.ops()[static_cast<std::size_t>(found)];
  };
  for (int layer = 0; layer <= 2; ++layer) {
    for (int q = 0; q < 4; ++q) {
      EXPECT_EQ(l.phi(layer, q, 0), (layer * 4 + q) * 2);
      const auto ry = find(l.phi(layer, q, 0)), rz = find(l.phi(layer, q, 1));
      EXPECT_EQ(ry.gate, Gate::ry);
      EXPECT_EQ(rz.gate, Gate::rz);
      EXPECT_EQ(ry.qubit0, q);
      EXPECT_EQ(ry.angle.source, AngleSource::parameter);
      if (layer < 2) {
        const auto ey = find(l.lambda(layer, q, 0)), ez = find(l.lambda(layer, q, 1));
        EXPECT_EQ(ey.gate, Gate::ry);
        EXPECT_EQ(ez.gate, Gate::rz);
        EXPECT_EQ(ey.angle.source, AngleSource::scaled_input);
        EXPECT_EQ(ey.angle.input, q);
        EXPECT_EQ(ez.qubit0, q);
      }
    }
  }
  const std::vector<std::pair<int, int>> lexicographic{{0, 1}, {0, 2}, {0, 3},
                                                       {1, 2}, {1, 3}, {2, 3}};
  for (int layer = 0; layer < 2; ++layer) {
    for (int k = 0; k < 6; ++k) {
      const auto op = find(l.theta(layer, k));
      EXPECT_EQ(op.gate, Gate::rzz);
      EXPECT_EQ(std::make_pair(op.qubit0, op.qubit1), lexicographic[static_cast<std::size_t>(k)]);
    }
  }
  EXPECT_EQ(l.phi_offset, 0);
  EXPECT_EQ(l.theta_offset, 24);
  EXPECT_EQ(l.lambda_offset, 36);
  EXPECT_EQ(l.w_offset, 52);
  EXPECT_EQ(l.total, 53);
  // Gate order: 4 H, then per layer 8 variational, 6 entangling, 8 encoding; 8 final.
  EXPECT_EQ(c.size(), 4u + 2 * 22 + 8);
  EXPECT_EQ(c.ops()[4 + 8].gate, Gate::rzz);
}

TEST(Topology, PairsFollowTheDocumentedOrder) {
  using P = std::vector<std::pair<int, int>>;
  EXPECT_EQ(entangling_pairs(Topology::circular, 4), (P{{0, 1}, {1, 2}, {2, 3}, {3, 0}}));
  EXPECT_EQ(entangling_pairs(Topology::circular, 2), (P{{0, 1}}));
  EXPECT_EQ(entangling_pairs(Topology::circular, 1), P{});
  EXPECT_EQ(entangling_pairs(Topology::one_to_one, 2), (P{{0, 1}}));
  EXPECT_EQ(entangling_pairs(Topology::all_to_all, 3), (P{{0, 1}, {0, 2}, {1, 2}}));
  EXPECT_EQ(entangling_pairs(Topology::none, 5), P{});
  EXPECT_THROW((void)entangling_pairs(Topology::one_to_one, 3), std::invalid_argument);
}

TEST(ModelJson, EveryPresetRoundTrips) {
  for (const auto& name : preset_names()) {
    const PqcModel m = preset_model(name);
    const auto j = to_json(m);
    EXPECT_EQ(model_from_json(j), m) << name;
    EXPECT_EQ(model_from_json(nlohmann::json::parse(j.dump())), m) << name;
  }
}

TEST(ModelJson, RawModelKeepsItsBetaThroughJson) {
  PqcModel m = preset_model("mountaincar-raw", 4);
  m.beta = 2.5;  // ignored by RAW-PQC, but a model file must round-trip
  EXPECT_EQ(model_from_json(to_json(m)), m);
}

TEST(ModelJson, CartPolePresetHasTheTable3Observables) {
  const auto j = to_json(preset_model("cartpole-softmax"));
  EXPECT_EQ(
      j["observables"],
      nlohmann::json::parse(
          R"([[{"z":[0,1,2,3],"coefficient":1.0,"weight":0}],[{"z":[0,1,2,3],"coefficient":-1.0,"weight":0}]])"));
  EXPECT_EQ(j["topology"], "all-to-all");
  EXPECT_EQ(j["trainable_entanglement"], true);
  const auto raw = preset_model("acrobot-raw");
  EXPECT_EQ(raw.projectors[0].front(), 0u);
  EXPECT_EQ(raw.projectors[0].back(), 21u);
  EXPECT_EQ(raw.projectors[1].front(), 22u);
  EXPECT_EQ(raw.projectors[2].back(), 63u);
  const auto parity = preset_model("cartpole-raw");
  EXPECT_EQ(parity.projectors[0], (std::vector<std::uint64_t>{0, 3, 5, 6, 9, 10, 12, 15}));
}

TEST(ModelJson, DefaultsAndErrors) {
  const auto m = model_from_json(nlohmann::json::parse(
      R"({"qubits": 2, "depth": 1, "topology": "none", "kind": "softmax", "observables": [[{"z": [0]}], [{"z": [1], "weight": 1}]]})"));
  EXPECT_EQ(m.beta, 1.0);
  EXPECT_FALSE(m.trainable_entanglement);
  EXPECT_EQ(m.num_weights(), 2);
  const auto expect_error = [](const char* text, const char* message) {
    try {
      (void)model_from_json(nlohmann::json::parse(text));
      ADD_FAILURE() << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(message)) << text;
    }
  };
  expect_error(R"({"depth": 1, "topology": "none", "kind": "raw", "projectors": [[0, 1]]})",
               "missing field 'qubits'");
  expect_error(
      R"({"qubits": 1, "depth": 1, "topology": "ring", "kind": "raw", "projectors": [[0, 1]]})",
      "unknown topology 'ring'");
  expect_error(
      R"({"qubits": 1, "depth": 1, "topology": "none", "kind": "raw", "projectors": [[0]]})",
      "basis state 1 in no projector");
  expect_error(
      R"({"qubits": 1, "depth": 1, "topology": "none", "kind": "raw", "projectors": [[0, 1], [1]]})",
      "basis state 1 in projectors 0 and 1");
  expect_error(
      R"({"qubits": 2, "depth": 1, "topology": "none", "kind": "softmax", "observables": [[{"z": [0], "weight": 1}]]})",
      "weight index 0 unused");
  expect_error(
      R"({"qubits": 2, "depth": 1, "topology": "none", "kind": "softmax", "observables": [[{"z": [2]}]]})",
      "invalid for 2 qubits");
  expect_error(
      R"({"qubits": 3, "depth": 1, "topology": "one-to-one", "kind": "raw", "projectors": [[0,1,2,3,4,5,6,7]]})",
      "one-to-one topology needs 2 qubits");
  expect_error(
      R"({"qubits": 2, "depth": 0, "topology": "none", "kind": "raw", "projectors": [[0,1,2,3]]})",
      "depth 0");
  expect_error(
      R"({"qubits": "two", "depth": 1, "topology": "none", "kind": "raw", "projectors": [[0,1,2,3]]})",
      "field 'qubits' is not an integer");
  expect_error(
      R"({"qubits": 2, "depth": 1, "topology": "none", "kind": "softmax", "beta": -1, "observables": [[]]})",
      "beta -1");
}

TEST(ParameterJson, RoundTripsAndChecksGroupSizes) {
  const PqcModel m = preset_model("mountaincar-softmax", 4);
  pqrl::Rng rng(62);
  const Eigen::VectorXd p = initial_parameters(m, rng);
  const auto j = parameters_to_json(m, p);
  EXPECT_EQ(j["phi"].size(), 20u);
  EXPECT_EQ(j["theta"].size(), 0u);
  EXPECT_EQ(j["lambda"].size(), 16u);
  EXPECT_EQ(j["w"].size(), 3u);
  EXPECT_EQ(parameters_from_json(m, j), p);
  auto bad = j;
  bad["lambda"].push_back(1.0);
  try {
    (void)parameters_from_json(m, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("group 'lambda' has 17 values, the model needs 16"));
  }
  auto missing = j;
  missing.erase("theta");
  EXPECT_EQ(parameters_from_json(m, missing), p);  // empty groups may be omitted
  missing.erase("w");
  EXPECT_THROW((void)parameters_from_json(m, missing), std::invalid_argument);
}

TEST(ParametersJson, UnknownGroupsAndNonNumbersAreRefused) {
  const PqcModel m = preset_model("mountaincar-softmax", 4);
  pqrl::Rng rng(62);
  const auto j = parameters_to_json(m, initial_parameters(m, rng));
  const auto refusal = [&](const std::function<void(nlohmann::json&)>& edit) {
    auto bad = j;
    edit(bad);
    try {
      (void)parameters_from_json(m, bad);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Before: a misspelt group was ignored and the real one silently kept its initial values.
  EXPECT_THAT(refusal([](auto& b) { b["lamda"] = b["lambda"]; }),
              HasSubstr("parameters: unknown field 'lamda'"));
  EXPECT_THAT(refusal([](auto& b) { b["w"][1] = "x"; }),
              HasSubstr("parameters: field 'w[1]' has the wrong type"));
  EXPECT_THAT(refusal([](auto& b) { b = nlohmann::json::array(); }),
              HasSubstr("parameters: expected a JSON object"));
  EXPECT_THAT(refusal([](auto& b) { b.erase("w"); }),
              HasSubstr("parameters: missing group 'w' (3 values)"));
}

TEST(Init, SeededUniformAnglesAndConstantScalings) {
  const PqcModel m = preset_model("cartpole-softmax", 5);
  const PqcLayout l = layout_of(m);
  pqrl::Rng a(7), b(7), c(8);
  const Eigen::VectorXd pa = initial_parameters(m, a), pb = initial_parameters(m, b),
                        pc = initial_parameters(m, c);
  EXPECT_EQ(pa, pb);
  EXPECT_NE(pa, pc);
  const auto angles = pa.head(l.lambda_offset);
  EXPECT_GE(angles.minCoeff(), 0.0);
  EXPECT_LT(angles.maxCoeff(), std::numbers::pi);
  EXPECT_GT(angles.maxCoeff() - angles.minCoeff(), 2.5);  // spread over [0, π): 78 draws
  EXPECT_TRUE((pa.segment(l.lambda_offset, l.lambda_size).array() == 1.0).all());
  EXPECT_EQ(pa[l.w_offset], 1.0);
  PqcInit init;
  init.phi_low = -1;
  init.phi_high = -0.5;
  init.lambda = 2;
  init.w = 0.5;
  pqrl::Rng d(7);
  const Eigen::VectorXd pd = initial_parameters(m, d, init);
  EXPECT_LE(pd.head(l.phi_size).maxCoeff(), -0.5);
  EXPECT_EQ(pd[l.lambda_offset], 2.0);
  EXPECT_EQ(pd[l.w_offset], 0.5);
}

}  // namespace
