#pragma once
// Random circuits for the simulator tests: every gate kind, every angle source.
#include "pqrl/core/random.hpp"
#include "pqrl/quantum/circuit.hpp"

namespace pqrl::testing {

// A random circuit of `length` ops over all gate kinds, with `params` shared
// trainable parameters and input of length n.
inline quantum::Circuit random_circuit(int n, int length, int params, pqrl::Rng& rng) {
  using namespace quantum;
  Circuit c(n, params, n);
  const auto pick_angle = [&]() {
    switch (pqrl::uniform_below(rng, 3)) {
      case 0:
        return Angle::fixed(pqrl::uniform(rng, -3.0, 3.0));
      case 1:
        return Angle::trainable(
            static_cast<int>(pqrl::uniform_below(rng, static_cast<std::uint64_t>(params))));
      default:
        return Angle::scaled_input(
            static_cast<int>(pqrl::uniform_below(rng, static_cast<std::uint64_t>(params))),
            static_cast<int>(pqrl::uniform_below(rng, static_cast<std::uint64_t>(n))));
    }
  };
  for (int k = 0; k < length; ++k) {
    const int q = static_cast<int>(pqrl::uniform_below(rng, static_cast<std::uint64_t>(n)));
    const auto g = static_cast<Gate>(pqrl::uniform_below(rng, n >= 2 ? 10 : 7));
    if (is_two_qubit(g)) {
      int r = static_cast<int>(pqrl::uniform_below(rng, static_cast<std::uint64_t>(n - 1)));
      if (r >= q) ++r;
      c.add({g, q, r, is_rotation(g) ? pick_angle() : Angle{}});
    } else {
      c.add({g, q, -1, is_rotation(g) ? pick_angle() : Angle{}});
    }
  }
  return c;
}

}  // namespace pqrl::testing
