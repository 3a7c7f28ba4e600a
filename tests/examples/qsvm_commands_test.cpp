#include <NTL/ZZ.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "tests/examples/cli_runner.hpp"

namespace {

using pqrl::testing::run_pqrl;
using ::testing::HasSubstr;

nlohmann::json parse(const pqrl::testing::CliResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  return nlohmann::json::parse(r.out);
}

TEST(Theorem2Command, JsonHasHandComputedValues) {
  const auto j = parse(run_pqrl("theorem2 --n 16 --epsilon 0.1 --delta 0.5 --json"));
  EXPECT_NEAR(j["lemma7"]["c"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["lemma7"]["k"].get<long>(), 4);
  EXPECT_EQ(j["lemma8"]["train_size"].get<double>(), 7.0);
  EXPECT_NEAR(j["theorem2"]["c"].get<double>(), 2.8677203, 1e-6);
  EXPECT_FALSE(j["jointly_satisfiable"].get<bool>());
  EXPECT_THAT(j["binding"].get<std::string>(), HasSubstr("lemma7.t>=3c"));
  EXPECT_EQ(j["proposed"]["k"].get<long>(), 9);
  EXPECT_EQ(j["proposed"]["train_size"].get<double>(), 112.0);
  EXPECT_EQ(j["proposed"]["shots"].get<double>(), 655360.0);
}

TEST(Theorem2Command, PlainOutputIsOneLine) {
  const auto r = run_pqrl("theorem2 --n 16 --epsilon 0.1 --delta 0.5");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out,
            "unsatisfiable (lemma7.t>=3c with lemma8.at_eps'=n^-t); proposed k=9 t=1.75 "
            "train_size=112 shots=655360\n");
}

TEST(Theorem2Command, BadInputIsExitTwoNamingTheValue) {
  const auto r = run_pqrl("theorem2 --n 16 --epsilon 0.7 --delta 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_THAT(r.err, HasSubstr("epsilon 0.7"));
}

TEST(QsvmTrainCommand, ReportsConsistentValuesAndMeetsTheTarget) {
  const auto j = parse(run_pqrl("qsvm train --bits 24 --seed 3 --json"));
  const NTL::ZZ p = NTL::conv<NTL::ZZ>(j["p"].get<std::string>().c_str());
  EXPECT_EQ(NTL::NumBits(p), 24);
  const NTL::ZZ N = p - 1;
  NTL::ZZ d = (NTL::conv<NTL::ZZ>(j["s_prime"].get<std::string>().c_str()) -
               NTL::conv<NTL::ZZ>(j["s"].get<std::string>().c_str())) %
              N;
  if (2 * d > N) d = N - d;
  EXPECT_NEAR(j["distance"].get<double>(), NTL::conv<double>(d) / NTL::conv<double>(N), 1e-15);
  EXPECT_EQ(j["train_size"].get<long>(), 476);  // proposed for n = 24, eps 0.05, delta 0.1
  EXPECT_EQ(j["noise"], "shots");
  EXPECT_GE(j["test_accuracy"].get<double>(), 0.95);
  EXPECT_GE(j["training_loss"].get<double>(), 0.0);
  EXPECT_LE(j["training_loss"].get<double>(), 1.0);
}

TEST(QsvmTrainCommand, SameSeedSameResultAndEnginesAgree) {
  auto a = parse(run_pqrl(
      "qsvm train --bits 14 --seed 8 --train-size 120 --shots 300 --test-size 200 --json"));
  auto b = parse(run_pqrl(
      "qsvm train --bits 14 --seed 8 --train-size 120 --shots 300 --test-size 200 --json"));
  auto c =
      parse(run_pqrl("qsvm train --bits 14 --seed 8 --train-size 120 --shots 300 --test-size 200 "
                     "--engine statevector --json"));
  for (auto* j : {&a, &b, &c}) j->erase("seconds");
  EXPECT_EQ(a, b);
  c.erase("engine");
  a.erase("engine");
  EXPECT_EQ(a, c);
}

TEST(QsvmTrainCommand, OptionsChangeTheModel) {
  const auto none =
      parse(run_pqrl("qsvm train --bits 20 --seed 2 --noise none --t 1.5 --test-size 100 --json"));
  EXPECT_EQ(none["noise"], "none");
  EXPECT_EQ(none["shots"].get<long>(), 0);
  EXPECT_EQ(none["k"].get<long>(), 13);  // floor(20 − 1.5·log2 20) = floor(13.52)
  const auto bounded = parse(run_pqrl(
      "qsvm train --bits 20 --seed 2 --noise bounded --shots 5000 --test-size 100 --json"));
  EXPECT_EQ(bounded["noise"], "bounded");
  EXPECT_EQ(bounded["shots"].get<long>(), 5000);
}

TEST(QsvmTrainCommand, BadInputsAreExitTwo) {
  for (const char* args :
       {"qsvm train --bits 40 --seed 1 --engine statevector --json",
        "qsvm train --bits 16 --seed 1 --noise loud --json",
        "qsvm train --bits 16 --seed 1 --train-size 0 --json",
        "qsvm train --bits 16 --seed 1 --t 0 --json", "qsvm train --bits 8 --seed 1 --json"}) {
    const auto r = run_pqrl(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  EXPECT_THAT(run_pqrl("qsvm train --bits 16 --seed 1 --noise loud").err, HasSubstr("loud"));
}

}  // namespace

namespace {

TEST(QsvmCommand, KernelLearnerReportsRepairAndCost) {
  const auto j = parse(run_pqrl(
      "qsvm train --bits 14 --learner kernel --shots 200 --train-size 120 --test-size 50 --json"));
  EXPECT_EQ(j.at("learner"), "kernel");
  EXPECT_EQ(j.at("repair"), "clip");
  EXPECT_LT(j.at("min_eigenvalue_before_repair").get<double>(), 0.0);
  EXPECT_EQ(j.at("cost").at("training").at("state_evolutions"), 120);
  EXPECT_EQ(j.at("cost").at("training").at("overlap_estimates"), 120 * 119 / 2);
  EXPECT_EQ(j.at("cost").at("training").at("shots"), 200 * 120 * 119 / 2);
  EXPECT_FALSE(j.contains("s_prime"));
  // The default (explicit) output keeps its keys.
  const auto e = parse(run_pqrl("qsvm train --bits 14 --test-size 50 --json"));
  EXPECT_TRUE(e.contains("s_prime"));
  EXPECT_FALSE(e.contains("learner"));
}

TEST(QsvmCommand, BadLearnerRepairAndNoiseAreExitTwoWithOneLine) {
  for (const auto& [args, text] : std::vector<std::pair<std::string, std::string>>{
           {"--learner implicit", "learner 'implicit'"},
           {"--learner kernel --repair project", "repair 'project'"},
           {"--learner kernel --c -1", "C -1"},
           {"--learner kernel --noise adversarial", "not adversarial"},
           {"--noise loud", "noise 'loud'"}}) {
    const auto r = run_pqrl("qsvm train --bits 14 --test-size 5 " + args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_THAT(r.err, HasSubstr(text)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args;
  }
}

TEST(QsvmCommand, NoiseTableHasARowPerModelAndShotCount) {
  const auto r = run_pqrl("qsvm noise --bits 14 --shots 100,100000 --seeds 2 --test-size 50");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 7);
  EXPECT_THAT(r.out, HasSubstr("adversarial"));
  EXPECT_EQ(run_pqrl("qsvm noise --bits 14 --shots 0").exit_code, 2);
}

}  // namespace
