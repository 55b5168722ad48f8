#pragma once
// Results as JSON (the contract outside scripts rely on) and Markdown table rows.
#include <nlohmann/json.hpp>
#include <string>

#include "floc/eval/metrics.h"

namespace floc::eval {

// Keys: n, recall_0.1m, recall_0.5m, recall_1m, recall_1m_30deg (fractions in [0, 1]).
nlohmann::json RecallJson(const RecallMetrics& m);
// Keys: n, success_1.0m, success_0.5m, success_0.3m, success_0.2m, rmse_s_m (null when no
// piece succeeded at 1 m), rmse_a_m.
nlohmann::json TrackingJson(const TrackingMetrics& m);

std::string RecallTableHeader();
std::string RecallTableRow(const std::string& method, const RecallMetrics& m);
std::string TrackingTableHeader();
std::string TrackingTableRow(const std::string& method, const TrackingMetrics& m);

}  // namespace floc::eval
