// Bindings of the real-vector environments (envs::make and envs::Env) and of the
// vectorised environment that steps N copies in one call.
//
// Pickling: the Env interface has no way to save a generator's state, so each core
// environment keeps a journal of what was done since the last reset(seed) (the seed,
// then resets, actions and set states) and a copy is rebuilt by replaying it, which
// reproduces the generator, the physical state and the time limit's count exactly.
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "pqrl/envs/registry.hpp"
#include "vector_core.hpp"

namespace pqrl::python {

envs::EnvOptions env_options_from_dict(const py::dict& d) {
  envs::EnvOptions o;
  for (auto [key, value] : d) {
    const std::string name = py::str(key);
    if (name == "mountain_car_reward") {
      o.mountain_car_reward = envs::parse_mountain_car_reward(value.cast<std::string>());
    } else if (name == "max_steps") {
      if (!value.is_none()) o.max_steps = value.cast<int>();
    } else if (name == "num_channels") {
      o.num_channels = value.cast<int>();
    } else if (name == "max_collisions") {
      o.max_collisions = value.cast<int>();
    } else if (name == "margin") {
      o.margin = value.cast<double>();
    } else if (name == "pqc_seed") {
      o.pqc_seed = value.cast<std::uint64_t>();
    } else if (name == "path_length") {
      o.path_length = value.cast<int>();
    } else {
      throw py::type_error(fmt::format("make: unknown option '{}'", name));
    }
  }
  return o;
}

namespace {

// One entry of the journal: a reset() (action = -1, state empty), a step (action >= 0)
// or a set_state (action = -2, the state).
struct Event {
  int action = -1;
  Eigen::VectorXd state;
};

// An environment of envs::make with the bookkeeping Python needs.
class CoreEnv {
 public:
  CoreEnv(std::string id, py::dict options)
      : id_(std::move(id)),
        options_(options),
        env_(envs::make(id_, env_options_from_dict(options))) {}

  const std::string& id() const { return id_; }
  py::dict options() const { return options_; }
  int num_actions() const { return env_->num_actions(); }
  py::array_t<double> low() const { return to_numpy(env_->observation_space().low); }
  py::array_t<double> high() const { return to_numpy(env_->observation_space().high); }

  py::array_t<double> reset(std::optional<std::uint64_t> seed) {
    if (seed) {
      seed_ = seed;
      journal_.clear();
      return to_numpy(env_->reset(*seed));
    }
    journal_.push_back({-1, {}});
    return to_numpy(env_->reset());
  }

  py::tuple step(int action) {
    const envs::StepResult r = env_->step(action);
    journal_.push_back({action, {}});
    return py::make_tuple(to_numpy(r.observation), r.reward, r.terminated, r.truncated, py::dict());
  }

  py::array_t<double> state() const { return to_numpy(env_->state()); }
  py::array_t<double> set_state(
      const py::array_t<double, py::array::c_style | py::array::forcecast>& s) {
    Eigen::VectorXd v = from_numpy(s, "state");
    py::array_t<double> obs = to_numpy(env_->set_state(v));
    journal_.push_back({-2, std::move(v)});
    return obs;
  }

  // (seed or None, [event…]) with events an int (reset -1, action >= 0) or a list (state).
  py::tuple journal() const {
    py::list events;
    for (const auto& e : journal_) {
      if (e.action == -2) {
        events.append(
            py::cast(std::vector<double>(e.state.data(), e.state.data() + e.state.size())));
      } else {
        events.append(e.action);
      }
    }
    return py::make_tuple(seed_ ? py::cast(*seed_) : py::none(), events);
  }

  void replay(const py::tuple& journal) {
    const py::object seed = journal[0];
    if (!seed.is_none()) reset(seed.cast<std::uint64_t>());
    for (auto e : journal[1].cast<py::list>()) {
      if (py::isinstance<py::int_>(e)) {
        const int a = e.cast<int>();
        if (a < 0) {
          reset(std::nullopt);
        } else {
          env_->step(a);
          journal_.push_back({a, {}});
        }
      } else {
        set_state(e.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>());
      }
    }
  }

 private:
  std::string id_;
  py::dict options_;
  std::unique_ptr<envs::Env> env_;
  std::optional<std::uint64_t> seed_;
  std::vector<Event> journal_;
};

// N copies of one environment stepped in one call (vector_core.hpp: next-step autoreset,
// journals for pickling); observations come back as one (N, d) array.
class CoreVecEnv {
 public:
  CoreVecEnv(const std::string& id, const py::dict& options, int num_envs)
      : core_(make_copies(id, options, num_envs)), dim_(core_.env(0).observation_space().dim()) {}

  int num_envs() const { return static_cast<int>(core_.size()); }
  int num_actions() const { return core_.env(0).num_actions(); }
  py::array_t<double> low() const { return to_numpy(core_.env(0).observation_space().low); }
  py::array_t<double> high() const { return to_numpy(core_.env(0).observation_space().high); }

  py::array_t<double> reset(const std::vector<std::optional<std::uint64_t>>& seeds) {
    std::vector<Eigen::VectorXd> obs;
    {
      py::gil_scoped_release release;
      obs = core_.reset(seeds);
    }
    return stack(obs);
  }

  py::tuple step(const py::array_t<long long, py::array::c_style | py::array::forcecast>& actions) {
    return step_vector(core_, actions, [&](const auto& o) { return stack(o); });
  }

  py::list journal() const { return core_.journal(); }
  void replay(const py::list& journals) { core_.replay(journals); }

 private:
  static std::vector<std::unique_ptr<envs::Env>> make_copies(const std::string& id,
                                                             const py::dict& options,
                                                             int num_envs) {
    if (num_envs < 1)
      throw py::value_error(fmt::format("make_vec: num_envs {} (need >= 1)", num_envs));
    const envs::EnvOptions o = env_options_from_dict(options);
    std::vector<std::unique_ptr<envs::Env>> copies;
    for (int i = 0; i < num_envs; ++i) copies.push_back(envs::make(id, o));
    return copies;
  }

  py::array_t<double> stack(const std::vector<Eigen::VectorXd>& rows) const {
    py::array_t<double> out(
        {static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(dim_)});
    double* o = out.mutable_data();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      std::copy(rows[i].data(), rows[i].data() + dim_, o + i * static_cast<std::size_t>(dim_));
    }
    return out;
  }

  VectorCore<Eigen::VectorXd> core_;
  Eigen::Index dim_ = 0;
};

}  // namespace

void bind_envs(py::module_& m) {
  m.def("env_ids", &envs::env_ids, "The ids envs::make accepts, in the registry's order.");
  m.def(
      "standard_time_limit", [](const std::string& id) { return envs::standard_time_limit(id); },
      "The standard time limit of an environment id.");

  py::class_<CoreEnv>(m, "CoreEnv", py::dynamic_attr(),
                      "One environment of the C++ registry (use pqrl.make).")
      .def(py::init<std::string, py::dict>(), py::arg("id"), py::arg("options"))
      .def_property_readonly("id", &CoreEnv::id)
      .def_property_readonly("_options", &CoreEnv::options)
      .def_property_readonly("_num_actions", &CoreEnv::num_actions)
      .def_property_readonly("_low", &CoreEnv::low)
      .def_property_readonly("_high", &CoreEnv::high)
      .def("_reset", &CoreEnv::reset, py::arg("seed"))
      .def("step", &CoreEnv::step, py::arg("action"),
           "Apply `action`; returns (observation, reward, terminated, truncated, info). "
           "Raises RuntimeError before reset() or after the episode ended, IndexError for "
           "an action outside the action space.")
      .def("_get_state", &CoreEnv::state)
      .def("_set_state", &CoreEnv::set_state, py::arg("state"))
      .def("_journal", &CoreEnv::journal)
      .def("_replay", &CoreEnv::replay, py::arg("journal"));

  py::class_<CoreVecEnv>(m, "CoreVecEnv", py::dynamic_attr(),
                         "N copies of one environment stepped in one call (use pqrl.make_vec).")
      .def(py::init<std::string, py::dict, int>(), py::arg("id"), py::arg("options"),
           py::arg("num_envs"))
      .def_property_readonly("num_envs", &CoreVecEnv::num_envs)
      .def_property_readonly("_num_actions", &CoreVecEnv::num_actions)
      .def_property_readonly("_low", &CoreVecEnv::low)
      .def_property_readonly("_high", &CoreVecEnv::high)
      .def("_reset", &CoreVecEnv::reset, py::arg("seeds"))
      .def("step", &CoreVecEnv::step, py::arg("actions"),
           "Step every copy; returns arrays (observations, rewards, terminated, truncated) and "
           "an info dict. Next-step autoreset: a copy whose episode ended is reset by the "
           "following step (its action ignored; reward 0, terminated = truncated = False). "
           "Raises IndexError (and moves no copy) for an action outside the action space.")
      .def("_journal", &CoreVecEnv::journal)
      .def("_replay", &CoreVecEnv::replay, py::arg("journals"));
}

}  // namespace pqrl::python
