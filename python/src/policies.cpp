// Bindings of the SOFTMAX-PQC / RAW-PQC policies (presets, model files, flat parameters
// in the layout of pqc_model.hpp) and of pqrl::Rng. Batched evaluations release the GIL.
#include <fmt/format.h>

#include <array>
#include <memory>
#include <string>

#include "common.hpp"
#include "pqrl/core/random.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policies/presets.hpp"

namespace pqrl::python {

namespace {

namespace pol = learners::policies;
using InputArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

class CorePqcPolicy {
 public:
  CorePqcPolicy(const std::string& model_json, std::optional<InputArray> parameters,
                std::uint64_t init_seed)
      : model_(pol::model_from_json(nlohmann::json::parse(model_json))) {
    Eigen::VectorXd p;
    if (parameters) {
      p = from_numpy(*parameters, "parameters");
    } else {
      Rng init(init_seed);
      p = pol::initial_parameters(model_, init);
    }
    policy_ = pol::make_pqc_policy(model_, p);
  }

  std::string model_json() const { return pol::to_json(model_).dump(); }
  int num_actions() const { return policy_->num_actions(); }
  long input_dim() const { return static_cast<long>(policy_->input_dim()); }
  long num_parameters() const { return static_cast<long>(policy_->num_parameters()); }
  bool is_softmax() const { return model_.kind == pol::PolicyKind::softmax; }
  py::list groups() const {
    py::list out;
    for (const auto& g : policy_->parameter_groups()) {
      out.append(py::make_tuple(g.name, static_cast<long>(g.offset), static_cast<long>(g.size)));
    }
    return out;
  }
  py::array_t<double> parameters() const { return to_numpy(policy_->parameters()); }
  void set_parameters(const InputArray& p) { policy_->set_parameters(from_numpy(p, "parameters")); }
  double beta() const { return policy_->beta(); }
  void set_beta(double beta) { policy_->set_beta(beta); }
  std::string simulator() const {
    return std::string(pol::circuit_simulation_name(policy_->simulation()));
  }
  void set_simulator(const std::string& name) {
    policy_->set_simulation(pol::parse_circuit_simulation(name));
  }

  py::array_t<double> probabilities(const InputArray& s) {
    policy_->probabilities(from_numpy(s, "observation"), buffer_);
    return to_numpy(buffer_);
  }
  py::array_t<double> expectations(const InputArray& s) {
    policy_->expectations(from_numpy(s, "observation"), buffer_);
    return to_numpy(buffer_);
  }
  py::tuple grad_log_prob(const InputArray& s, int action) {
    const double log_prob = policy_->grad_log_prob(from_numpy(s, "observation"), action, gradient_);
    return py::make_tuple(log_prob, to_numpy(gradient_));
  }
  int sample(const InputArray& s, Rng& rng) {
    return learners::sample_action(*policy_, from_numpy(s, "observation"), rng, buffer_);
  }

  py::array_t<double> probabilities_batch(const InputArray& inputs) {
    const auto [b, n] = check_batch(inputs);
    const int a = policy_->num_actions();
    py::array_t<double> out({b, static_cast<py::ssize_t>(a)});
    double* o = out.mutable_data();
    const double* in = inputs.data();
    if (auto* softmax = dynamic_cast<pol::SoftmaxPqcPolicy*>(policy_.get())) {
      // One vectorised run for all rows (the same bits as row by row).
      py::gil_scoped_release release;
      softmax->probabilities_batch(std::span<const double>(in, static_cast<std::size_t>(b * n)),
                                   static_cast<std::size_t>(b),
                                   std::span<double>(o, static_cast<std::size_t>(b * a)));
    } else {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < b; ++i) {
        input_ = Eigen::Map<const Eigen::VectorXd>(in + i * n, n);
        policy_->probabilities(input_, buffer_);
        std::copy(buffer_.data(), buffer_.data() + a, o + i * a);
      }
    }
    return out;
  }

  py::tuple grad_log_prob_batch(
      const InputArray& inputs,
      const py::array_t<long long, py::array::c_style | py::array::forcecast>& actions) {
    const auto [b, n] = check_batch(inputs);
    if (actions.ndim() != 1 || actions.shape(0) != b) {
      throw py::value_error(
          fmt::format("grad_log_prob_batch: expected {} actions in a 1-D array", b));
    }
    const auto p = static_cast<py::ssize_t>(policy_->num_parameters());
    py::array_t<double> log_probs(b);
    py::array_t<double> grads({b, p});
    double* lp = log_probs.mutable_data();
    double* g = grads.mutable_data();
    const double* in = inputs.data();
    const long long* act = actions.data();
    if (auto* softmax = dynamic_cast<pol::SoftmaxPqcPolicy*>(policy_.get())) {
      // One batched forward and adjoint pass for all rows (the same bits as row by row).
      std::vector<int> a(static_cast<std::size_t>(b));
      for (py::ssize_t i = 0; i < b; ++i) {
        if (act[i] < 0 || act[i] >= policy_->num_actions()) {
          throw py::index_error(
              fmt::format("grad_log_prob_batch: action {} (row {}) outside [0, {})", act[i], i,
                          policy_->num_actions()));
        }
        a[static_cast<std::size_t>(i)] = static_cast<int>(act[i]);
      }
      {
        py::gil_scoped_release release;
        softmax->grad_log_prob_batch(std::span<const double>(in, static_cast<std::size_t>(b * n)),
                                     a, std::span<double>(lp, static_cast<std::size_t>(b)),
                                     std::span<double>(g, static_cast<std::size_t>(b * p)));
      }
      return py::make_tuple(log_probs, grads);
    }
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < b; ++i) {
        input_ = Eigen::Map<const Eigen::VectorXd>(in + i * n, n);
        lp[i] = policy_->grad_log_prob(input_, static_cast<int>(act[i]), gradient_);
        std::copy(gradient_.data(), gradient_.data() + p, g + i * p);
      }
    }
    return py::make_tuple(log_probs, grads);
  }

 private:
  std::pair<py::ssize_t, py::ssize_t> check_batch(const InputArray& inputs) const {
    if (inputs.ndim() != 2 || inputs.shape(1) != policy_->input_dim()) {
      throw py::value_error(
          fmt::format("expected a 2-D array of inputs with {} columns", policy_->input_dim()));
    }
    return {inputs.shape(0), inputs.shape(1)};
  }

  pol::PqcModel model_;
  std::unique_ptr<pol::PqcPolicy> policy_;
  Eigen::VectorXd buffer_, gradient_, input_;
};

}  // namespace

void bind_policies(py::module_& m) {
  py::class_<Rng>(m, "Rng",
                  "pqrl's seeded generator (xoshiro256**, seeded through splitmix64), the one "
                  "the C++ library draws from.")
      .def(py::init<std::uint64_t>(), py::arg("seed"))
      .def(
          "next_u64", [](Rng& r) { return r(); }, "The next 64 random bits.")
      .def(
          "uniform", [](Rng& r) { return uniform01(r); }, "A double uniform in [0, 1).")
      .def_property(
          "state", [](const Rng& r) { return r.state(); },
          [](Rng& r, const std::array<std::uint64_t, 4>& s) { r = Rng::from_state(s); },
          "The four state words (for pickling).")
      .def(py::pickle([](const Rng& r) { return py::make_tuple(r.state()); },
                      [](const py::tuple& t) {
                        return Rng::from_state(t[0].cast<std::array<std::uint64_t, 4>>());
                      }));

  m.def("preset_names", &pol::preset_names, "Every PQC preset name.");
  m.def(
      "preset_model_json",
      [](const std::string& name, int depth, int qubits) {
        return pol::to_json(pol::preset_model(name, depth, qubits)).dump();
      },
      py::arg("name"), py::arg("depth") = 0, py::arg("qubits") = 0,
      "The preset model as JSON text (the format of `pqrl pqc preset`).");
  m.def(
      "preset_info",
      [](const std::string& name) {
        const auto info = pol::preset_info(name);
        py::dict d;
        d["name"] = info.name;
        d["environment"] = info.environment;
        d["paper_depths"] = info.paper_depths;
        d["default_depth"] = info.default_depth;
        d["paper_qubits"] = info.paper_qubits;
        return d;
      },
      py::arg("name"), "What Tables 2-3 of the paper list for a preset.");

  py::class_<CorePqcPolicy>(m, "CorePqcPolicy", py::dynamic_attr(),
                            "A SOFTMAX-PQC or RAW-PQC policy (use pqrl.PqcPolicy).")
      .def(py::init<std::string, std::optional<InputArray>, std::uint64_t>(), py::arg("model_json"),
           py::arg("parameters"), py::arg("init_seed"))
      .def_property_readonly("model_json", &CorePqcPolicy::model_json)
      .def_property_readonly("num_actions", &CorePqcPolicy::num_actions)
      .def_property_readonly("input_dim", &CorePqcPolicy::input_dim)
      .def_property_readonly("num_parameters", &CorePqcPolicy::num_parameters)
      .def_property_readonly("is_softmax", &CorePqcPolicy::is_softmax)
      .def_property_readonly("_groups", &CorePqcPolicy::groups)
      .def_property("parameters", &CorePqcPolicy::parameters, &CorePqcPolicy::set_parameters,
                    "The flat parameter vector (groups phi, theta, lambda, w in order).")
      .def_property("beta", &CorePqcPolicy::beta, &CorePqcPolicy::set_beta,
                    "Inverse temperature of SOFTMAX-PQC (1 for RAW-PQC, which has none).")
      .def_property("simulator", &CorePqcPolicy::simulator, &CorePqcPolicy::set_simulator,
                    "How the circuit runs: 'op-by-op' (the default, the same bits everywhere) "
                    "or 'fused' (the Euler pass from 8 qubits; equal to rounding).")
      .def("probabilities", &CorePqcPolicy::probabilities, py::arg("obs"), "π(·|obs) as an array.")
      .def("expectations", &CorePqcPolicy::expectations, py::arg("obs"),
           "<O_a> (SOFTMAX) or <P_a> (RAW) for every action.")
      .def("_grad_log_prob", &CorePqcPolicy::grad_log_prob, py::arg("obs"), py::arg("action"))
      .def("_sample", &CorePqcPolicy::sample, py::arg("obs"), py::arg("rng"))
      .def("probabilities_batch", &CorePqcPolicy::probabilities_batch, py::arg("inputs"),
           "π(·|s) for every row of a 2-D array (rows × actions); releases the GIL.")
      .def("grad_log_prob_batch", &CorePqcPolicy::grad_log_prob_batch, py::arg("inputs"),
           py::arg("actions"),
           "(log π(a_i|s_i) per row, ∇log π per row as rows × parameters); releases the GIL.");
}

}  // namespace pqrl::python
