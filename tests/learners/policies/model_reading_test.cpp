// Model files as a person may get them wrong: every number range- and integrality-checked,
// unknown fields refused, files read with size and depth limits; messages name the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "pqrl/learners/policies/pqc_model.hpp"
#include "pqrl/learners/policies/presets.hpp"

namespace {

// PREFIX, then `depth` nested empty arrays, then SUFFIX (built by append: GCC 12 warns
// falsely about operator+ on long temporaries).
std::string deep_json(const std::string& prefix, int depth, const std::string& suffix) {
  std::string out = prefix;
  out.append(static_cast<std::size_t>(depth), '[');
  out.append(static_cast<std::size_t>(depth), ']');
  out += suffix;
  return out;
}

namespace fs = std::filesystem;
using pqrl::learners::policies::model_from_json;
using pqrl::learners::policies::read_model_file;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* valid =
    R"({"qubits": 2, "depth": 1, "topology": "none", "kind": "softmax", "observables": [[{"z": [0]}], [{"z": [1], "weight": 1}]]})";

// The message model_from_json gives for `valid` with `key` set to the JSON `value`.
std::string refusal_with(const std::string& key, const std::string& value) {
  nlohmann::json j = nlohmann::json::parse(valid);
  j[key] = nlohmann::json::parse(value);
  try {
    (void)model_from_json(j);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << key << " = " << value;
  return {};
}

void expect_plain(const std::string& message) {
  EXPECT_THAT(message, Not(HasSubstr("::"))) << message;
  EXPECT_THAT(message, Not(HasSubstr("json.exception"))) << message;
}

TEST(ModelReading, NumbersAreRangeAndIntegralityChecked) {
  // Before: depth 2^32+5 was read as 5 and qubits 4.7 as 4.
  const std::string depth = refusal_with("depth", "4294967301");
  EXPECT_THAT(depth, HasSubstr("model: field 'depth' is not an integer"));
  expect_plain(depth);
  const std::string qubits = refusal_with("qubits", "4.7");
  EXPECT_THAT(qubits, HasSubstr("field 'qubits' is not an integer"));
  expect_plain(qubits);
  EXPECT_THAT(refusal_with("qubits", "25"), HasSubstr("field 'qubits' = 25 is outside [1, 24]"));
  EXPECT_THAT(refusal_with("beta", "\"1\""), HasSubstr("field 'beta' has the wrong type"));
  EXPECT_THAT(
      refusal_with("trainable_entanglement", "1"),
      HasSubstr("field 'trainable_entanglement' has the wrong type: expected true or false"));
  EXPECT_THAT(refusal_with("observables", R"([[{"z": [0], "weight": 1.5}]])"),
              HasSubstr("field 'observables[0][0].weight' is not an integer"));
  EXPECT_THAT(refusal_with("observables", R"([[{"z": [4294967296]}]])"),
              HasSubstr("field 'observables[0][0].z[0]' is not an integer"));
  EXPECT_THAT(refusal_with("depth", "0"), HasSubstr("model: depth 0 (need >= 1)"));
  nlohmann::json raw = nlohmann::json::parse(
      R"({"qubits": 1, "depth": 1, "topology": "none", "kind": "raw", "projectors": [[0], [-1]]})");
  try {
    (void)model_from_json(raw);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("field 'projectors[1][0]' is not an integer"));
  }
}

TEST(ModelReading, UnknownFieldsAreRefused) {
  EXPECT_THAT(refusal_with("dept", "5"), HasSubstr("model: unknown field 'dept'"));
  EXPECT_THAT(refusal_with("observables", R"([[{"z": [0], "coef": 2}]])"),
              HasSubstr("unknown field 'observables[0][0].coef'"));
  EXPECT_THAT(refusal_with("projectors", "[[0, 1, 2, 3]]"),
              HasSubstr("field 'projectors' is not allowed in a softmax model"));
}

TEST(ModelReading, EveryPresetRoundTripsThroughTheReader) {
  for (const auto& name : pqrl::learners::policies::preset_names()) {
    const auto model = pqrl::learners::policies::preset_model(name);
    const auto json = pqrl::learners::policies::to_json(model);
    const auto back = model_from_json(nlohmann::json::parse(json.dump()));
    EXPECT_EQ(back, model) << name;
    EXPECT_EQ(pqrl::learners::policies::to_json(back).dump(), json.dump()) << name;
  }
}

struct ModelFiles : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("pqrl_model_reading_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return dir / name;
  }
  static std::string refusal(const fs::path& file) {
    try {
      (void)read_model_file(file);
    } catch (const std::exception& e) {
      return e.what();
    }
    ADD_FAILURE() << file;
    return {};
  }
};

TEST_F(ModelFiles, MessagesNameTheFile) {
  const auto good = write("good.json", valid);
  EXPECT_EQ(read_model_file(good), model_from_json(nlohmann::json::parse(valid)));
  const auto typo = write("typo.json", R"({"qubits": 2, "depht": 1})");
  EXPECT_THAT(refusal(typo), HasSubstr("model '" + typo.string() + "': "));
  const auto broken = write("broken.json", "{\"qubits\": 2,");
  const std::string m = refusal(broken);
  EXPECT_THAT(m, HasSubstr("model '" + broken.string() + "' is not valid JSON"));
  expect_plain(m);
  const auto topology = write(
      "ring.json",
      R"({"qubits": 1, "depth": 1, "topology": "ring", "kind": "raw", "projectors": [[0, 1]]})");
  EXPECT_EQ(refusal(topology),
            "model '" + topology.string() +
                "': unknown topology 'ring' (all-to-all, circular, one-to-one, none)");
}

TEST_F(ModelFiles, DeepNestingAndFifosAreRefused) {
  const auto deep = write("deep.json", deep_json("{\"observables\": ", 100000, "}"));
  const std::string m = refusal(deep);
  EXPECT_THAT(m, HasSubstr("deeper than the limit"));
  expect_plain(m);
  const fs::path fifo = dir / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(refusal(fifo), HasSubstr("not a regular file"));
}

}  // namespace
