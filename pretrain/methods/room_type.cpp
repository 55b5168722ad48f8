#include "pretrain/methods/room_type.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/dist/distributed.h"
#include "pretrain/embedding.h"
#include "pretrain/image_bank.h"
#include "pretrain/methods/simclr.h"

namespace floc::pretrain {
namespace {

struct RoomTypeOptions {};

class RoomType final : public PretrainMethod {
 public:
  RoomType(const RoomTypeOptions& /*options*/, const MethodSetup& setup)
      : o_(setup.options), types_(ReadEvalRoomTypes(setup.collection, &names_)) {
    if (names_.empty())
      throw Error(fmt::format("{}/captures_eval_only.csv: no capture lies in a room",
                              setup.collection.dir));
    head_ = torch::nn::Linear(setup.dim, static_cast<int64_t>(names_.size()));
  }

  std::vector<torch::nn::Module*> Heads() override { return {head_.ptr().get()}; }
  int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& /*rng*/) override {
    right_ = 0;
    seen_ = 0;
    return static_cast<int64_t>(ctx.meta.size());
  }
  Batch SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) override {
    return UniformBatch(size, images, rng);
  }
  torch::Tensor Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) override {
    const torch::Tensor rows = in.bank_rows.narrow(0, in.begin, in.size).contiguous();
    const int64_t* r = rows.data_ptr<int64_t>();
    std::vector<int64_t> labels(static_cast<size_t>(in.size));
    for (int64_t i = 0; i < in.size; ++i) labels[static_cast<size_t>(i)] = types_[r[i]];
    const torch::Tensor y = torch::tensor(labels, torch::kInt64);
    const torch::Tensor logits = head_->forward(
        enc->forward(Augment(in.images, o_.augment, rng).narrow(0, in.begin, in.size)));
    const torch::Tensor known = y >= 0;
    const int64_t n = known.sum().item<int64_t>();
    if (n == 0) return logits.sum() * 0.0;  // no capture of this slice lies in a room
    right_ += (logits.argmax(1) == y).logical_and(known).sum().item<int64_t>();
    seen_ += n;
    return torch::nn::functional::cross_entropy(
        logits, y, torch::nn::functional::CrossEntropyFuncOptions().ignore_index(-1));
  }
  std::vector<std::string> LogColumns() const override {
    return {"type_accuracy", "held_type_accuracy"};
  }
  std::vector<double> EndEpoch(StyleEncoder& /*enc*/, const EpochEnd& end, dist::Distributed& dd,
                               std::mt19937_64& /*rng*/) override {
    std::vector<double> counts = {static_cast<double>(right_), static_cast<double>(seen_)};
    if (dd.active()) counts = dd.AllReduceSum(counts);
    double held = std::nan("");
    if (!end.held_rows.empty()) {
      torch::NoGradGuard no_grad;
      const torch::Tensor pred = head_->forward(ToTensor(end.embed(end.held_rows))).argmax(1);
      int64_t right = 0, n = 0;
      for (size_t i = 0; i < end.held_rows.size(); ++i) {
        const int t = types_[static_cast<size_t>(end.held_rows[i])];
        if (t < 0) continue;
        ++n;
        right += pred[static_cast<int64_t>(i)].item<int64_t>() == t;
      }
      if (n > 0) held = static_cast<double>(right) / n;
    }
    return {counts[1] > 0 ? counts[0] / counts[1] : std::nan(""), held};
  }

 private:
  const PretrainOptions& o_;
  std::vector<std::string> names_;
  std::vector<int> types_;  // per collection image
  torch::nn::Linear head_{nullptr};
  int64_t right_ = 0, seen_ = 0;
};

}  // namespace

std::vector<int> ReadEvalRoomTypes(const Collection& c, std::vector<std::string>* types) {
  const std::vector<EvalRoom> table = ReadEvalRoomTable(c);
  if (table.empty())
    throw Error(
        fmt::format("{}/captures_eval_only.csv: not found (room_type is the supervised "
                    "control: it reads each capture's true room type there)",
                    c.dir));
  // A capture outside every room (room_id < 0) has no type.
  std::set<std::string> names;
  for (const EvalRoom& r : table) {
    if (r.room_id < 0) continue;
    if (r.room_type.empty())
      throw Error(fmt::format("{}/captures_eval_only.csv: no room_type for a capture in room {}",
                              c.dir, r.room_id));
    names.insert(r.room_type);
  }
  types->assign(names.begin(), names.end());
  std::vector<int> out(c.size(), -1);
  for (size_t i = 0; i < c.size(); ++i) {
    if (table[i].room_id < 0) continue;
    out[i] = static_cast<int>(std::find(types->begin(), types->end(), table[i].room_type) -
                              types->begin());
  }
  return out;
}

std::shared_ptr<const MethodSpec> LoadRoomType(const ConfigNode& section,
                                               const PretrainOptions& /*common*/) {
  section.Finish();
  return std::make_shared<OptionsSpec<RoomType, RoomTypeOptions>>(RoomTypeOptions{});
}

}  // namespace floc::pretrain
