#include "floc/eval/report.h"

#include <fmt/format.h>

#include <algorithm>

namespace floc::eval {

nlohmann::json RecallJson(const RecallMetrics& m) {
  return {{"n", m.n},
          {"recall_0.1m", m.recall_0_1m},
          {"recall_0.5m", m.recall_0_5m},
          {"recall_1m", m.recall_1m},
          {"recall_1m_30deg", m.recall_1m_30deg}};
}

nlohmann::json TrackingJson(const TrackingMetrics& m) {
  nlohmann::json j = {{"n", m.n},
                      {"success_1.0m", m.success_1m},
                      {"success_0.5m", m.success_0_5m},
                      {"success_0.3m", m.success_0_3m},
                      {"success_0.2m", m.success_0_2m},
                      {"rmse_a_m", m.rmse_a_m}};
  j["rmse_s_m"] = m.rmse_s_m ? nlohmann::json(*m.rmse_s_m) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json HistoryJson(const std::vector<std::vector<double>>& pieces,
                           const std::vector<int>& history) {
  size_t shortest = pieces.empty() ? 0 : pieces[0].size();
  for (const auto& p : pieces) shortest = std::min(shortest, p.size());
  nlohmann::json frames = nlohmann::json::array(), errors = nlohmann::json::object();
  for (int h : history) {
    if (h < 1 || static_cast<size_t>(h) > shortest) continue;
    frames.push_back(h);
    nlohmann::json e = nlohmann::json::array();
    for (const auto& p : pieces) e.push_back(p[h - 1]);
    errors[std::to_string(h)] = e;
  }
  return {{"history_frames", frames}, {"history_errors_m", errors}};
}

std::string RecallTableHeader() {
  return "| method | n | R@0.1m | R@0.5m | R@1m | R@1m 30deg |\n|---|---:|---:|---:|---:|---:|\n";
}

std::string RecallTableRow(const std::string& method, const RecallMetrics& m) {
  return fmt::format("| {} | {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} |\n", method, m.n,
                     100 * m.recall_0_1m, 100 * m.recall_0_5m, 100 * m.recall_1m,
                     100 * m.recall_1m_30deg);
}

std::string TrackingTableHeader() {
  return "| method | pieces | S@1.0m | S@0.5m | S@0.3m | S@0.2m | RMSE(S) m | RMSE(A) m |\n"
         "|---|---:|---:|---:|---:|---:|---:|---:|\n";
}

std::string TrackingTableRow(const std::string& method, const TrackingMetrics& m) {
  return fmt::format(
      "| {} | {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {} | {:.2f} |\n", method, m.n,
      100 * m.success_1m, 100 * m.success_0_5m, 100 * m.success_0_3m, 100 * m.success_0_2m,
      m.rmse_s_m ? fmt::format("{:.2f}", *m.rmse_s_m) : std::string("n/a (none succeeded)"),
      m.rmse_a_m);
}

}  // namespace floc::eval
