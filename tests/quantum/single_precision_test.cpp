// The single-precision Euler pass against double: random circuits of every gate kind and
// the layered ansatz, within c·gates·2^-24 in the state's 2-norm (c = 2); threads give the
// same bits; bad options are refused with a message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "pqrl/quantum/single_precision.hpp"
#include "tests/quantum/dense_oracle.hpp"
#include "tests/quantum/random_circuit.hpp"

namespace {

using namespace pqrl::quantum;
using pqrl::testing::random_circuit;
using ::testing::HasSubstr;
using ::testing::Not;

// The paper's layered ansatz (as in fusion_test.cpp): H, per layer Ry·Rz per qubit, a ring
// of trainable Rzz, encoding Ry(λ s_q)·Rz(λ s_q); a last Ry·Rz layer.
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

SinglePrecisionOptions single(int k, bool simd, int threads = 1, int cache = 14) {
  SinglePrecisionOptions o;
  o.fusion_qubits = k;
  o.execution.simd = simd;
  o.execution.threads = threads;
  o.execution.thread_min_qubits = 1;
  o.execution.cache_qubits = cache;
  return o;
}

// The bound: every gate rounds each amplitude it touches a few times in float (relative
// error 2^-24 each), so the state's 2-norm error grows at most linearly in the gate count;
// c = 2 per gate (measured: at most 0.08 per gate on these circuits, the errors of
// different passes adding at random).
double bound(const Circuit& c) {
  return 2.0 * static_cast<double>(c.size()) * std::ldexp(1.0, -24);
}

Eigen::VectorXcd run_single(const Circuit& c, const SinglePrecisionOptions& o,
                            const std::vector<double>& p, const std::vector<double>& x) {
  SinglePrecisionSimulator sim(c, o);
  sim.bind_parameters(p);
  sim.bind_input(x);
  sim.run();
  return sim.state().amplitudes();
}

Eigen::VectorXcd run_double(const Circuit& c, const std::vector<double>& p,
                            const std::vector<double>& x) {
  Simulator sim(c);
  sim.bind_parameters(p);
  sim.bind_input(x);
  sim.run();
  return sim.state().amplitudes();
}

TEST(SinglePrecision, RandomCircuitsMatchTheDenseProductWithinTheFloatBound) {
  pqrl::Rng rng(61);
  for (int n = 1; n <= 6; ++n) {
    for (int trial = 0; trial < 3; ++trial) {
      const Circuit c = random_circuit(n, 60, 6, rng);
      const auto p = random_values(6, 2.0, rng);
      const auto x = random_values(static_cast<std::size_t>(n), 1.5, rng);
      const Eigen::VectorXcd expected = pqrl::testing::dense_state(c, p, x);
      for (int k = 2; k <= max_fusion_qubits; ++k) {
        for (const bool simd : {true, false}) {
          const double error = (run_single(c, single(k, simd), p, x) - expected).norm();
          EXPECT_LT(error, bound(c)) << n << " qubits, k = " << k << ", simd " << simd << "\n"
                                     << c.to_string();
          // Float, not double: the error is far above double rounding.
          if (n >= 3) {
            EXPECT_GT(error, 1e-12);
          }
        }
      }
    }
  }
}

// Chunks of 2^2…2^5 amplitudes: the real blocks on high bits run in gathered chunks, the
// others chunk by chunk (all three register layouts and the portable fallback).
TEST(SinglePrecision, CacheBlockingMatchesOpByOpWithinTheFloatBound) {
  pqrl::Rng rng(62);
  for (const int n : {5, 7, 9}) {
    for (int trial = 0; trial < 3; ++trial) {
      const Circuit c = trial == 0 ? layered(n, 2) : random_circuit(n, 80, 6, rng);
      const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
      const auto x = random_values(static_cast<std::size_t>(n), 1.5, rng);
      const Eigen::VectorXcd expected = run_double(c, p, x);
      for (const int cache : {2, 3, 4, 5}) {
        for (const bool simd : {true, false}) {
          for (const int threads : {1, 2}) {
            EXPECT_LT((run_single(c, single(2, simd, threads, cache), p, x) - expected).norm(),
                      bound(c))
                << n << " qubits, cache 2^" << cache << ", simd " << simd << "\n"
                << c.to_string();
          }
        }
      }
    }
  }
}

// The layered ansatz to 16 qubits against op by op and the double Euler pass: the state,
// ⟨Z0 Z1⟩ and the norm.
TEST(SinglePrecision, LayeredAnsatzMatchesDoubleWithinTheFloatBound) {
  pqrl::Rng rng(63);
  for (const int n : {2, 3, 5, 8, 11, 14, 16}) {
    const Circuit c = layered(n, 3);
    const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
    const auto x = random_values(static_cast<std::size_t>(n), 1.0, rng);
    Simulator reference(c);
    reference.bind_parameters(p);
    reference.bind_input(x);
    reference.run();
    SimulatorOptions eo;
    eo.fusion_qubits = 2;
    eo.euler = true;
    Simulator euler(c, eo);
    euler.bind_parameters(p);
    euler.bind_input(x);
    euler.run();
    const DiagonalObservable zz = DiagonalObservable::z_sum(
        n, std::vector<ZTerm>{{1.0, n >= 2 ? std::vector<int>{0, 1} : std::vector<int>{0}}});
    for (int k = 2; k <= max_fusion_qubits; ++k) {
      for (const bool simd : {true, false}) {
        SinglePrecisionSimulator sim(c, single(k, simd));
        sim.bind_parameters(p);
        sim.bind_input(x);
        sim.run();
        const StateVector s = sim.state();
        EXPECT_LT((s.amplitudes() - reference.state().amplitudes()).norm(), bound(c))
            << n << " qubits, k = " << k << ", simd " << simd;
        EXPECT_LT((s.amplitudes() - euler.state().amplitudes()).norm(), bound(c));
        // |⟨M⟩ − ⟨M⟩'| ≤ 2·||M||·||ψ − ψ'|| for unit states.
        EXPECT_NEAR(sim.expectation(zz), zz.expectation(reference.state()), 2 * bound(c));
        EXPECT_NEAR(sim.norm_squared(), 1.0, 2 * bound(c));
      }
    }
  }
}

TEST(SinglePrecision, ThreadsGiveTheSameBits) {
  pqrl::Rng rng(64);
  for (const int cache : {3, 14}) {
    const Circuit c = cache == 3 ? random_circuit(9, 120, 6, rng) : layered(12, 2);
    const auto p = random_values(static_cast<std::size_t>(c.num_parameters()), 2.0, rng);
    const auto x = random_values(static_cast<std::size_t>(c.num_qubits()), 1.0, rng);
    for (const bool simd : {true, false}) {
      std::vector<std::vector<std::complex<float>>> states;
      for (const int threads : {1, 2, 3}) {
        SinglePrecisionSimulator sim(c, single(2, simd, threads, cache));
        sim.bind_parameters(p);
        sim.bind_input(x);
        sim.run();
        states.emplace_back(sim.amplitudes().begin(), sim.amplitudes().end());
      }
      for (std::size_t t = 1; t < states.size(); ++t) {
        EXPECT_EQ(std::memcmp(states[0].data(), states[t].data(),
                              states[0].size() * sizeof(std::complex<float>)),
                  0)
            << "cache 2^" << cache << ", simd " << simd << ", threads " << t + 1;
      }
    }
  }
}

// The double state read back is the float state converted; expectations accumulate the
// float amplitudes in double; rebinding gives the bits of a fresh simulator.
TEST(SinglePrecision, ReadBackInDoubleAndRebinding) {
  pqrl::Rng rng(65);
  const Circuit c = random_circuit(6, 60, 5, rng);
  SinglePrecisionSimulator reused(c, single(3, true));
  for (int trial = 0; trial < 3; ++trial) {
    const auto p = random_values(5, 2.0, rng), x = random_values(6, 2.0, rng);
    reused.bind_input(x);
    reused.bind_parameters(p);
    reused.run();
    SinglePrecisionSimulator fresh(c, single(3, true));
    fresh.bind_parameters(p);
    fresh.bind_input(x);
    fresh.run();
    ASSERT_EQ(std::memcmp(reused.amplitudes().data(), fresh.amplitudes().data(),
                          reused.amplitudes().size_bytes()),
              0);
    StateVector s(6);
    reused.copy_state(s);
    for (std::size_t i = 0; i < 64; ++i) {
      EXPECT_EQ(s.amplitudes()[static_cast<Eigen::Index>(i)].real(),
                static_cast<double>(reused.amplitudes()[i].real()));
      EXPECT_EQ(s.amplitudes()[static_cast<Eigen::Index>(i)].imag(),
                static_cast<double>(reused.amplitudes()[i].imag()));
    }
    const auto diagonal = random_values(64, 1.0, rng);
    Eigen::VectorXd d(64);
    for (int i = 0; i < 64; ++i) d[i] = diagonal[static_cast<std::size_t>(i)];
    const DiagonalObservable m = DiagonalObservable::from_diagonal(d);
    // The same products in double as the double observable on the converted state.
    EXPECT_DOUBLE_EQ(reused.expectation(m), m.expectation(s));
    const std::vector<int> q{1, 4};
    EXPECT_DOUBLE_EQ(reused.expectation_z(z_mask(6, q)), expectation_z(s, z_mask(6, q)));
    EXPECT_DOUBLE_EQ(reused.norm_squared(), s.norm_squared());
  }
}

void expect_refused(const SinglePrecisionOptions& o, const std::string& text) {
  try {
    SinglePrecisionSimulator sim(layered(4, 1), o);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(text));
    EXPECT_THAT(e.what(), HasSubstr("single-precision simulator"));
    EXPECT_THAT(e.what(), Not(HasSubstr("::")));
  }
}

TEST(SinglePrecision, BadOptionsAndBindingsAreRefused) {
  expect_refused(single(1, true), "blocks of 1 qubits outside [2, 4]");
  expect_refused(single(5, true), "blocks of 5 qubits outside [2, 4]");
  expect_refused(single(2, true, 0), "threads 0 outside [1, 256]");
  expect_refused(single(2, true, 1000), "threads 1000 outside [1, 256]");
  expect_refused(single(2, true, 1, 0), "cache chunks of 2^0 amplitudes outside [2^1, 2^30]");
  SinglePrecisionSimulator sim(layered(3, 1));
  try {
    sim.run();
    ADD_FAILURE() << "ran unbound";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "single-precision simulator: run: parameters never bound");
  }
  const std::vector<double> two(2, 0.0);
  try {
    sim.bind_parameters(two);
    ADD_FAILURE() << "bound 2 parameters";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("single-precision simulator: 2 parameters, the circuit has"));
  }
  try {
    sim.bind_input(two);
    ADD_FAILURE() << "bound 2 inputs";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "single-precision simulator: input of length 2, the circuit reads 3");
  }
  StateVector wrong(2);
  EXPECT_THROW(sim.copy_state(wrong), std::invalid_argument);
  EXPECT_THROW((void)sim.expectation(DiagonalObservable::z_sum(2, std::vector<ZTerm>{{1.0, {0}}})),
               std::invalid_argument);
}

}  // namespace
