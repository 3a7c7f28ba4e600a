// Bindings of training (the run specification of learners/rl/run_spec.hpp, the one
// definition of the paper's settings that `pqrl train` uses too, and the REINFORCE trainer
// driven by ReinforceTrainer::run, whose batch hook lets Python see progress and Ctrl-C
// between batches) and of the separation experiment
// (learners/experiment, one cell per call, resumable from its output folder).
#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "common.hpp"
#include "pqrl/core/atomic_file.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/experiment/config.hpp"
#include "pqrl/learners/experiment/factory.hpp"
#include "pqrl/learners/experiment/runner.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/rl/reinforce.hpp"
#include "pqrl/learners/rl/run_spec.hpp"
#include "pqrl/quantum/noise.hpp"

namespace pqrl::python {

namespace {

namespace pol = learners::policies;
namespace rl = learners::rl;
namespace ex = learners::experiment;

// Reads the request pqrl.run_spec builds (a JSON object of RunRequest's fields; absent or
// null fields keep RunRequest's defaults). Field names are the package's, so a message
// names the keyword argument the user gave.
rl::RunRequest request_from_json(const nlohmann::json& j) {
  rl::RunRequest r;
  auto has = [&](const char* key) { return j.contains(key) && !j.at(key).is_null(); };
  auto get = [&](const char* key, auto& into) {
    if (!has(key)) return;
    try {
      into = j.at(key).get<std::remove_reference_t<decltype(into)>>();
    } catch (const nlohmann::json::exception&) {
      throw std::invalid_argument(
          fmt::format("run_spec: {} = {} has the wrong type", key, j.at(key).dump()));
    }
  };
  auto get_optional = [&](const char* key, auto& into) {
    if (!has(key)) return;
    typename std::remove_reference_t<decltype(into)>::value_type v{};
    get(key, v);
    into = v;
  };
  get("env", r.env);
  get("model", r.model);
  if (has("pqc_model")) r.pqc_model = pol::model_from_json(j.at("pqc_model"), "run_spec: model");
  get("depth", r.depth);
  get_optional("channels", r.channels);
  get("episodes", r.episodes);
  get("seed", r.seed);
  get_optional("batch_size", r.batch_size);
  get_optional("gamma", r.gamma);
  get_optional("final_beta", r.final_beta);
  get_optional("baseline", r.baseline);
  get("learning_rates", r.learning_rates);
  get_optional("observation_scale", r.observation_scale);
  get("standardize_returns", r.standardize_returns);
  get("amsgrad", r.amsgrad);
  get_optional("reward", r.reward);
  get_optional("max_steps", r.max_steps);
  get("pqc_seed", r.pqc_seed);
  get_optional("margin", r.margin);
  get("hidden", r.hidden);
  get("activation", r.activation);
  get("checkpoint_every_batches", r.checkpoint_every_batches);
  get_optional("shots", r.shots);
  get_optional("trajectories", r.trajectories);
  get("fixed_lambda", r.fixed_lambda);
  get("fixed_weights", r.fixed_weights);
  if (has("gradient")) {
    std::string name;
    get("gradient", name);
    r.gradient = rl::parse_gradient_method(name);
  }
  if (has("simulator")) {
    std::string name;
    get("simulator", name);
    r.simulation = pol::parse_circuit_simulation(name);
  }
  if (has("noise")) {
    const auto& noise = j.at("noise");
    if (noise.is_string()) {
      r.noise = quantum::NoiseModel::parse(noise.get<std::string>());
    } else {
      r.noise = quantum::NoiseModel::from_json(noise, "run_spec: noise");
    }
  }
  return r;
}

// Thrown by the batch hook when the Python callback returns False: stop, keep the checkpoint.
struct StopRequested {};

// The trainer of a run specification, built as `pqrl train` builds it (make_env,
// make_policy, ReinforceTrainer over spec.trainer) and driven by ReinforceTrainer::run,
// whose batch hook hands control to Python between batches.
class CoreTrainer {
 public:
  CoreTrainer(const std::string& spec_json, int threads)
      : spec_(rl::run_spec_from_json(nlohmann::json::parse(spec_json))),
        env_(rl::make_env(spec_)),
        policy_(rl::make_policy(spec_, *env_)) {
    rl::TrainerConfig config = spec_.trainer;
    config.threads = threads;
    trainer_ = std::make_unique<rl::ReinforceTrainer>(*env_, *policy_, config);
  }

  // Trains to the end as `pqrl train` does: a checkpoint (the run description under "run")
  // every spec.checkpoint_every_batches batches and at the end, into `checkpoint_file` when
  // it is not empty. After each batch, with the GIL held: pending signals are handled (so
  // Ctrl-C raises KeyboardInterrupt there) and `callback(report)` is called; a False result
  // stops the run. On any stop the checkpoint is written before returning or raising.
  // Returns whether the run finished.
  bool run(const std::string& checkpoint_file, const py::object& callback) {
    rl::RunOptions options;
    options.checkpoint_every_batches = spec_.checkpoint_every_batches;
    options.checkpoint_file = checkpoint_file;
    options.run_description = rl::to_json(spec_);
    options.on_batch = [&](const rl::BatchReport& r) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (callback.is_none()) return;
      py::dict d;
      d["episodes_done"] = r.episodes_done;
      d["episodes_total"] = r.episodes_total;
      d["mean_last_10"] = r.mean_last_10;
      d["wall_seconds"] = r.wall_seconds;
      const py::object result = callback(d);
      if (result.is(py::bool_(false))) throw StopRequested{};
    };
    auto save = [&] {
      if (!checkpoint_file.empty())
        pqrl::write_file_atomically(checkpoint_file,
                                    trainer_->checkpoint_json(options.run_description).dump());
    };
    try {
      py::gil_scoped_release release;
      trainer_->run(options);
    } catch (const StopRequested&) {
      save();
    } catch (...) {
      save();
      throw;
    }
    return trainer_->finished();
  }

  bool finished() const { return trainer_->finished(); }
  long episodes_done() const { return trainer_->episodes_done(); }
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
  // params.json of `pqrl train`: the parameters by group.
  std::string parameters_json() const {
    return rl::parameters_json(spec_, trainer_->policy()).dump();
  }
  double beta() const { return trainer_->policy().beta(); }
  std::string checkpoint_json() const {
    return trainer_->checkpoint_json(rl::to_json(spec_)).dump();
  }
  void restore(const std::string& checkpoint) {
    trainer_->restore(nlohmann::json::parse(checkpoint));
  }

 private:
  rl::RunSpec spec_;
  std::unique_ptr<envs::Env> env_;
  std::unique_ptr<learners::Policy> policy_;
  std::unique_ptr<rl::ReinforceTrainer> trainer_;
};

// One row of Tables 2-3 as a dict-ready JSON object.
nlohmann::json settings_json(const rl::PaperSettings& d) {
  return {
      {"env", d.env},
      {"softmax_preset", d.softmax_preset},
      {"raw_preset", d.raw_preset.empty() ? nlohmann::json(nullptr) : nlohmann::json(d.raw_preset)},
      {"learning_rates", {{"phi", d.lr_phi}, {"w", d.lr_w}, {"lambda", d.lr_lambda}}},
      {"gamma", d.gamma},
      {"final_beta", d.final_beta},
      {"batch_size", d.batch_size},
      {"baseline", d.baseline},
      {"observation_scale", d.observation_scale},
      {"fixed_weights_preset", d.fixed_weights_preset.empty()
                                   ? nlohmann::json(nullptr)
                                   : nlohmann::json(d.fixed_weights_preset)}};
}

}  // namespace

void bind_training(py::module_& m) {
  m.def("derive_seed", &derive_seed, py::arg("parent"), py::arg("stream"),
        "Child seed splitmix64(parent, stream), as the library derives every seed.");
  m.def(
      "paper_settings_json",
      [] {
        nlohmann::json rows = nlohmann::json::array();
        for (const auto& row : rl::paper_settings()) rows.push_back(settings_json(row));
        return rows.dump();
      },
      "Tables 2-3 of the paper per environment (learners/rl/run_spec.hpp) as JSON text.");
  m.def(
      "paper_run_spec_json",
      [](const std::string& request_json) {
        return rl::to_json(
                   rl::paper_run_spec(request_from_json(nlohmann::json::parse(request_json))))
            .dump();
      },
      py::arg("request_json"),
      "The run description (format pqrl-train-run-1, as run.json) that the paper's settings "
      "give a request (a JSON object of RunRequest's fields).");
  m.def(
      "normalize_run_spec_json",
      [](const std::string& spec_json) {
        return rl::to_json(rl::run_spec_from_json(nlohmann::json::parse(spec_json))).dump();
      },
      py::arg("spec_json"),
      "A run description read and written back (checks it; raises ValueError naming a bad "
      "field).");

  py::class_<CoreTrainer>(m, "CoreTrainer", "REINFORCE on a run specification (use pqrl.train).")
      .def(py::init<std::string, int>(), py::arg("spec_json"), py::arg("threads"))
      .def("run", &CoreTrainer::run, py::arg("checkpoint_file"), py::arg("callback"),
           "Trains to the end (releases the GIL during batches); see pqrl.train.")
      .def_property_readonly("finished", &CoreTrainer::finished)
      .def_property_readonly("episodes_done", &CoreTrainer::episodes_done)
      .def("curve", &CoreTrainer::curve)
      .def_property_readonly("parameters", &CoreTrainer::parameters)
      .def("parameters_json", &CoreTrainer::parameters_json)
      .def_property_readonly("beta", &CoreTrainer::beta)
      .def("checkpoint_json", &CoreTrainer::checkpoint_json)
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
