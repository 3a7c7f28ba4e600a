#pragma once
// The circuit the simulator benchmarks share: the paper's CartPole SOFTMAX-PQC ansatz at
// 4 qubits, and the same layered shape (depth 5, circular trainable Rzz) at other sizes.
#include "pqrl/learners/policies/presets.hpp"

namespace pqrl::benchmarks {

inline learners::policies::PqcModel ansatz_model(int qubits) {
  namespace policies = learners::policies;
  if (qubits == 4) return policies::preset_model("cartpole-softmax", 5);
  policies::PqcModel m;
  m.qubits = qubits;
  m.depth = 5;
  m.topology = policies::Topology::circular;
  m.trainable_entanglement = true;
  m.observables = {{{{0, 1}, 1.0, 0}}, {{{0, 1}, -1.0, 0}}};
  return m;
}

}  // namespace pqrl::benchmarks
