#include "pqrl/learners/experiment/cost_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>

namespace pqrl::learners::experiment {

std::vector<CellEstimate> estimate_costs(const std::vector<CellKey>& cells,
                                         const std::vector<CellResult>& measured) {
  // Mean cost per (env, agent) and bits.
  using Kind = std::pair<int, std::string>;
  std::map<Kind, std::map<long, std::pair<double, int>>> sums;
  for (const auto& cell : measured) {
    auto& [sum, count] = sums[{static_cast<int>(cell.key.env), cell.key.agent}][cell.key.bits];
    sum += cell.timing.total_seconds;
    ++count;
  }
  std::vector<CellEstimate> out;
  for (const auto& key : cells) {
    CellEstimate e{key, std::nullopt, "unknown"};
    const auto kind = sums.find({static_cast<int>(key.env), key.agent});
    if (kind != sums.end()) {
      const auto& by_bits = kind->second;
      if (const auto it = by_bits.find(key.bits); it != by_bits.end()) {
        e.seconds = it->second.first / it->second.second;
        e.basis = "measured";
      } else if (by_bits.size() == 1) {
        e.seconds = by_bits.begin()->second.first / by_bits.begin()->second.second;
        e.basis = "fitted";
      } else {
        // Least squares of log cost on log bits over the measured sizes.
        double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
        for (const auto& [bits, sc] : by_bits) {
          const double x = std::log(static_cast<double>(bits));
          const double y = std::log(std::max(sc.first / sc.second, 1e-6));
          sx += x;
          sy += y;
          sxx += x * x;
          sxy += x * y;
          n += 1;
        }
        const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        const double intercept = (sy - slope * sx) / n;
        e.seconds = std::exp(intercept + slope * std::log(static_cast<double>(key.bits)));
        e.basis = "fitted";
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace pqrl::learners::experiment
