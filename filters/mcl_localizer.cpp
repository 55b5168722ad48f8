// Monte Carlo localization behind the Localizer interface.
#include "filters/localizer.h"
#include "floc/core/error.h"

namespace floc::filters {
namespace {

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

std::unique_ptr<Localizer> MakeMclLocalizer(const LocalizerOptions& o, const GridSpec& grid,
                                            std::vector<uint8_t> free_cells) {
  return std::make_unique<MclLocalizer>(grid, o.mcl, std::move(free_cells));
}

}  // namespace floc::filters
