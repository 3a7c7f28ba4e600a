// Gate fusion: fused circuits against the dense product of their gate matrices and
// against the op-by-op simulator; the plan's structure; threads give the same bits.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "pqrl/quantum/adjoint.hpp"
#include "pqrl/quantum/euler_fusion.hpp"
#include "pqrl/quantum/fusion.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "tests/quantum/dense_oracle.hpp"
#include "tests/quantum/random_circuit.hpp"

namespace {

using namespace pqrl::quantum;
using pqrl::testing::random_circuit;
using ::testing::HasSubstr;

// The paper's layered ansatz (as learners/policies builds it): H, then per layer Ry·Rz
// per qubit, a ring of trainable Rzz, encoding Ry(λ s_q)·Rz(λ s_q); a last Ry·Rz layer.
Circuit layered(int n, int depth) {
  Circuit c(n, 0, n);
  int p = 0;
  for (int q = 0; q < n; ++q) c.h(q);
  const auto variational = [&]() {
    for (int q = 0; q < n; ++q) {
      c.ry(q, Angle::trainable(p++));
      c.rz(q, Angle::trainable(p++));
    }
  };
  for (int layer = 0; layer < depth; ++layer) {
    variational();
    for (int q = 0; q < n && n > 1; ++q) {
      if (n == 2 && q == 1) break;
      c.rzz(q, (q + 1) % n, Angle::trainable(p++));
    }
    for (int q = 0; q < n; ++q) {
      c.ry(q, Angle::scaled_input(p++, q));
      c.rz(q, Angle::scaled_input(p++, q));
    }
  }
  variational();
  return c;
}

std::vector<double> random_values(std::size_t size, double range, pqrl::Rng& rng) {
  std::vector<double> v(size);
  for (auto& x : v) x = pqrl::uniform(rng, -range, range);
  return v;
}

SimulatorOptions fused(int k, bool simd, int threads = 1) {
  SimulatorOptions o;
  o.fusion_qubits = k;
  o.execution.simd = simd;
  o.execution.threads = threads;
  o.execution.thread_min_qubits = 1;
  return o;
}

TEST(Fusion, RandomCircuitsMatchTheDenseProduct) {
  pqrl::Rng rng(31);
  for (int n = 1; n <= 6; ++n) {
    for (int trial = 0; trial < 2; ++trial) {
      const Circuit c = random_circuit(n, 50, 6, rng);
      const auto p = random_values(6, 2.0, rng);
      const auto x = random_values(static_cast<std::size_t>(n), 1.5, rng);
      const Eigen::VectorXcd expected = pqrl::testing::dense_state(c, p, x);
      for (int k = 2; k <= max_fusion_qubits; ++k) {
        for (const bool simd : {true, false}) {
          Simulator sim(c, fused(k, simd));
          sim.bind_parameters(p);
          sim.bind_input(x);
          sim.run();
          EXPECT_LT((sim.state().amplitudes() - expected).norm(), 1e-12)
              << n << " qubits, k = " << k << ", simd " << simd << "\n"
              << c.to_string();
        }
      }
    }
  }
}

TEST(Fusion, LayeredCircuitMatchesOpByOpAndTheDenseProduct) {
  pqrl::Rng rng(32);
  for (const int n : {2, 3, 5, 8}) {
    const Circuit c = layered(n, 3);
    const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
    const auto x = random_values(static_cast<std::size_t>(n), 1.0, rng);
    Simulator reference(c);
    reference.bind_parameters(p);
    reference.bind_input(x);
    reference.run();
    if (n <= 5) {
      EXPECT_LT((reference.state().amplitudes() - pqrl::testing::dense_state(c, p, x)).norm(),
                1e-12);
    }
    for (int k = 2; k <= max_fusion_qubits; ++k) {
      for (const bool simd : {true, false}) {
        Simulator sim(c, fused(k, simd));
        sim.bind_parameters(p);
        sim.bind_input(x);
        sim.run();
        EXPECT_LT((sim.state().amplitudes() - reference.state().amplitudes()).norm(), 1e-12)
            << n << " qubits, k = " << k;
      }
    }
  }
}

TEST(Fusion, PlanCoversEveryOpOnceInFewerPasses) {
  const Circuit c = layered(20, 5);
  for (int k = 2; k <= max_fusion_qubits; ++k) {
    const FusionPlan plan(c, k);
    std::multiset<std::uint32_t> seen;
    for (const FusedBlock& b : plan.blocks()) {
      EXPECT_FALSE(b.ops.empty());
      EXPECT_TRUE(std::is_sorted(b.ops.begin(), b.ops.end()));
      if (b.kind == FusedBlock::Kind::dense) {
        EXPECT_LE(b.bits.size(), static_cast<std::size_t>(k));
      } else {
        EXPECT_LE(b.cross_bits.size(), static_cast<std::size_t>(max_cross_bits));
        for (const std::uint32_t op : b.ops) EXPECT_TRUE(is_diagonal(c.ops()[op].gate));
      }
      seen.insert(b.ops.begin(), b.ops.end());
    }
    EXPECT_EQ(seen.size(), c.size());
    for (std::uint32_t op = 0; op < c.size(); ++op) EXPECT_EQ(seen.count(op), 1u);
    // 560 ops; each layer's single-qubit ops go into ⌈20/k⌉ blocks, the ring into one
    // diagonal pass (the Rzz inside a block are free).
    EXPECT_LE(plan.blocks().size(), static_cast<std::size_t>(6 * ((20 + k - 1) / k) + 5)) << k;
  }
}

TEST(Fusion, ThreadsGiveTheSameBits) {
  pqrl::Rng rng(33);
  const Circuit c = layered(10, 2);
  const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
  const auto x = random_values(10, 1.0, rng);
  for (const bool simd : {true, false}) {
    Simulator one(c, fused(3, simd, 1)), two(c, fused(3, simd, 2));
    for (Simulator* s : {&one, &two}) {
      s->bind_parameters(p);
      s->bind_input(x);
      s->run();
    }
    EXPECT_EQ(one.state().amplitudes(), two.state().amplitudes());
  }
}

TEST(Fusion, RebindingAndShiftsRecomputeTheBlocks) {
  pqrl::Rng rng(34);
  const Circuit c = random_circuit(4, 30, 5, rng);
  Simulator reused(c, fused(3, true));
  for (int trial = 0; trial < 3; ++trial) {
    const auto p = random_values(5, 2.0, rng), x = random_values(4, 2.0, rng);
    reused.bind_input(x);
    reused.bind_parameters(p);
    reused.run();
    Simulator fresh(c);
    fresh.bind_parameters(p);
    fresh.bind_input(x);
    fresh.run();
    EXPECT_LT((reused.state().amplitudes() - fresh.state().amplitudes()).norm(), 1e-12);
    for (std::size_t op = 0; op < c.size(); ++op) {
      if (!is_rotation(c.ops()[op].gate)) continue;
      reused.run_shifted(op, 0.4);
      fresh.run_shifted(op, 0.4);
      EXPECT_LT((reused.state().amplitudes() - fresh.state().amplitudes()).norm(), 1e-12) << op;
    }
  }
}

// The fused backward pass against the op-by-op adjoint pass (itself checked against
// finite differences and parameter shift in adjoint_test.cpp), on random circuits of
// every gate kind and angle source and on the layered ansatz.
TEST(FusedAdjoint, GradientsMatchTheOpByOpAdjointPass) {
  pqrl::Rng rng(35);
  std::vector<Circuit> circuits;
  for (int n = 1; n <= 6; ++n) circuits.push_back(random_circuit(n, 40, 6, rng));
  for (const int n : {2, 4, 7}) circuits.push_back(layered(n, 2));
  for (const Circuit& c : circuits) {
    const int n = c.num_qubits();
    const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
    const auto x = random_values(static_cast<std::size_t>(c.input_dim()), 1.5, rng);
    const auto diagonal = random_values(std::size_t{1} << n, 1.0, rng);
    Simulator reference(c);
    reference.bind_parameters(p);
    reference.bind_input(x);
    reference.run();
    AdjointDifferentiator adjoint(n);
    std::vector<double> expected(p.size()), per_op_expected(c.size());
    const double value = adjoint.gradient(reference, diagonal, expected);
    adjoint.angle_gradient(reference, diagonal, per_op_expected);
    for (int k = 2; k <= max_fusion_qubits; ++k) {
      for (const bool simd : {true, false}) {
        Simulator sim(c, fused(k, simd));
        sim.bind_parameters(p);
        sim.bind_input(x);
        sim.run();
        std::vector<double> got(p.size()), per_op(c.size());
        EXPECT_NEAR(adjoint.gradient(sim, diagonal, got), value, 1e-12);
        adjoint.angle_gradient(sim, diagonal, per_op);
        for (std::size_t i = 0; i < p.size(); ++i)
          EXPECT_NEAR(got[i], expected[i], 1e-10) << n << " qubits, k = " << k << ", p" << i;
        for (std::size_t i = 0; i < c.size(); ++i)
          EXPECT_NEAR(per_op[i], per_op_expected[i], 1e-10)
              << "op " << i << ": " << describe(c.ops()[i]);
      }
    }
  }
}

TEST(FusedAdjoint, ThreadsGiveTheSameBits) {
  pqrl::Rng rng(36);
  const Circuit c = layered(10, 2);
  const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
  const auto x = random_values(10, 1.0, rng);
  const auto diagonal = random_values(std::size_t{1} << 10, 1.0, rng);
  std::vector<double> g1(p.size()), g2(p.size());
  Simulator one(c, fused(3, true, 1)), two(c, fused(3, true, 2));
  AdjointDifferentiator adjoint(10);
  for (Simulator* s : {&one, &two}) {
    s->bind_parameters(p);
    s->bind_input(x);
    s->run();
  }
  EXPECT_EQ(adjoint.gradient(one, diagonal, g1), adjoint.gradient(two, diagonal, g2));
  EXPECT_EQ(g1, g2);
}

// ---- the Euler forward pass (euler_fusion.hpp) -------------------------------------

SimulatorOptions euler(int k, bool simd, int threads = 1) {
  SimulatorOptions o = fused(k, simd, threads);
  o.euler = true;
  return o;
}

TEST(Euler, RandomCircuitsMatchTheDenseProduct) {
  pqrl::Rng rng(41);
  for (int n = 1; n <= 6; ++n) {
    for (int trial = 0; trial < 3; ++trial) {
      const Circuit c = random_circuit(n, 50, 6, rng);
      const auto p = random_values(6, 2.0, rng);
      const auto x = random_values(static_cast<std::size_t>(n), 1.5, rng);
      const Eigen::VectorXcd expected = pqrl::testing::dense_state(c, p, x);
      for (int k = 2; k <= max_fusion_qubits; ++k) {
        for (const bool simd : {true, false}) {
          Simulator sim(c, euler(k, simd));
          sim.bind_parameters(p);
          sim.bind_input(x);
          sim.run();
          EXPECT_LT((sim.state().amplitudes() - expected).norm(), 1e-12)
              << n << " qubits, k = " << k << ", simd " << simd << "\n"
              << c.to_string();
        }
      }
    }
  }
}

// Cache blocking on small circuits: chunks of 2^2…2^5 amplitudes, so the real blocks on
// high bits run in gathered chunks and the others chunk by chunk. The reference is the
// dense product at 5 qubits and the op-by-op simulator (itself checked against the dense
// product) above.
TEST(Euler, CacheBlockingMatchesTheReference) {
  pqrl::Rng rng(45);
  for (const int n : {5, 7, 8}) {
    for (int trial = 0; trial < 3; ++trial) {
      const Circuit c = trial == 0 ? layered(n, 2) : random_circuit(n, 80, 6, rng);
      const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
      const auto x = random_values(static_cast<std::size_t>(n), 1.5, rng);
      Simulator reference(c);
      reference.bind_parameters(p);
      reference.bind_input(x);
      reference.run();
      const Eigen::VectorXcd expected =
          n == 5 ? pqrl::testing::dense_state(c, p, x) : reference.state().amplitudes();
      for (const int cache : {2, 3, 4, 5}) {
        for (const bool simd : {true, false}) {
          for (const int threads : {1, 2}) {
            SimulatorOptions o = euler(2, simd, threads);
            o.execution.cache_qubits = cache;
            Simulator sim(c, o);
            sim.bind_parameters(p);
            sim.bind_input(x);
            sim.run();
            EXPECT_LT((sim.state().amplitudes() - expected).norm(), 1e-12)
                << n << " qubits, cache 2^" << cache << ", simd " << simd << "\n"
                << c.to_string();
          }
        }
      }
    }
  }
}

// Runs whose rotations are exactly 0 or π (c or s = 0: a free phase in the decomposition).
TEST(Euler, DegenerateRunsMatchTheDenseProduct) {
  for (const double angle : {0.0, M_PI, -M_PI, 2 * M_PI}) {
    Circuit c(3);
    c.h(0);
    c.cz(0, 1);
    c.rx(0, Angle::fixed(angle));
    c.ry(1, Angle::fixed(angle));
    c.x(2);
    c.cnot(2, 1);
    c.y(1);
    c.rzz(0, 2, Angle::fixed(0.3));
    c.ry(0, Angle::fixed(angle));
    c.rz(2, Angle::fixed(angle));
    const Eigen::VectorXcd expected = pqrl::testing::dense_state(c, {}, {});
    for (const bool simd : {true, false}) {
      Simulator sim(c, euler(2, simd));
      sim.run();
      EXPECT_LT((sim.state().amplitudes() - expected).norm(), 1e-12) << angle;
    }
  }
}

TEST(Euler, LayeredCircuitMatchesOpByOp) {
  pqrl::Rng rng(42);
  for (const int n : {2, 3, 5, 8, 11, 16}) {
    const Circuit c = layered(n, 3);
    const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
    const auto x = random_values(static_cast<std::size_t>(n), 1.0, rng);
    Simulator reference(c);
    reference.bind_parameters(p);
    reference.bind_input(x);
    reference.run();
    for (int k = 2; k <= max_fusion_qubits; ++k) {
      for (const bool simd : {true, false}) {
        Simulator sim(c, euler(k, simd));
        sim.bind_parameters(p);
        sim.bind_input(x);
        sim.run();
        EXPECT_LT((sim.state().amplitudes() - reference.state().amplitudes()).norm(), 1e-12)
            << n << " qubits, k = " << k;
      }
    }
  }
}

// The layered ansatz at 20 qubits: the leading layer is the product state, every other
// layer at most ⌈20/k⌉ real blocks and one diagonal pass; real blocks hold rotations only.
TEST(Euler, PlanOfTheLayeredAnsatz) {
  const Circuit c = layered(20, 5);
  for (int k = 2; k <= max_fusion_qubits; ++k) {
    const EulerProgram program(c, k);
    const auto& passes = program.passes();
    ASSERT_FALSE(passes.empty());
    EXPECT_EQ(passes.front().kind, EulerProgram::Pass::Kind::init);
    std::size_t real = 0, diagonal = 0;
    for (const auto& p : passes) {
      if (p.kind == EulerProgram::Pass::Kind::real) {
        ++real;
        EXPECT_LE(p.bits.size(), static_cast<std::size_t>(k));
        EXPECT_EQ(p.items.size(), p.bits.size());
      }
      if (p.kind == EulerProgram::Pass::Kind::diagonal) ++diagonal;
      EXPECT_NE(p.kind, EulerProgram::Pass::Kind::op);
      EXPECT_LE(p.cross_bits.size(), static_cast<std::size_t>(max_cross_bits));
    }
    EXPECT_LE(real, static_cast<std::size_t>(5 * ((20 + k - 1) / k))) << k;
    EXPECT_LE(diagonal, 5u) << k;
  }
}

TEST(Euler, ThreadsGiveTheSameBits) {
  pqrl::Rng rng(43);
  const Circuit c = layered(10, 2);
  const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
  const auto x = random_values(10, 1.0, rng);
  for (const bool simd : {true, false}) {
    Simulator one(c, euler(2, simd, 1)), two(c, euler(2, simd, 2));
    for (Simulator* s : {&one, &two}) {
      s->bind_parameters(p);
      s->bind_input(x);
      s->run();
    }
    EXPECT_EQ(one.state().amplitudes(), two.state().amplitudes());
  }
}

TEST(Euler, RebindingShiftsAndGradients) {
  pqrl::Rng rng(44);
  const Circuit c = random_circuit(5, 40, 5, rng);
  Simulator reused(c, euler(3, true));
  AdjointDifferentiator adjoint(5);
  for (int trial = 0; trial < 3; ++trial) {
    const auto p = random_values(5, 2.0, rng), x = random_values(5, 2.0, rng);
    const auto diagonal = random_values(32, 1.0, rng);
    reused.bind_input(x);
    reused.bind_parameters(p);
    reused.run();
    Simulator fresh(c);
    fresh.bind_parameters(p);
    fresh.bind_input(x);
    fresh.run();
    EXPECT_LT((reused.state().amplitudes() - fresh.state().amplitudes()).norm(), 1e-12);
    // The adjoint pass after an Euler run walks the Euler passes (EulerProgram::backward).
    std::vector<double> got(5), expected(5);
    EXPECT_NEAR(adjoint.gradient(reused, diagonal, got),
                adjoint.gradient(fresh, diagonal, expected), 1e-12);
    for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(got[i], expected[i], 1e-10) << i;
    for (std::size_t op = 0; op < c.size(); ++op) {
      if (!is_rotation(c.ops()[op].gate)) continue;
      reused.run_shifted(op, 0.4);
      fresh.run_shifted(op, 0.4);
      EXPECT_LT((reused.state().amplitudes() - fresh.state().amplitudes()).norm(), 1e-12) << op;
    }
  }
}

// ---- the adjoint pass over the Euler passes (EulerProgram::backward) ------------------

// Gradients (per parameter and per op) of `c` through the Euler passes with `options`
// against the op-by-op adjoint pass (itself checked against finite differences and the
// parameter-shift rule in adjoint_test.cpp).
void expect_euler_gradients_match(const Circuit& c, const SimulatorOptions& options,
                                  const std::vector<double>& p, const std::vector<double>& x,
                                  const std::vector<double>& diagonal) {
  const int n = c.num_qubits();
  Simulator reference(c);
  reference.bind_parameters(p);
  reference.bind_input(x);
  reference.run();
  AdjointDifferentiator adjoint(n);
  std::vector<double> expected(p.size()), per_op_expected(c.size());
  const double value = adjoint.gradient(reference, diagonal, expected);
  adjoint.angle_gradient(reference, diagonal, per_op_expected);
  Simulator sim(c, options);
  sim.bind_parameters(p);
  sim.bind_input(x);
  sim.run();
  ASSERT_NE(sim.euler(), nullptr);
  std::vector<double> got(p.size()), per_op(c.size());
  EXPECT_NEAR(adjoint.gradient(sim, diagonal, got), value, 1e-12);
  adjoint.angle_gradient(sim, diagonal, per_op);
  const std::string where = std::to_string(n) +
                            " qubits, k = " + std::to_string(options.fusion_qubits) + ", simd " +
                            std::to_string(options.execution.simd) + ", cache 2^" +
                            std::to_string(options.execution.cache_qubits);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_NEAR(got[i], expected[i], 1e-10) << where << ", p" << i;
  for (std::size_t i = 0; i < c.size(); ++i)
    EXPECT_NEAR(per_op[i], per_op_expected[i], 1e-10)
        << where << ", op " << i << ": " << describe(c.ops()[i]);
}

TEST(EulerAdjoint, RandomCircuitsMatchTheOpByOpAdjointPass) {
  pqrl::Rng rng(51);
  for (int n = 1; n <= 7; ++n) {
    for (int trial = 0; trial < 3; ++trial) {
      const Circuit c = random_circuit(n, 50, 6, rng);
      // Trial 2: every parameter 0, so every trainable angle is 0 and runs of trainable
      // rotations are degenerate (s = 0 in the Euler decomposition).
      auto p = random_values(6, 2.0, rng);
      if (trial == 2) std::fill(p.begin(), p.end(), 0.0);
      const auto x = random_values(static_cast<std::size_t>(n), 1.5, rng);
      const auto diagonal = random_values(std::size_t{1} << n, 1.0, rng);
      for (int k = 2; k <= max_fusion_qubits; ++k)
        for (const bool simd : {true, false})
          expect_euler_gradients_match(c, euler(k, simd), p, x, diagonal);
    }
  }
}

// Cache chunks of 2^2…2^5 amplitudes on small circuits, so the backward sweep runs the
// chunked groups, the gathered groups and the single passes; the layered ansatz at 11 and
// 14 qubits with the default chunks.
TEST(EulerAdjoint, CacheBlockingAndTheLayeredAnsatzMatchTheOpByOpAdjointPass) {
  pqrl::Rng rng(52);
  for (const int n : {5, 7, 8}) {
    for (int trial = 0; trial < 2; ++trial) {
      const Circuit c = trial == 0 ? layered(n, 2) : random_circuit(n, 80, 6, rng);
      const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
      const auto x = random_values(static_cast<std::size_t>(n), 1.5, rng);
      const auto diagonal = random_values(std::size_t{1} << n, 1.0, rng);
      for (const int cache : {2, 3, 4, 5}) {
        for (const bool simd : {true, false}) {
          for (const int k : {2, 4}) {
            SimulatorOptions o = euler(k, simd, 2);
            o.execution.cache_qubits = cache;
            expect_euler_gradients_match(c, o, p, x, diagonal);
          }
        }
      }
    }
  }
  for (const int n : {11, 14}) {
    const Circuit c = layered(n, 2);
    const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
    const auto x = random_values(static_cast<std::size_t>(n), 1.5, rng);
    const auto diagonal = random_values(std::size_t{1} << n, 1.0, rng);
    expect_euler_gradients_match(c, euler(2, true), p, x, diagonal);
    expect_euler_gradients_match(c, euler(3, false), p, x, diagonal);
  }
}

TEST(EulerAdjoint, ThreadsGiveTheSameBits) {
  pqrl::Rng rng(53);
  const Circuit c = layered(10, 2);
  const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
  const auto x = random_values(10, 1.0, rng);
  const auto diagonal = random_values(std::size_t{1} << 10, 1.0, rng);
  AdjointDifferentiator adjoint(10);
  for (const bool simd : {true, false}) {
    for (const int cache : {3, 14}) {
      std::vector<std::vector<double>> gradients;
      std::vector<double> values;
      for (const int threads : {1, 2, 3}) {
        SimulatorOptions o = euler(2, simd, threads);
        o.execution.cache_qubits = cache;
        Simulator sim(c, o);
        sim.bind_parameters(p);
        sim.bind_input(x);
        sim.run();
        std::vector<double> g(p.size());
        values.push_back(adjoint.gradient(sim, diagonal, g));
        gradients.push_back(g);
      }
      EXPECT_EQ(values[0], values[1]);
      EXPECT_EQ(values[0], values[2]);
      EXPECT_EQ(gradients[0], gradients[1]) << "simd " << simd << ", cache 2^" << cache;
      EXPECT_EQ(gradients[0], gradients[2]) << "simd " << simd << ", cache 2^" << cache;
    }
  }
}

// The backward sweep runs the real blocks on high bits in place, chunk by chunk (not on
// copied chunks as the forward does): at 12 qubits with chunks of 2^7 amplitudes the blocks
// on bits 7…11 form gathered groups. Gradients match the op-by-op pass, and 1, 2 or 3
// threads give the same bits.
TEST(EulerAdjoint, InPlaceGatheredChunksMatchAndThreadsGiveTheSameBits) {
  pqrl::Rng rng(54);
  const int n = 12;
  const Circuit c = layered(n, 2);
  const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
  const auto x = random_values(static_cast<std::size_t>(n), 1.0, rng);
  const auto diagonal = random_values(std::size_t{1} << n, 1.0, rng);
  AdjointDifferentiator adjoint(n);
  for (const bool simd : {true, false}) {
    for (const int cache : {7, 8}) {
      std::vector<std::vector<double>> gradients;
      for (const int threads : {1, 2, 3}) {
        SimulatorOptions o = euler(2, simd, threads);
        o.execution.cache_qubits = cache;
        expect_euler_gradients_match(c, o, p, x, diagonal);
        Simulator sim(c, o);
        sim.bind_parameters(p);
        sim.bind_input(x);
        sim.run();
        std::vector<double> g(p.size());
        adjoint.gradient(sim, diagonal, g);
        gradients.push_back(g);
      }
      EXPECT_EQ(gradients[0], gradients[1]) << "simd " << simd << ", cache 2^" << cache;
      EXPECT_EQ(gradients[0], gradients[2]) << "simd " << simd << ", cache 2^" << cache;
    }
  }
}

TEST(Fusion, BadOptionsThrowNamingTheValue) {
  const Circuit c = layered(3, 1);
  try {
    Simulator sim(c, fused(5, true));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("blocks of 5 qubits outside [2, 4]"));
  }
  EXPECT_THROW(Simulator(c, fused(1, true)), std::invalid_argument);
  try {
    Simulator sim(c, fused(2, true, 0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("threads 0 must be at least 1"));
  }
  try {
    Simulator sim(c, euler(0, true));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("Euler forward pass needs fusion into blocks of [2, 4] qubits, got 0"));
  }
}

}  // namespace
