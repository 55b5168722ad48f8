#include "floc/eval/frame_localizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "floc/core/error.h"
#include "floc/core/stopwatch.h"
#include "floc/eval/oracle.h"

namespace floc::eval {
std::vector<uint8_t> SampleOnCells(const std::vector<uint8_t>& raster, int raster_rows,
                                   int raster_cols, const geometry::Desdf& d) {
  std::vector<uint8_t> m(static_cast<size_t>(d.rows) * d.cols, 0);
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) {
      const int row = static_cast<int>(d.CellYToRow(r)), col = static_cast<int>(d.CellXToCol(c));
      if (row >= 0 && col >= 0 && row < raster_rows && col < raster_cols)
        m[static_cast<size_t>(r) * d.cols + c] =
            raster[static_cast<size_t>(row) * raster_cols + col];
    }
  return m;
}

int RoomIdAt(const data::RoomRaster& rooms, const geometry::Floorplan& floorplan,
             const geometry::Pose2& pose) {
  return rooms.IdAt(static_cast<int>(std::floor(floorplan.WorldToRow(pose.y_m))),
                    static_cast<int>(std::floor(floorplan.WorldToCol(pose.x_m))));
}

SceneMaps LoadSceneMaps(const std::string& map_path, const std::string& name,
                        const OracleOptions& o, const std::string& cache_dir) {
  SceneMaps m;
  m.floorplan = geometry::Floorplan::LoadPng(map_path, o.resolution_m_per_px);
  geometry::DesdfOptions d = o.desdf;
  d.threads = o.threads;
  m.desdf = geometry::LoadOrComputeDesdf(m.floorplan, d, cache_dir + "/" + name);
  if (filters::FindLocalizer(o.localizer.method).needs_free_cells)
    m.free_cells = FreeCells(m.floorplan, m.desdf);
  if (o.room_prior.on()) {
    const std::string dir = map_path.substr(0, map_path.rfind('/'));
    m.rooms = data::LoadRoomRaster(dir, m.floorplan.rows(), m.floorplan.cols(),
                                   m.floorplan.resolution_m_per_px());
    m.room_cells = SampleOnCells(m.rooms.ids, m.rooms.rows, m.rooms.cols, m.desdf);
    m.room_present = filters::PresentRoomTypes(m.room_cells, m.rooms.NumIds());
  }
  return m;
}

FrameLocalizer::FrameLocalizer(const OracleOptions& o, double f_w)
    : options_(o.localizer),
      likelihood_options_(o.likelihood),
      room_source_(o.room_prior.source),
      room_options_(o.room_prior.options),
      rays_(o.rays) {
  rays_.f_w = f_w;
  likelihood_options_.threads = o.threads;
  options_.motion.threads = o.threads;
}

void FrameLocalizer::UseMaps(const SceneMaps& maps) {
  if (localizer_) {
    for (const auto& [k, v] : localizer_->Stats()) done_stats_[k] += v;
  }
  const geometry::Desdf& d = maps.desdf;
  localizer_ = filters::MakeLocalizer(options_, {d.rows, d.cols, d.orientations, d.cell_size_m},
                                      maps.free_cells);
  maps_ = &maps;
}

void FrameLocalizer::Begin(uint64_t episode) {
  FLOC_CHECK(localizer_ != nullptr, "FrameLocalizer::UseMaps first");
  localizer_->Reset(episode);
}

filters::CellPose FrameLocalizer::Observe(const float* depths, int columns) {
  return ObserveRays(geometry::RaysFromColumnDepths(depths, columns, rays_));
}

filters::CellPose FrameLocalizer::ObserveRays(const std::vector<float>& rays) {
  FLOC_CHECK(maps_ != nullptr, "FrameLocalizer::UseMaps first");
  const geometry::Desdf& d = maps_->desdf;
  const auto t0 = Clock::now();
  filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, rays.data(),
                             static_cast<int>(rays.size()), likelihood_options_, &volume_);
  ApplyRoomEvidence();
  const auto t1 = Clock::now();
  localizer_->Update(volume_);
  const filters::CellPose estimate = localizer_->Estimate();
  likelihood_ms_ += Ms(t0, t1);
  filter_ms_ += Ms(t1, Clock::now());
  ++updates_;
  return estimate;
}

filters::CellPose FrameLocalizer::ObserveVolume(filters::LikelihoodVolume* volume) {
  FLOC_CHECK(maps_ != nullptr, "FrameLocalizer::UseMaps first");
  const geometry::Desdf& d = maps_->desdf;
  FLOC_CHECK(volume->rows == d.rows && volume->cols == d.cols &&
                 volume->orientations == d.orientations &&
                 volume->prob.size() == static_cast<size_t>(d.rows) * d.cols * d.orientations,
             "a likelihood volume of the scene's DESDF grid");
  std::swap(volume_, *volume);
  const auto t0 = Clock::now();
  ApplyRoomEvidence();
  const auto t1 = Clock::now();
  likelihood_ms_ += Ms(t0, t1);
  localizer_->Update(volume_);
  const filters::CellPose estimate = localizer_->Estimate();
  filter_ms_ += Ms(t1, Clock::now());
  ++updates_;
  return estimate;
}

void FrameLocalizer::SetTruePose(const geometry::Pose2& pose) {
  room_evidence_.clear();
  if (room_source_ != "truth") return;
  FLOC_CHECK(maps_ != nullptr && !maps_->room_cells.empty(), "room prior without room types");
  const int id = RoomIdAt(maps_->rooms, maps_->floorplan, pose);
  // A pose on no labelled pixel (a door opening) gives no evidence.
  if (id == 0) return;
  room_evidence_.assign(static_cast<size_t>(maps_->rooms.NumIds()), 0.0f);
  room_evidence_[static_cast<size_t>(id)] = 1.0f;
}

void FrameLocalizer::SetRoomTypeProbs(const std::vector<float>& probs,
                                      const std::vector<std::string>& types) {
  FLOC_CHECK(probs.size() == types.size(), "one probability per room type");
  FLOC_CHECK(maps_ != nullptr && !maps_->room_cells.empty(), "room prior without room types");
  room_evidence_.assign(static_cast<size_t>(maps_->rooms.NumIds()), 0.0f);
  for (const auto& [id, name] : maps_->rooms.names) {
    const auto it = std::find(types.begin(), types.end(), name);
    if (it != types.end()) room_evidence_[static_cast<size_t>(id)] = probs[it - types.begin()];
  }
}

void FrameLocalizer::ApplyRoomEvidence() {
  if (room_evidence_.empty()) return;
  if (filters::ApplyRoomPrior(maps_->room_cells, maps_->room_present, room_evidence_, room_options_,
                              &volume_))
    ++room_prior_frames_;
  room_evidence_.clear();
}

void FrameLocalizer::Move(const geometry::Pose2& from, const geometry::Pose2& to) {
  MoveBy(geometry::RelativePose(from, to));
}

void FrameLocalizer::MoveBy(const geometry::Pose2& motion) {
  const auto t0 = Clock::now();
  localizer_->Predict(motion);
  filter_ms_ += Ms(t0, Clock::now());
}

std::map<std::string, double> FrameLocalizer::Stats() const {
  std::map<std::string, double> s = done_stats_;
  if (room_source_ != "none") s["room_prior_frames"] = room_prior_frames_;
  if (localizer_) {
    for (const auto& [k, v] : localizer_->Stats()) s[k] += v;
  }
  return s;
}

}  // namespace floc::eval
