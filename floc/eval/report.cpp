#include "floc/eval/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "floc/eval/oracle.h"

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

namespace {
int DistinctCount(const std::vector<std::string>& v) {
  return static_cast<int>(std::set<std::string>(v.begin(), v.end()).size());
}
}  // namespace

nlohmann::json ObservationJson(const ObservationResult& r) {
  nlohmann::json j = RecallJson(r.metrics);
  std::vector<std::string> scene;
  std::vector<int> index;
  std::vector<double> error, yaw;
  for (const FrameRecord& f : r.frames) {
    scene.push_back(f.scene);
    index.push_back(f.index);
    error.push_back(f.error_m);
    yaw.push_back(f.yaw_error_deg);
  }
  j["floors"] = DistinctCount(scene);
  j["items"] = {{"scene", scene}, {"index", index}, {"error_m", error}, {"yaw_error_deg", yaw}};
  return j;
}

nlohmann::json TrackingResultJson(const TrackingResult& r) {
  nlohmann::json j = TrackingJson(r.metrics);
  j.update(HistoryJson(r.piece_errors_m));
  // What separates methods before a piece ends: success at tau after k filter updates (the
  // error after the k-th update below tau), and the updates until the error first falls below
  // 0.5 m (pieces that never get there are counted apart).
  size_t shortest = r.piece_errors_m.empty() ? 0 : r.piece_errors_m[0].size();
  for (const auto& p : r.piece_errors_m) shortest = std::min(shortest, p.size());
  const double n = static_cast<double>(r.piece_errors_m.size());
  const std::pair<double, const char*> taus[] = {{0.2, "0.2"}, {0.5, "0.5"}, {1.0, "1.0"}};
  for (int k : {5, 10, 20}) {
    if (static_cast<size_t>(k) > shortest || n == 0) continue;
    for (const auto& [tau, name] : taus) {
      int ok = 0;
      for (const auto& p : r.piece_errors_m) ok += PieceSucceeds(p[k - 1], tau);
      j[fmt::format("success_{}m_after_{}", name, k)] = ok / n;
    }
  }
  std::vector<double> first;
  for (const auto& p : r.piece_errors_m) {
    for (size_t h = 0; h < p.size(); ++h) {
      if (PieceSucceeds(p[h], 0.5)) {
        first.push_back(static_cast<double>(h + 1));
        break;
      }
    }
  }
  nlohmann::json conv = {
      {"threshold_m", 0.5}, {"pieces", r.piece_errors_m.size()}, {"converged", first.size()}};
  if (!first.empty()) {
    std::sort(first.begin(), first.end());
    conv["median_frames"] = first[first.size() / 2];
    double sum = 0;
    for (double f : first) sum += f;
    conv["mean_frames"] = sum / first.size();
  }
  j["frames_to_convergence"] = conv;
  j["floors"] = DistinctCount(r.piece_scenes);
  j["pieces"] = {{"scene", r.piece_scenes}, {"worst_last_m", r.piece_worst_m}};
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

void AddRoomPrior(const OracleOptions& o, nlohmann::json* j, std::string* label) {
  if (!o.room_prior.on()) return;
  (*j)["room_prior"] = {{"source", o.room_prior.source},
                        {"eps", o.room_prior.options.eps},
                        {"beta", o.room_prior.options.beta}};
  if (!o.room_prior.classifier.empty()) (*j)["room_prior"]["classifier"] = o.room_prior.classifier;
  *label += o.room_prior.source == "truth"        ? " + room prior (true type)"
            : o.room_prior.source == "classifier" ? " + room prior (classifier)"
                                                  : " + room prior";
}

void AddOdometry(const OracleOptions& o, nlohmann::json* j, std::string* label) {
  if (!o.odometry.on()) return;
  (*j)["odometry"] = {{"noise", o.odometry.noise},     {"trans_frac", o.odometry.trans_frac},
                      {"trans_m", o.odometry.trans_m}, {"yaw_frac", o.odometry.yaw_frac},
                      {"yaw_rad", o.odometry.yaw_rad}, {"seed", o.odometry.seed}};
  *label += " (noisy odometry)";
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
