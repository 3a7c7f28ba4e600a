#include "pqrl/learners/experiment/cell_farm.hpp"

#include <fmt/format.h>

#include <algorithm>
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
  const auto cells = grid(config);
  return [&farm, context, compute, stats, cells](const std::vector<std::size_t>& indices,
                                                 const CellDeliver& deliver) {
    // Largest bit sizes first: a cell's cost grows steeply with its bits (the 128-bit
    // cells of the default grid take most of its time), and handing the big ones out
    // first lets the small ones fill the gaps instead of one big cell ending the run
    // alone (docs/cluster.md measures both orders). Results do not depend on the order.
    std::vector<std::size_t> order = indices;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return cells.at(a).bits > cells.at(b).bits;
    });
    FarmStats measured = farm.run(
        context, order, compute,
        [&](std::size_t index, const std::string& file, int, double) { deliver(index, file); });
    if (stats != nullptr) *stats = std::move(measured);
  };
}

}  // namespace pqrl::learners::experiment
