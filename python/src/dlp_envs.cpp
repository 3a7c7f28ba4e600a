// Bindings of the three DLP environments through their public constructors. An
// observation is (x as a Python int, the bits of x as a float64 array, most significant
// first, of length bit_length(p), and the shown label: +1, -1 or 0). The record of logs
// stays protected exactly as it is from classical C++ code: nothing here names
// envs::SimulationOracleAccess.
#include <NTL/ZZ.h>
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/envs/dlp/cliffwalk_dlp.hpp"
#include "pqrl/envs/dlp/deterministic_dlp.hpp"
#include "pqrl/envs/dlp/sl_dlp.hpp"
#include "vector_core.hpp"

namespace pqrl::python {

namespace {

template <class T>
T get_or(const py::dict& d, const char* key, T fallback) {
  return d.contains(key) && !d[key].is_none() ? d[key].cast<T>() : fallback;
}

std::unique_ptr<envs::DlpEnv> make_dlp_env(const std::string& kind, const dlp::BigInt& p,
                                           const dlp::BigInt& g, const dlp::BigInt& s,
                                           const py::dict& config) {
  dlp::Group group(p);
  if (kind == "SL-DLP") {
    envs::SlDlpConfig c;
    c.horizon = get_or<int>(config, "horizon", c.horizon);
    c.gamma = get_or<double>(config, "gamma", c.gamma);
    return std::make_unique<envs::SlDlp>(std::move(group), g, s, c);
  }
  if (kind == "Cliffwalk-DLP") {
    envs::CliffwalkDlpConfig c;
    c.delta = get_or<double>(config, "delta", c.delta);
    c.gamma = get_or<double>(config, "gamma", c.gamma);
    if (config.contains("horizon") && !config["horizon"].is_none())
      c.horizon = config["horizon"].cast<int>();
    c.max_group_operations_per_log = get_or<std::uint64_t>(config, "max_group_operations_per_log",
                                                           c.max_group_operations_per_log);
    return std::make_unique<envs::CliffwalkDlp>(std::move(group), g, s, c);
  }
  if (kind == "Deterministic-DLP") {
    envs::DeterministicDlpConfig c;
    c.k = get_or<int>(config, "k", c.k);
    return std::make_unique<envs::DeterministicDlp>(std::move(group), g, s, c);
  }
  throw py::value_error(fmt::format("unknown DLP environment '{}'", kind));
}

class CoreDlpEnv {
 public:
  CoreDlpEnv(std::string kind, dlp::BigInt p, dlp::BigInt g, dlp::BigInt s, py::dict config)
      : kind_(std::move(kind)),
        p_(std::move(p)),
        g_(std::move(g)),
        s_(std::move(s)),
        config_(config),
        env_(make_dlp_env(kind_, p_, g_, s_, config)),
        bits_(NTL::NumBits(p_)) {}

  const std::string& kind() const { return kind_; }
  const dlp::BigInt& p() const { return env_->p(); }
  const dlp::BigInt& g() const { return env_->g(); }
  const dlp::BigInt& s() const { return s_; }
  double gamma() const { return env_->gamma(); }
  py::dict config() const { return config_; }
  long bits() const { return bits_; }

  py::tuple reset(std::optional<std::uint64_t> seed) {
    if (seed) {
      seed_ = seed;
      journal_.clear();
      return observe(env_->reset(*seed));
    }
    journal_.push_back(-1);
    return observe(env_->reset());
  }

  py::tuple step(int action) {
    const envs::DlpStepResult r = env_->step(action);
    journal_.push_back(action);
    return py::make_tuple(observe(r.observation), r.reward, r.terminated, r.truncated, py::dict());
  }

  py::tuple journal() const {
    return py::make_tuple(seed_ ? py::cast(*seed_) : py::none(), py::cast(journal_));
  }

  void replay(const py::tuple& journal) {
    const py::object seed = journal[0];
    if (!seed.is_none()) reset(seed.cast<std::uint64_t>());
    for (int a : journal[1].cast<std::vector<int>>()) {
      if (a < 0) {
        reset(std::nullopt);
      } else {
        env_->step(a);
        journal_.push_back(a);
      }
    }
  }

 private:
  // (x, bits of x most significant first, label).
  py::tuple observe(const envs::DlpObservation& o) const {
    py::array_t<double> bits(bits_);
    double* out = bits.mutable_data();
    for (long i = 0; i < bits_; ++i) out[i] = NTL::bit(o.x, bits_ - 1 - i);
    return py::make_tuple(to_python_int(o.x), bits, o.label);
  }

  std::string kind_;
  dlp::BigInt p_, g_, s_;
  py::dict config_;
  std::unique_ptr<envs::DlpEnv> env_;
  long bits_;
  std::optional<std::uint64_t> seed_;
  std::vector<int> journal_;
};

// (x's, their bits, labels) of N observations: x as a tuple of Python ints (what
// Gymnasium's batching of the single environment's IntegerRange gives), the bits as one
// (N, bit_length(p)) float64 array, most significant first, the labels as an int64 array.
py::tuple observe_batch(const std::vector<envs::DlpObservation>& obs, long bits) {
  const auto n = static_cast<py::ssize_t>(obs.size());
  py::tuple xs(n);
  py::array_t<double> bit_rows({n, static_cast<py::ssize_t>(bits)});
  py::array_t<long long> labels(n);
  double* out = bit_rows.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& o = obs[static_cast<std::size_t>(i)];
    xs[i] = to_python_int(o.x);
    for (long b = 0; b < bits; ++b) out[i * bits + b] = NTL::bit(o.x, bits - 1 - b);
    labels.mutable_data()[i] = o.label;
  }
  return py::make_tuple(xs, bit_rows, labels);
}

// N copies of one DLP instance stepped in one call (vector_core.hpp: next-step autoreset,
// journals for pickling).
class CoreDlpVecEnv {
 public:
  CoreDlpVecEnv(const std::string& kind, const dlp::BigInt& p, const dlp::BigInt& g,
                const dlp::BigInt& s, const py::dict& config, int num_envs)
      : core_(make_copies(kind, p, g, s, config, num_envs)), bits_(NTL::NumBits(p)) {}

  int num_envs() const { return static_cast<int>(core_.size()); }

  py::tuple reset(const std::vector<std::optional<std::uint64_t>>& seeds) {
    std::vector<envs::DlpObservation> obs;
    {
      py::gil_scoped_release release;
      obs = core_.reset(seeds);
    }
    return observe_batch(obs, bits_);
  }

  py::tuple step(const py::array_t<long long, py::array::c_style | py::array::forcecast>& actions) {
    return step_vector(core_, actions, [&](const auto& o) { return observe_batch(o, bits_); });
  }

  py::list journal() const { return core_.journal(); }
  void replay(const py::list& journals) { core_.replay(journals); }

 private:
  static std::vector<std::unique_ptr<envs::DlpEnv>> make_copies(
      const std::string& kind, const dlp::BigInt& p, const dlp::BigInt& g, const dlp::BigInt& s,
      const py::dict& config, int num_envs) {
    if (num_envs < 1)
      throw py::value_error(fmt::format("make_vec: num_envs {} (need >= 1)", num_envs));
    std::vector<std::unique_ptr<envs::DlpEnv>> copies;
    for (int i = 0; i < num_envs; ++i) copies.push_back(make_dlp_env(kind, p, g, s, config));
    return copies;
  }

  VectorCore<envs::DlpObservation> core_;
  long bits_;
};

}  // namespace

void bind_dlp_envs(py::module_& m) {
  py::class_<CoreDlpEnv>(
      m, "CoreDlpEnv", py::dynamic_attr(),
      "A DLP environment (SL-DLP, Cliffwalk-DLP, Deterministic-DLP); use pqrl.make.")
      .def(py::init<std::string, dlp::BigInt, dlp::BigInt, dlp::BigInt, py::dict>(),
           py::arg("kind"), py::arg("p"), py::arg("g"), py::arg("s"), py::arg("config"))
      .def_property_readonly("_kind", &CoreDlpEnv::kind)
      .def_property_readonly("p", &CoreDlpEnv::p, "The prime modulus (public).")
      .def_property_readonly("g", &CoreDlpEnv::g, "The generator of Z_p^* (public).")
      .def_property_readonly("gamma", &CoreDlpEnv::gamma, "The discount factor.")
      .def_property_readonly("_s", &CoreDlpEnv::s)
      .def_property_readonly("_config", &CoreDlpEnv::config)
      .def_property_readonly("_bits", &CoreDlpEnv::bits)
      .def("_reset", &CoreDlpEnv::reset, py::arg("seed"))
      .def("_step", &CoreDlpEnv::step, py::arg("action"))
      .def("_journal", &CoreDlpEnv::journal)
      .def("_replay", &CoreDlpEnv::replay, py::arg("journal"));

  py::class_<CoreDlpVecEnv>(m, "CoreDlpVecEnv",
                            "N copies of one DLP instance stepped in one call (use pqrl.make_vec).")
      .def(py::init<std::string, dlp::BigInt, dlp::BigInt, dlp::BigInt, py::dict, int>(),
           py::arg("kind"), py::arg("p"), py::arg("g"), py::arg("s"), py::arg("config"),
           py::arg("num_envs"))
      .def_property_readonly("num_envs", &CoreDlpVecEnv::num_envs)
      .def("_reset", &CoreDlpVecEnv::reset, py::arg("seeds"))
      .def("_step", &CoreDlpVecEnv::step, py::arg("actions"))
      .def("_journal", &CoreDlpVecEnv::journal)
      .def("_replay", &CoreDlpVecEnv::replay, py::arg("journals"));
}

}  // namespace pqrl::python
