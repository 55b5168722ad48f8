#include "filters/localizer.h"

#include <fmt/format.h>

#include "floc/core/error.h"

namespace floc::filters {
namespace {

// The histogram filter. After one update from the uniform prior the posterior is the normalized
// likelihood, so its argmax is the likelihood's, which ComputeLikelihood already found
// (prob_2d, argmax_o): Estimate returns that pose (exactly the single-frame path F3Loc and the
// parity tests use) until a Predict or a second Update.
class HistogramLocalizer final : public Localizer {
 public:
  HistogramLocalizer(const GridSpec& g, MotionModelOptions motion)
      : filter_(g.rows, g.cols, g.orientations, Motion(motion, g)) {}
  void Reset(uint64_t /*episode*/) override {
    filter_.ResetUniform();
    updates_ = 0;
    predicted_ = false;
  }
  void Update(const LikelihoodVolume& l) override {
    FLOC_CHECK(l.rows == filter_.rows() && l.cols == filter_.cols() &&
                   l.orientations == filter_.orientations(),
               "likelihood volume of another grid");
    filter_.Update(l.prob.data());
    if (updates_++ == 0 && !predicted_)
      first_ = ArgmaxPose(l.prob_2d.data(), l.argmax_o.data(), l.rows, l.cols, l.orientations);
  }
  void Predict(const geometry::Pose2& motion) override {
    filter_.Predict(motion);
    predicted_ = true;
  }
  CellPose Estimate() const override {
    if (updates_ == 1 && !predicted_) return first_;
    return filter_.Estimate();
  }
  const std::vector<float>* Belief() const override { return &filter_.belief(); }

 private:
  static MotionModelOptions Motion(MotionModelOptions m, const GridSpec& g) {
    m.cell_size_m = g.cell_size_m;
    return m;
  }
  HistogramFilter filter_;
  int updates_ = 0;
  bool predicted_ = false;
  CellPose first_;
};

// MCL: a fresh particle set per episode, seeded with seed + episode.
class MclLocalizer final : public Localizer {
 public:
  MclLocalizer(const GridSpec& g, MclOptions o, std::vector<uint8_t> free_cells)
      : grid_(g), options_(o), free_cells_(std::move(free_cells)) {}
  void Reset(uint64_t episode) override {
    if (mcl_) reinitializations_ += mcl_->reinitializations();
    MclOptions o = options_;
    o.seed = options_.seed + episode;
    mcl_ = std::make_unique<MonteCarloLocalizer>(grid_.rows, grid_.cols, grid_.orientations,
                                                 grid_.cell_size_m, free_cells_, o);
  }
  void Update(const LikelihoodVolume& l) override { Live().Update(l); }
  void Predict(const geometry::Pose2& motion) override { Live().Predict(motion); }
  CellPose Estimate() const override {
    FLOC_CHECK(mcl_ != nullptr, "MCL estimate before Reset");
    return mcl_->Estimate();
  }
  std::map<std::string, double> Stats() const override {
    return {{"mcl_reinitializations",
             static_cast<double>(reinitializations_ + (mcl_ ? mcl_->reinitializations() : 0))}};
  }

 private:
  MonteCarloLocalizer& Live() {
    FLOC_CHECK(mcl_ != nullptr, "MCL used before Reset");
    return *mcl_;
  }
  GridSpec grid_;
  MclOptions options_;
  std::vector<uint8_t> free_cells_;
  std::unique_ptr<MonteCarloLocalizer> mcl_;
  int reinitializations_ = 0;  // of the episodes before the current one
};

}  // namespace

LocalizerType ParseLocalizerType(const std::string& name, const std::string& where) {
  if (name == "histogram") return LocalizerType::kHistogram;
  if (name == "mcl") return LocalizerType::kMcl;
  throw Error(fmt::format("{}: unknown localizer '{}' (histogram, mcl)", where, name));
}

const char* LocalizerName(LocalizerType type) {
  switch (type) {
    case LocalizerType::kHistogram:
      return "histogram";
    case LocalizerType::kMcl:
      return "mcl";
  }
  return "?";
}

std::vector<std::string> LocalizerNames() { return {"histogram", "mcl"}; }

bool NeedsFreeCells(LocalizerType type) { return type == LocalizerType::kMcl; }

std::unique_ptr<Localizer> MakeLocalizer(const LocalizerOptions& o, const GridSpec& grid,
                                         std::vector<uint8_t> free_cells) {
  switch (o.type) {
    case LocalizerType::kHistogram:
      return std::make_unique<HistogramLocalizer>(grid, o.motion);
    case LocalizerType::kMcl:
      return std::make_unique<MclLocalizer>(grid, o.mcl, std::move(free_cells));
  }
  FLOC_CHECK(false, "unhandled localizer type");
  return nullptr;
}

}  // namespace floc::filters
