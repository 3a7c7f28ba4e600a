// Bindings of training (the REINFORCE trainer of learners/rl, one batch per call so
// Python sees progress and Ctrl-C between batches) and of the separation experiment
// (learners/experiment, one cell per call, resumable from its output folder).
#include <fmt/format.h>

#include <memory>
#include <string>

#include "common.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/experiment/config.hpp"
#include "pqrl/learners/experiment/factory.hpp"
#include "pqrl/learners/experiment/runner.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace pqrl::python {

namespace {

namespace pol = learners::policies;
namespace rl = learners::rl;
namespace ex = learners::experiment;

class CoreTrainer {
 public:
  // `env` is a CoreEnv's (id, options) pair; `config_json` is rl::to_json's format.
  CoreTrainer(const std::string& env_id, const py::object& make_options,
              const std::string& model_json, std::uint64_t init_seed,
              const std::string& config_json, int threads) {
    env_ = envs::make(env_id, env_options_from_dict(make_options.cast<py::dict>()));
    Rng init(init_seed);
    policy_ = pol::make_pqc_policy(pol::model_from_json(nlohmann::json::parse(model_json)), init);
    rl::TrainerConfig config = rl::trainer_config_from_json(nlohmann::json::parse(config_json));
    config.threads = threads;
    trainer_ = std::make_unique<rl::ReinforceTrainer>(*env_, *policy_, config);
  }

  py::dict train_batch() {
    rl::BatchReport r;
    {
      py::gil_scoped_release release;
      r = trainer_->train_batch();
    }
    py::dict d;
    d["episodes_done"] = r.episodes_done;
    d["episodes_total"] = r.episodes_total;
    d["mean_last_10"] = r.mean_last_10;
    d["wall_seconds"] = r.wall_seconds;
    return d;
  }
  bool finished() const { return trainer_->finished(); }
  py::dict curve() const {
    const auto& c = trainer_->curve();
    const auto n = static_cast<py::ssize_t>(c.size());
    py::array_t<long long> episode(n), length(n);
    py::array_t<double> ret(n), mean(n), beta(n), wall(n);
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto& r = c[static_cast<std::size_t>(i)];
      episode.mutable_data()[i] = r.episode;
      length.mutable_data()[i] = r.length;
      ret.mutable_data()[i] = r.episode_return;
      mean.mutable_data()[i] = r.mean_last_10;
      beta.mutable_data()[i] = r.beta;
      wall.mutable_data()[i] = r.wall_seconds;
    }
    py::dict d;
    d["episode"] = episode;
    d["return"] = ret;
    d["length"] = length;
    d["mean_last_10"] = mean;
    d["beta"] = beta;
    d["wall_seconds"] = wall;
    return d;
  }
  py::array_t<double> parameters() const { return to_numpy(trainer_->policy().parameters()); }
  double beta() const { return trainer_->policy().beta(); }
  std::string checkpoint_json(const std::string& run_description) const {
    return trainer_->checkpoint_json(nlohmann::json::parse(run_description)).dump();
  }
  void restore(const std::string& checkpoint) {
    trainer_->restore(nlohmann::json::parse(checkpoint));
  }

 private:
  std::unique_ptr<envs::Env> env_;
  std::unique_ptr<learners::Policy> policy_;
  std::unique_ptr<rl::ReinforceTrainer> trainer_;
};

}  // namespace

void bind_training(py::module_& m) {
  m.def("derive_seed", &derive_seed, py::arg("parent"), py::arg("stream"),
        "Child seed splitmix64(parent, stream), as the library derives every seed.");
  m.def(
      "default_trainer_config_json", [] { return rl::to_json(rl::TrainerConfig{}).dump(); },
      "The trainer's default configuration as JSON text.");

  py::class_<CoreTrainer>(m, "CoreTrainer", "REINFORCE on one environment (use pqrl.train).")
      .def(py::init<std::string, py::object, std::string, std::uint64_t, std::string, int>(),
           py::arg("env_id"), py::arg("env_options"), py::arg("model_json"), py::arg("init_seed"),
           py::arg("config_json"), py::arg("threads"))
      .def("train_batch", &CoreTrainer::train_batch, "Runs one batch (releases the GIL).")
      .def_property_readonly("finished", &CoreTrainer::finished)
      .def("curve", &CoreTrainer::curve)
      .def_property_readonly("parameters", &CoreTrainer::parameters)
      .def_property_readonly("beta", &CoreTrainer::beta)
      .def("checkpoint_json", &CoreTrainer::checkpoint_json, py::arg("run_description"))
      .def("restore", &CoreTrainer::restore, py::arg("checkpoint"));

  m.def(
      "default_experiment_config_json", [] { return ex::to_json(ex::default_config()).dump(); },
      "The separation experiment's embedded default configuration as JSON text.");
  m.def(
      "separation_step",
      [](const std::string& config_json, const std::string& out, int jobs,
         const std::string& version) {
        const ex::ExperimentConfig config =
            ex::config_from_json(nlohmann::json::parse(config_json));
        ex::RunOptions options;
        options.out = out;
        options.jobs = jobs;
        options.max_new_cells = static_cast<std::uint64_t>(jobs);
        options.version = version.empty() ? PQRL_VERSION : version;
        ex::RunSummary s;
        {
          py::gil_scoped_release release;
          s = ex::run_experiment(config, ex::default_instance_factory(), options);
        }
        py::dict d;
        d["cells"] = s.cells_in_shard;
        d["reused"] = s.reused;
        d["ran"] = s.ran;
        d["complete"] = s.complete;
        return d;
      },
      py::arg("config_json"), py::arg("out"), py::arg("jobs"), py::arg("version"),
      "Runs (or resumes) up to `jobs` new cells of the experiment into `out`; the tables are "
      "rewritten each call.");
}

}  // namespace pqrl::python
