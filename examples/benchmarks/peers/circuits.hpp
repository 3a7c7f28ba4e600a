#pragma once
// The circuits of bench_quantum, as plain gate lists a peer simulator can replay: the
// paper's layered ansatz (H on every qubit; per layer Ry·Rz per qubit, trainable Rzz on
// the circular ring, or all-to-all at 4 qubits as in the CartPole preset, encoding
// Ry(λ s_q)·Rz(λ s_q); a final Ry·Rz layer), the same gate order and gate count as
// learners/policies build_circuit() (122 gates at 4 qubits, 336 at 12, 448 at 16, 560 at 20).
// Angles follow R_P(θ) = exp(-iθP/2); a peer with the opposite sign convention negates them.
#include <cmath>
#include <string>
#include <vector>

namespace peers {

struct Gate {
  std::string name;  // "h", "ry", "rz", "rzz"
  int q0, q1;        // q1 = -1 for one-qubit gates
  double angle;
};

// Depth 5, parameters 0.1·sin(k), input s_q = 0.1·(q + 1) + shift (a new input per call).
inline std::vector<Gate> layered(int n, double shift) {
  std::vector<Gate> g;
  int k = 0;
  const auto p = [&]() { return 0.1 * std::sin(static_cast<double>(++k)); };
  for (int q = 0; q < n; ++q) g.push_back({"h", q, -1, 0.0});
  const auto variational = [&]() {
    for (int q = 0; q < n; ++q) {
      g.push_back({"ry", q, -1, p()});
      g.push_back({"rz", q, -1, p()});
    }
  };
  for (int layer = 0; layer < 5; ++layer) {
    variational();
    if (n == 4) {  // the CartPole preset: all-to-all pairs (i, j), i < j, in that order
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) g.push_back({"rzz", i, j, p()});
    } else {
      for (int q = 0; q < n; ++q) g.push_back({"rzz", q, (q + 1) % n, p()});
    }
    for (int q = 0; q < n; ++q) {
      const double s = 0.1 * (q + 1) + shift;
      g.push_back({"ry", q, -1, p() * s});
      g.push_back({"rz", q, -1, p() * s});
    }
  }
  variational();
  return g;
}

}  // namespace peers
