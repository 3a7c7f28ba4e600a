// theorem2 and qsvm command groups: the Theorem 2 calculator and explicit
// quantum-SVM training on a fresh DLP concept (learners/svm/).
#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "examples/pqrl/cli.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/primes.hpp"
#include "pqrl/envs/dlp/sl_dlp.hpp"
#include "pqrl/learners/svm/argmin_training.hpp"
#include "pqrl/learners/svm/geometry.hpp"
#include "pqrl/learners/svm/simulation_oracle.hpp"
#include "pqrl/learners/svm/theorem2.hpp"

namespace pqrl::cli {

namespace {

namespace svm = learners::svm;

nlohmann::json to_json(const svm::ParameterSet& set) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const auto& c : set.conditions) {
    conditions.push_back({{"name", c.name},
                          {"statement", c.statement},
                          {"lhs", c.lhs},
                          {"rhs", c.rhs},
                          {"holds", c.holds}});
  }
  return {{"c", set.c},
          {"t", set.t},
          {"train_size", set.train_size},
          {"shots", set.shots},
          {"k", set.k},
          {"valid_k", set.valid_k},
          {"delta_min", set.delta_min},
          {"delta_max", set.delta_max},
          {"all_hold", set.all_hold},
          {"conditions", conditions}};
}

void add_theorem2_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "theorem2",
      "Theorem 2 (Appendix K): c, t, |X|, R, Delta, k per the theorem, Lemmas 7-8 and "
      "Corollary 1; joint feasibility; proposed parameters that meet the target");
  auto n = std::make_shared<long>(0);
  auto epsilon = std::make_shared<double>(0.0);
  auto delta = std::make_shared<double>(0.0);
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--n", *n, "number of bits n = ceil(log2(p-1))")->required();
  cmd->add_option("--epsilon", *epsilon, "accuracy target epsilon in (0, 0.5)")->required();
  cmd->add_option("--delta", *delta, "failure probability delta in (0, 1)")->required();
  cmd->add_flag("--json", *json, "print one JSON object");
  cmd->callback([n, epsilon, delta, json] {
    const auto report = svm::theorem2_report({*n, *epsilon, *delta});
    if (*json) {
      print_json({{"input", {{"n", *n}, {"epsilon", *epsilon}, {"delta", *delta}}},
                  {"lemma7", to_json(report.lemma7)},
                  {"lemma8", to_json(report.lemma8)},
                  {"corollary1", to_json(report.corollary1)},
                  {"theorem2", to_json(report.theorem)},
                  {"jointly_satisfiable", report.jointly_satisfiable},
                  {"binding", report.binding},
                  {"explanation", report.explanation},
                  {"proposed", to_json(report.proposed)}});
    } else {
      const auto& p = report.proposed;
      std::cout << fmt::format("{} ({}); proposed k={} t={:.4g} train_size={} shots={}",
                               report.jointly_satisfiable ? "satisfiable" : "unsatisfiable",
                               report.binding, p.k, p.t, p.train_size, p.shots)
                << '\n';
    }
  });
}

struct TrainOptions {
  long bits = 0;
  std::uint64_t seed = 0;
  std::optional<double> t;
  std::optional<long> train_size;
  std::optional<std::uint64_t> shots;
  std::string noise = "shots";
  std::string engine = "analytic";
  long test_size = 1000;
  bool json = false;
};

void run_train(const TrainOptions& o) {
  if (o.bits < 3) throw UsageError(fmt::format("qsvm train: --bits {} < 3", o.bits));
  if (o.test_size < 1) throw UsageError(fmt::format("qsvm train: --test-size {} < 1", o.test_size));
  if (o.train_size && *o.train_size < 1)
    throw UsageError(fmt::format("qsvm train: --train-size {} < 1", *o.train_size));
  const auto kind = svm::parse_noise_kind(o.noise);
  const auto engine = svm::parse_overlap_engine(o.engine);
  const auto start = std::chrono::steady_clock::now();

  // A fresh concept: safe prime of `bits` bits, random generator and secret, all from the seed.
  Rng prime_rng(derive_seed(o.seed, 0));
  const auto prime = dlp::random_safe_prime(o.bits, prime_rng);
  const dlp::Group group(prime.p, prime.p_minus_1);
  Rng concept_rng(derive_seed(o.seed, 1));
  const dlp::BigInt g = group.random_generator(concept_rng);
  const dlp::BigInt s = dlp::random_below(concept_rng, group.order());

  const long n = svm::bits_of_order(group.order());
  const auto proposed = svm::proposed({n, 0.05, 0.1});
  if (!o.t && !proposed.valid_k) {
    throw UsageError(fmt::format("qsvm train: no proposed k for n = {} bits (k = {} < 1); pass --t",
                                 n, proposed.k));
  }
  const long k = o.t ? svm::k_from_t(n, *o.t) : proposed.k;
  const long m = o.train_size ? *o.train_size : static_cast<long>(proposed.train_size);
  const std::uint64_t shots = o.shots ? *o.shots : static_cast<std::uint64_t>(proposed.shots);
  const svm::NoiseModel noise{kind, kind == svm::NoiseKind::none ? 0 : shots};

  // The agent interacts with SL-DLP: action +1 on each state, label inferred from the
  // reward. Its simulated circuits read logs from the environment through the oracle.
  envs::SlDlp env(group, g, s);
  svm::SimulationOracle oracle(group, g);
  oracle.attach_environment(env);
  std::vector<svm::TrainingPoint> points;
  points.reserve(static_cast<std::size_t>(m));
  for (long i = 0; i < m; ++i) {
    const auto obs = i == 0 ? env.reset(derive_seed(o.seed, 2)) : env.reset();
    const auto step = env.step(envs::action_plus_one);
    points.push_back({obs.x, step.reward > 0 ? +1 : -1});
  }
  svm::ArgminConfig config;
  config.k = k;
  config.noise = noise;
  config.engine = engine;
  config.seed = derive_seed(o.seed, 3);
  const auto trained = svm::train_argmin(oracle, points, config);

  // Test: fresh states, each answered once by the noisy classifier; the reward says
  // whether it was right.
  const svm::QuantumSvmClassifier classifier(oracle, k, trained.s_prime, noise);
  Rng test_noise(derive_seed(o.seed, 4));
  long correct = 0;
  for (long i = 0; i < o.test_size; ++i) {
    const auto obs = env.reset();
    const int label = classifier.predict(obs.x, test_noise);
    correct += env.step(envs::action_of_label(label)).reward > 0 ? 1 : 0;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const svm::QsvmGeometry geometry(group.order(), k);
  const double distance = svm::cyclic_distance(trained.s_prime, s, group.order());
  const double accuracy = static_cast<double>(correct) / static_cast<double>(o.test_size);
  if (o.json) {
    print_json({{"bits", o.bits},
                {"seed", o.seed},
                {"child_seeds",
                 {{"prime", derive_seed(o.seed, 0)},
                  {"concept", derive_seed(o.seed, 1)},
                  {"environment", derive_seed(o.seed, 2)},
                  {"training_noise", derive_seed(o.seed, 3)},
                  {"test_noise", derive_seed(o.seed, 4)}}},
                {"p", dlp::to_string(group.p())},
                {"g", dlp::to_string(g)},
                {"n", n},
                {"k", k},
                {"Delta", geometry.delta()},
                {"train_size", m},
                {"noise", svm::to_string(kind)},
                {"shots", noise.shots},
                {"engine", svm::to_string(engine)},
                {"s", dlp::to_string(s)},
                {"s_prime", dlp::to_string(trained.s_prime)},
                {"distance", distance},
                {"training_loss", trained.loss},
                {"test_size", o.test_size},
                {"test_accuracy", accuracy},
                {"noiseless_accuracy", geometry.noiseless_accuracy(trained.s_prime, s)},
                {"seconds", seconds}});
  } else {
    std::cout << fmt::format("s'={} distance={:.6g} training_loss={:.6g} test_accuracy={:.6g}",
                             dlp::to_string(trained.s_prime), distance, trained.loss, accuracy)
              << '\n';
  }
}

void add_qsvm_commands(CLI::App& app) {
  auto* qsvm = app.add_subcommand("qsvm", "Explicit quantum SVM of Appendix J (simulated)");
  qsvm->require_subcommand(1);
  auto* train = qsvm->add_subcommand("train",
                                     "Train by argmin (Appendix K) on a fresh DLP concept through "
                                     "SL-DLP; print s', |s'-s|/(p-1), the training "
                                     "loss and the test accuracy. Defaults: the parameters `pqrl "
                                     "theorem2` proposes for eps = 0.05, delta = 0.1");
  auto o = std::make_shared<TrainOptions>();
  train->add_option("--bits", o->bits, "bits of the safe prime p")->required();
  train->add_option("--seed", o->seed, "master seed (prime, concept, data, noise)")->required();
  train->add_option_function<double>(
      "--t", [o](double v) { o->t = v; }, "k = floor(n - t log2 n)");
  train->add_option_function<long>(
      "--train-size", [o](long v) { o->train_size = v; }, "training-set size |X|");
  train->add_option_function<std::uint64_t>(
      "--shots", [o](std::uint64_t v) { o->shots = v; }, "circuit evaluations R per inner product");
  train->add_option("--noise", o->noise, "noise model: shots (default), bounded or none");
  train->add_option("--engine", o->engine,
                    "overlap engine: analytic (default) or statevector (bits <= 20)");
  train->add_option("--test-size", o->test_size, "number of test states (default 1000)");
  train->add_flag("--json", o->json, "print one JSON object");
  train->callback([o] { run_train(*o); });
}

const CommandRegistration theorem2_registration{50, add_theorem2_command};
const CommandRegistration qsvm_registration{51, add_qsvm_commands};

}  // namespace

}  // namespace pqrl::cli
