// theorem2 and qsvm command groups: the Theorem 2 calculator and explicit
// quantum-SVM training on a fresh DLP concept (learners/svm/qsvm_run.hpp).
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "examples/pqrl/cli.hpp"
#include "pqrl/learners/svm/qsvm_run.hpp"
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
  // ε and δ default to the values `qsvm train` is proposed for.
  auto n = std::make_shared<long>(0);
  auto epsilon = std::make_shared<double>(0.05);
  auto delta = std::make_shared<double>(0.1);
  auto json = std::make_shared<bool>(false);
  add_integer(cmd, "--n", *n, "number of bits n = ceil(log2(p-1))")->required();
  add_number(cmd, "--epsilon", *epsilon, "accuracy target epsilon in (0, 0.5)")
      ->capture_default_str();
  add_number(cmd, "--delta", *delta, "failure probability delta in (0, 1)")->capture_default_str();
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

void add_qsvm_commands(CLI::App& app) {
  auto* qsvm = app.add_subcommand("qsvm", "Explicit quantum SVM of Appendix J (simulated)");
  qsvm->require_subcommand(1);
  auto* train = qsvm->add_subcommand("train",
                                     "Train by argmin (Appendix K) on a fresh DLP concept through "
                                     "SL-DLP; print s', |s'-s|/(p-1), the training "
                                     "loss and the test accuracy. Defaults: the parameters `pqrl "
                                     "theorem2` proposes for eps = 0.05, delta = 0.1");
  struct Options {
    svm::QsvmRunConfig config;
    std::string noise = "shots";
    std::string engine = "analytic";
    std::string learner = "explicit";
    std::string repair = "clip";
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  add_integer(train, "--bits", o->config.bits, "bits of the safe prime p (>= 3)")->required();
  add_integer(train, "--seed", o->config.seed, "master seed (prime, concept, data, noise)")
      ->capture_default_str();
  add_number(train, "--t", o->config.t, "k = floor(n - t log2 n) (default: the proposed k)");
  add_integer(train, "--train-size", o->config.train_size,
              "training-set size |X| (default: the proposed one)");
  add_integer(train, "--shots", o->config.shots,
              "circuit evaluations R per inner product (default: the proposed R)");
  train->add_option("--noise", o->noise, "noise model: shots, bounded, adversarial or none")
      ->capture_default_str();
  train->add_option("--engine", o->engine, "overlap engine: analytic or statevector (bits <= 20)")
      ->capture_default_str();
  add_integer(train, "--test-size", o->config.test_size, "number of test states")
      ->capture_default_str();
  train
      ->add_option("--learner", o->learner,
                   "explicit (argmin, Appendix K) or kernel (Liu et al.'s implicit SVM on "
                   "|<phi(x)|phi(x')>|^2 from shots, Appendix J.1)")
      ->capture_default_str();
  train
      ->add_option("--repair", o->repair,
                   "kernel learner: Gram matrix repair clip (nearest PSD), shift or none")
      ->capture_default_str();
  add_number(train, "--c", o->config.c, "kernel learner: SVM box constraint C (> 0)")
      ->capture_default_str();
  train->add_flag("--json", o->json, "print one JSON object");
  train->callback([o] {
    svm::QsvmRunConfig config = o->config;
    config.noise = svm::parse_noise_kind(o->noise);
    config.engine = svm::parse_overlap_engine(o->engine);
    config.learner = svm::parse_qsvm_learner(o->learner);
    config.repair = svm::parse_psd_repair(o->repair);
    const auto result = svm::run_qsvm(config);
    if (o->json) {
      print_json(svm::to_json(result));
    } else if (config.learner == svm::QsvmLearner::kernel) {
      std::cout << fmt::format(
                       "training_error={:.6g} test_accuracy={:.6g} support_vectors={} "
                       "min_eigenvalue_before_repair={:.6g} repair={}",
                       result.training_loss, result.test_accuracy, result.support_vectors,
                       result.min_eigenvalue_before, svm::to_string(config.repair))
                << '\n';
    } else {
      std::cout << fmt::format("s'={} distance={:.6g} training_loss={:.6g} test_accuracy={:.6g}",
                               dlp::to_string(result.s_prime), result.distance,
                               result.training_loss, result.test_accuracy)
                << '\n';
    }
  });

  auto* noise = qsvm->add_subcommand(
      "noise",
      "Argmin training under the mild uniform (bounded), binomial (shots) and adversarial "
      "noise models of Appendix J.3 side by side: mean accuracies over seeds 0..N-1");
  struct NoiseOptions {
    svm::QsvmRunConfig config;
    std::vector<std::uint64_t> shots{1000, 100000, 10000000};
    int seeds = 10;
  };
  auto n = std::make_shared<NoiseOptions>();
  add_integer(noise, "--bits", n->config.bits, "bits of the safe prime p (>= 3)")->required();
  add_integer(noise, "--shots", n->shots, "comma-separated R values")->capture_default_str();
  add_integer(noise, "--seeds", n->seeds, "seeds 0..N-1 per row (>= 1)")
      ->check(bounded(1, 10000))
      ->capture_default_str();
  add_number(noise, "--t", n->config.t, "k = floor(n - t log2 n) (default: the proposed k)");
  add_integer(noise, "--train-size", n->config.train_size,
              "training-set size |X| (default: the proposed one)");
  add_integer(noise, "--test-size", n->config.test_size, "number of test states")
      ->capture_default_str();
  noise->callback([n] {
    std::cout << svm::noise_comparison_table(
        svm::compare_noise_models(n->config, n->shots, n->seeds));
  });

  auto* learners = qsvm->add_subcommand(
      "learners",
      "The explicit SVM (argmin) and Liu et al.'s implicit kernel SVM on the same concepts, "
      "data and test states: accuracy and cost, means over seeds 0..N-1");
  struct LearnerOptions {
    svm::QsvmRunConfig config;
    int seeds = 5;
    std::string repair = "clip";
  };
  auto l = std::make_shared<LearnerOptions>();
  add_integer(learners, "--bits", l->config.bits, "bits of the safe prime p (>= 3)")->required();
  add_integer(learners, "--seeds", l->seeds, "seeds 0..N-1 (>= 1)")
      ->check(bounded(1, 10000))
      ->capture_default_str();
  add_number(learners, "--t", l->config.t, "k = floor(n - t log2 n) (default: the proposed k)");
  add_integer(learners, "--train-size", l->config.train_size,
              "training-set size |X| (default: the proposed one)");
  add_integer(learners, "--shots", l->config.shots,
              "R per overlap or kernel entry (default: the proposed R)");
  add_integer(learners, "--test-size", l->config.test_size, "number of test states")
      ->capture_default_str();
  learners->add_option("--repair", l->repair, "Gram matrix repair: clip, shift or none")
      ->capture_default_str();
  add_number(learners, "--c", l->config.c, "SVM box constraint C (> 0)")->capture_default_str();
  learners->callback([l] {
    svm::QsvmRunConfig config = l->config;
    config.repair = svm::parse_psd_repair(l->repair);
    std::cout << svm::learner_comparison_table(svm::compare_learners(config, l->seeds));
  });
}

const CommandRegistration theorem2_registration{50, add_theorem2_command};
const CommandRegistration qsvm_registration{51, add_qsvm_commands};

}  // namespace

}  // namespace pqrl::cli
