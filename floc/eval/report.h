#pragma once
// Results as JSON (the contract outside scripts rely on) and Markdown table rows.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floc/eval/metrics.h"

namespace floc::eval {

struct ObservationResult;
struct TrackingResult;

// Keys: n, recall_0.1m, recall_0.5m, recall_1m, recall_1m_30deg (fractions in [0, 1]).
nlohmann::json RecallJson(const RecallMetrics& m);
// Keys: n, success_1.0m, success_0.5m, success_0.3m, success_0.2m, rmse_s_m (null when no
// piece succeeded at 1 m), rmse_a_m.
nlohmann::json TrackingJson(const TrackingMetrics& m);
// RecallJson of the result plus `floors` (distinct scenes) and `items`, the per-frame outcomes
// in columns: scene, index, error_m, yaw_error_deg (what `floc tables` pairs rows on).
nlohmann::json ObservationJson(const ObservationResult& r);
// TrackingJson and HistoryJson of the result plus `floors` and `pieces`: scene and
// worst_last_m (the largest error of a piece's scored frames) per piece.
nlohmann::json TrackingResultJson(const TrackingResult& r);
// Keys history_frames (those of `history` that every piece reaches) and history_errors_m: for
// each of them (as a string), every piece's position error after that many filter updates.
nlohmann::json HistoryJson(const std::vector<std::vector<double>>& piece_errors_m,
                           const std::vector<int>& history = {1, 5, 10, 20});

// The room prior a result ran with ("room_prior": source, eps, beta) and the suffix its method
// label gets (" + room prior (true type)"); nothing when it was off.
struct OracleOptions;
void AddRoomPrior(const OracleOptions& options, nlohmann::json* result, std::string* label);
// A tracking result's odometry (`odometry` key and a label suffix) when it is noisy.
void AddOdometry(const OracleOptions& options, nlohmann::json* result, std::string* label);

std::string RecallTableHeader();
std::string RecallTableRow(const std::string& method, const RecallMetrics& m);
std::string TrackingTableHeader();
std::string TrackingTableRow(const std::string& method, const TrackingMetrics& m);

}  // namespace floc::eval
