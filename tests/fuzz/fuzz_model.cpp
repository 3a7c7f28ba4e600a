// The model reader: refuses with std::invalid_argument, or returns a valid model whose
// JSON reads back to the same model and whose circuit builds.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "pqrl/core/json_read.hpp"
#include "pqrl/learners/policies/pqc_model.hpp"

namespace policies = pqrl::learners::policies;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  policies::PqcModel model;
  try {
    // Up to 10 qubits keep the RAW partition check (2^n basis states) fast.
    model = policies::model_from_json(pqrl::parse_json_text(text, "model"));
    if (model.qubits > 10) return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const auto json = policies::to_json(model);
  if (policies::model_from_json(pqrl::parse_json_text(json.dump(), "model")) != model)
    __builtin_trap();
  if (model.depth <= 64) (void)policies::build_circuit(model);
  return 0;
}
