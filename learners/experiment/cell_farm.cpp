#include "pqrl/learners/experiment/cell_farm.hpp"

#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "pqrl/core/json_read.hpp"

namespace pqrl::learners::experiment {

using nlohmann::json;

std::string cell_farm_context(const ExperimentConfig& config, const std::string& version) {
  return json{{"config", to_json(config)}, {"version", version}}.dump();
}

ComputeFactory cell_farm_compute(const InstanceFactory& factory) {
  return [factory](const std::string& context) -> TaskCompute {
    const json j = parse_json_text(context, "separation task context");
    if (!j.is_object() || !j.contains("config") || !j.contains("version") ||
        !j.at("version").is_string()) {
      throw std::invalid_argument("separation task context: not {\"config\", \"version\"}");
    }
    auto config = std::make_shared<const ExperimentConfig>(config_from_json(j.at("config")));
    auto cells = std::make_shared<const std::vector<CellKey>>(grid(*config));
    const std::string version = j.at("version").get<std::string>();
    return [factory, config, cells, version](std::size_t index) {
      if (index >= cells->size()) {
        throw std::invalid_argument(
            fmt::format("separation: cell index {} beyond the grid of {}", index, cells->size()));
      }
      return cell_file_content(*config, (*cells)[index], factory, version);
    };
  };
}

CellExecutor farm_executor(TaskFarm& farm, const ExperimentConfig& config,
                           const std::string& version, const InstanceFactory& factory,
                           FarmStats* stats) {
  const std::string context = cell_farm_context(config, version);
  const ComputeFactory compute = cell_farm_compute(factory);
  return [&farm, context, compute, stats](const std::vector<std::size_t>& indices,
                                          const CellDeliver& deliver) {
    FarmStats measured = farm.run(
        context, indices, compute,
        [&](std::size_t index, const std::string& file, int, double) { deliver(index, file); });
    if (stats != nullptr) *stats = std::move(measured);
  };
}

}  // namespace pqrl::learners::experiment
