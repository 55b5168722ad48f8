// The histogram filter (F3Loc) behind the Localizer interface.
#include "filters/localizer.h"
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

}  // namespace

std::unique_ptr<Localizer> MakeHistogramLocalizer(const LocalizerOptions& o, const GridSpec& grid,
                                                  std::vector<uint8_t> /*free_cells*/) {
  return std::make_unique<HistogramLocalizer>(grid, o.motion);
}

}  // namespace floc::filters
