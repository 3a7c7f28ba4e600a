#include "pqrl/quantum/noise.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "pqrl/core/json_read.hpp"
#include "pqrl/quantum/kernels.hpp"

namespace pqrl::quantum {

namespace {

constexpr const char* channel_list =
    "depolarizing, depolarizing1, depolarizing2, amplitude-damping or readout";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

void check_probability(double p, std::string_view what, std::string_view channel) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("{}: {} probability {} is outside [0, 1]", what, channel, p));
  }
}

// Pauli k (1 = X, 2 = Y, 3 = Z) on bit b of a pure state.
void apply_pauli(double* a, std::uint64_t dim, unsigned b, int k) noexcept {
  if (k == 1) kernels::x(a, dim, b);
  if (k == 2) kernels::y(a, dim, b);
  if (k == 3) kernels::z(a, dim, b);
}

// Divides the state by its norm.
void normalise(StateVector& state) noexcept {
  const double scale = 1.0 / std::sqrt(state.norm_squared());
  for (auto& x : state.span()) x *= scale;
}

}  // namespace

void check_noise_model(const NoiseModel& noise, std::string_view what) {
  check_probability(noise.depolarizing1, what, "depolarizing1");
  check_probability(noise.depolarizing2, what, "depolarizing2");
  check_probability(noise.amplitude_damping, what, "amplitude-damping");
  check_probability(noise.readout, what, "readout");
}

NoiseModel NoiseModel::parse(std::string_view spec) {
  NoiseModel model;
  spec = trim(spec);
  if (spec.empty() || spec == "none") return model;
  bool seen[4] = {false, false, false, false};
  const auto mark = [&](int slot, std::string_view item) {
    static constexpr const char* names[4] = {"depolarizing1", "depolarizing2", "amplitude-damping",
                                             "readout"};
    if (seen[slot]) {
      throw std::invalid_argument(
          fmt::format("noise model: '{}' sets {} a second time", item, names[slot]));
    }
    seen[slot] = true;
  };
  while (true) {
    const auto comma = spec.find(',');
    const std::string_view item = trim(spec.substr(0, comma));
    const auto colon = item.find(':');
    const std::string_view name = trim(item.substr(0, colon));
    if (name != "depolarizing" && name != "depolarizing1" && name != "depolarizing2" &&
        name != "amplitude-damping" && name != "readout") {
      throw std::invalid_argument(fmt::format(
          "noise model: unknown channel '{}' in '{}' (expected {})", name, item, channel_list));
    }
    if (colon == std::string_view::npos) {
      throw std::invalid_argument(fmt::format(
          "noise model: '{}' has no probability (expected CHANNEL:PROBABILITY, e.g. {}:0.01)", item,
          name));
    }
    const std::string_view text = trim(item.substr(colon + 1));
    double p = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), p);
    if (text.empty() || ec != std::errc{} || end != text.data() + text.size()) {
      throw std::invalid_argument(fmt::format(
          "noise model: {} probability '{}' is not a number (expected a number in [0, 1])", name,
          text));
    }
    if (!(p >= 0.0 && p <= 1.0)) {
      throw std::invalid_argument(
          fmt::format("noise model: {} probability {} is outside [0, 1]", name, text));
    }
    if (name == "depolarizing" || name == "depolarizing1") {
      mark(0, item);
      model.depolarizing1 = p;
    }
    if (name == "depolarizing" || name == "depolarizing2") {
      mark(1, item);
      model.depolarizing2 = p;
    }
    if (name == "amplitude-damping") {
      mark(2, item);
      model.amplitude_damping = p;
    }
    if (name == "readout") {
      mark(3, item);
      model.readout = p;
    }
    if (comma == std::string_view::npos) break;
    spec.remove_prefix(comma + 1);
  }
  return model;
}

NoiseModel NoiseModel::from_json(const nlohmann::json& json, const std::string& context) {
  JsonFields fields(json, context);
  NoiseModel model;
  double both = 0.0;
  if (fields.read("depolarizing", both, 0.0, 1.0)) {
    if (fields.has("depolarizing1") || fields.has("depolarizing2")) {
      fields.fail("depolarizing",
                  "sets depolarizing1 and depolarizing2: give either it or them, not both");
    }
    model.depolarizing1 = model.depolarizing2 = both;
  }
  fields.read("depolarizing1", model.depolarizing1, 0.0, 1.0);
  fields.read("depolarizing2", model.depolarizing2, 0.0, 1.0);
  fields.read("amplitude_damping", model.amplitude_damping, 0.0, 1.0);
  fields.read("readout", model.readout, 0.0, 1.0);
  fields.finish();
  return model;
}

std::string NoiseModel::to_string() const {
  if (noiseless()) return "none";
  std::string out;
  const auto add = [&](const char* name, double p) {
    if (p == 0.0) return;
    if (!out.empty()) out += ',';
    out += fmt::format("{}:{}", name, p);
  };
  if (depolarizing1 == depolarizing2) {
    add("depolarizing", depolarizing1);
  } else {
    add("depolarizing1", depolarizing1);
    add("depolarizing2", depolarizing2);
  }
  add("amplitude-damping", amplitude_damping);
  add("readout", readout);
  return out;
}

Eigen::VectorXd readout_diagonal(const Eigen::VectorXd& diagonal, int num_qubits, double p) {
  Eigen::VectorXd m = diagonal;
  const std::uint64_t dim = std::uint64_t{1} << num_qubits;
  // One qubit at a time: the flips are independent, so the confusion matrix is the
  // tensor product of the 2×2 [[1-p, p], [p, 1-p]].
  for (int b = 0; b < num_qubits; ++b) {
    const std::uint64_t mask = std::uint64_t{1} << b;
    for (std::uint64_t i = 0; i < dim; ++i) {
      if (i & mask) continue;
      const auto i0 = static_cast<Eigen::Index>(i), i1 = static_cast<Eigen::Index>(i | mask);
      const double m0 = m[i0], m1 = m[i1];
      m[i0] = (1.0 - p) * m0 + p * m1;
      m[i1] = p * m0 + (1.0 - p) * m1;
    }
  }
  return m;
}

NoisyTrajectorySimulator::NoisyTrajectorySimulator(Circuit circuit, NoiseModel noise)
    : simulator_(std::move(circuit)),
      noise_(noise),
      state_(simulator_.num_qubits()),
      sampler_(simulator_.num_qubits()),
      parameters_bound_(simulator_.circuit().num_parameters() == 0),
      input_bound_(simulator_.circuit().input_dim() == 0) {
  check_noise_model(noise_, "noisy trajectory simulator");
  sqrt_gamma_ = std::sqrt(noise_.amplitude_damping);
  sqrt_keep_ = std::sqrt(1.0 - noise_.amplitude_damping);
}

void NoisyTrajectorySimulator::bind_parameters(std::span<const double> parameters) {
  simulator_.bind_parameters(parameters);
  parameters_bound_ = true;
}

void NoisyTrajectorySimulator::bind_input(std::span<const double> input) {
  simulator_.bind_input(input);
  input_bound_ = true;
}

void NoisyTrajectorySimulator::depolarize1(double* a, unsigned b, Rng& rng) noexcept {
  const double p = noise_.depolarizing1;
  const double u = uniform01(rng);
  if (u >= p) return;
  // u / p is uniform on [0, 1) given u < p: it picks the Pauli without a second draw.
  const int k = 1 + std::min(2, static_cast<int>(u / p * 3.0));
  apply_pauli(a, state_.dimension(), b, k);
}

void NoisyTrajectorySimulator::depolarize2(double* a, unsigned b0, unsigned b1, Rng& rng) noexcept {
  const double p = noise_.depolarizing2;
  const double u = uniform01(rng);
  if (u >= p) return;
  const int k = 1 + std::min(14, static_cast<int>(u / p * 15.0));  // P_a ⊗ P_b, k = 4a + b ≠ 0
  apply_pauli(a, state_.dimension(), b0, k / 4);
  apply_pauli(a, state_.dimension(), b1, k % 4);
}

void NoisyTrajectorySimulator::damp(double* a, unsigned b, Rng& rng) noexcept {
  using kernels::load;
  using kernels::store;
  using kernels::v2d;
  const double gamma = noise_.amplitude_damping;
  const std::uint64_t dim = state_.dimension();
  // The state is kept unnormalised with its norm² tracked (renormalising the no-jump
  // branch K0 gate by gate would cost a pass over every amplitude), so the branch
  // probability γ·P(1) = γ·s1 / norm² needs only the bit-1 half of the amplitudes.
  double s1 = 0.0;
  kernels::for_pairs(a, dim, b, [&](double*, double* q) {
    const v2d y = load(q);
    s1 += y[0] * y[0] + y[1] * y[1];
  });
  const double jump = gamma * s1;
  if (uniform01(rng) * norm_squared_ < jump) {
    const double r = sqrt_gamma_;
    kernels::for_pairs(a, dim, b, [&](double* p, double* q) {
      store(p, r * load(q));
      store(q, v2d{0.0, 0.0});
    });
    norm_squared_ = jump;
  } else {
    const double r = sqrt_keep_;
    kernels::for_pairs(a, dim, b, [&](double*, double* q) { store(q, r * load(q)); });
    norm_squared_ -= jump;
  }
  // After a large relative loss the subtraction has lost digits, and a tiny norm would
  // underflow: renormalise exactly (rare; never in a run where γ·P(1) stays small).
  if (norm_squared_ < 1e-3) {
    normalise(state_);
    norm_squared_ = 1.0;
  }
}

void NoisyTrajectorySimulator::set_shift(std::size_t op, double shift) {
  const auto& ops = simulator_.circuit().ops();
  if (op >= ops.size()) {
    throw std::out_of_range(
        fmt::format("noisy trajectory simulator: op {} outside [0, {})", op, ops.size()));
  }
  if (!is_rotation(ops[op].gate)) {
    throw std::invalid_argument(
        fmt::format("noisy trajectory simulator: op {} is not a rotation", op));
  }
  const double half = 0.5 * (simulator_.angle(op) + shift);
  shifted_cos_ = std::cos(half);
  shifted_sin_ = std::sin(half);
  shifted_op_ = op;
}

void NoisyTrajectorySimulator::expectations(std::span<const DiagonalObservable> observables,
                                            int trajectories, Rng& rng, Eigen::VectorXd& means) {
  if (trajectories < 1) {
    throw std::invalid_argument(fmt::format(
        "noisy trajectory simulator: {} trajectories (expected at least 1)", trajectories));
  }
  std::vector<Eigen::VectorXd> diagonals;
  diagonals.reserve(observables.size());
  for (const auto& o : observables) {
    if (o.num_qubits() != simulator_.num_qubits()) {
      throw std::invalid_argument(
          fmt::format("noisy trajectory simulator: observable on {} qubits, the circuit has {}",
                      o.num_qubits(), simulator_.num_qubits()));
    }
    diagonals.push_back(
        noise_.readout > 0.0
            ? readout_diagonal(o.diagonal(), simulator_.num_qubits(), noise_.readout)
            : o.diagonal());
  }
  means = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(observables.size()));
  for (int t = 0; t < trajectories; ++t) {
    run_trajectory(rng);
    for (std::size_t i = 0; i < diagonals.size(); ++i) {
      means[static_cast<Eigen::Index>(i)] += expectation_diagonal(
          state_, std::span<const double>(diagonals[i].data(),
                                          static_cast<std::size_t>(diagonals[i].size())));
    }
  }
  means /= static_cast<double>(trajectories);
}

void NoisyTrajectorySimulator::run_trajectory(Rng& rng) {
  if (!parameters_bound_) {
    throw std::logic_error("noisy trajectory simulator: run: parameters never bound");
  }
  if (!input_bound_) throw std::logic_error("noisy trajectory simulator: run: input never bound");
  state_.set_zero_state();
  norm_squared_ = 1.0;
  double* a = state_.real_data();
  const int n = simulator_.num_qubits();
  const auto& ops = simulator_.circuit().ops();
  const bool damping = noise_.amplitude_damping > 0.0;
  const std::uint64_t dim = state_.dimension();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const Op& op = ops[k];
    const unsigned b0 = bit_of(n, op.qubit0);
    const bool two = is_two_qubit(op.gate);
    const unsigned b1 = two ? bit_of(n, op.qubit1) : 0u;
    // The dispatch Simulator::apply_op uses, inlined here (a call per gate is a
    // measurable share of a 4-qubit pass); the same kernels and bound cos/sin.
    const bool shifted = k == shifted_op_;
    kernels::apply_gate(a, dim, op.gate, b0, b1, shifted ? shifted_cos_ : simulator_.cos_half(k),
                        shifted ? shifted_sin_ : simulator_.sin_half(k));
    if (two) {
      if (noise_.depolarizing2 > 0.0) depolarize2(a, b0, b1, rng);
      if (damping) {
        damp(a, b0, rng);
        damp(a, b1, rng);
      }
    } else {
      if (noise_.depolarizing1 > 0.0) depolarize1(a, b0, rng);
      if (damping) damp(a, b0, rng);
    }
  }
  if (damping) normalise(state_);
}

TrajectoryEstimate NoisyTrajectorySimulator::expectation(const DiagonalObservable& observable,
                                                         int trajectories, Rng& rng) {
  if (trajectories < 1) {
    throw std::invalid_argument(fmt::format(
        "noisy trajectory simulator: {} trajectories (expected at least 1)", trajectories));
  }
  if (observable.num_qubits() != simulator_.num_qubits()) {
    throw std::invalid_argument(
        fmt::format("noisy trajectory simulator: observable on {} qubits, the circuit has {}",
                    observable.num_qubits(), simulator_.num_qubits()));
  }
  const Eigen::VectorXd diagonal =
      noise_.readout > 0.0
          ? readout_diagonal(observable.diagonal(), simulator_.num_qubits(), noise_.readout)
          : observable.diagonal();
  const std::span<const double> m(diagonal.data(), static_cast<std::size_t>(diagonal.size()));
  // Welford's running mean and variance: T equal values give that value exactly.
  double mean = 0.0, m2 = 0.0;
  for (int t = 1; t <= trajectories; ++t) {
    run_trajectory(rng);
    const double v = expectation_diagonal(state_, m);
    const double delta = v - mean;
    mean += delta / t;
    m2 += delta * (v - mean);
  }
  TrajectoryEstimate out;
  out.mean = mean;
  out.trajectories = trajectories;
  out.standard_error = trajectories > 1 ? std::sqrt(m2 / (trajectories - 1) / trajectories) : 0.0;
  return out;
}

void NoisyTrajectorySimulator::sample(int shots, Rng& rng, std::vector<std::uint64_t>& outcomes) {
  if (shots < 1) {
    throw std::invalid_argument(
        fmt::format("noisy trajectory simulator: {} shots (expected at least 1)", shots));
  }
  outcomes.resize(static_cast<std::size_t>(shots));
  const int n = simulator_.num_qubits();
  for (auto& outcome : outcomes) {
    run_trajectory(rng);
    sampler_.sample(state_, 1, rng, one_shot_);
    std::uint64_t bits = one_shot_[0];
    if (noise_.readout > 0.0) {
      for (int b = 0; b < n; ++b) {
        if (bernoulli(rng, noise_.readout)) bits ^= std::uint64_t{1} << b;
      }
    }
    outcome = bits;
  }
}

}  // namespace pqrl::quantum
