#include "floc/core/epoch_loop.h"

#include <catch2/catch.hpp>
#include <vector>

#include "floc/core/file_io.h"
#include "tests/testing.h"

namespace {

// A trainer whose epochs return fixed validation losses (and metrics), recording the loop's calls.
struct FakeTrainer {
  std::vector<double> val_loss, metric;  // per epoch; metric empty: selection by val loss
  std::vector<int> ran, best_saved, last_saved;
  floc::RunRecord last_record;

  floc::EpochHooks Hooks() {
    floc::EpochHooks h;
    h.run = [this](int epoch) {
      ran.push_back(epoch);
      floc::EpochOutcome e;
      e.train_loss = 1.0 + epoch;
      e.val_loss = val_loss.at(static_cast<size_t>(epoch));
      if (!metric.empty()) e.metric = metric.at(static_cast<size_t>(epoch));
      e.items = 10;
      e.train_seconds = 2;
      e.row = {{"epoch", epoch}, {"val_loss", e.val_loss}};
      e.text = "figures";
      return e;
    };
    h.save = [this](int epoch, bool improved, const floc::RunRecord& r) {
      if (improved) best_saved.push_back(epoch);
      last_saved.push_back(epoch);
      last_record = r;
    };
    return h;
  }
};

floc::EpochLoopOptions Options(int epochs, int patience, int min_epochs) {
  floc::EpochLoopOptions o;
  o.tag = "test";
  o.epochs = epochs;
  o.patience = patience;
  o.min_epochs = min_epochs;
  o.min_delta = 0.01;
  return o;
}

}  // namespace

TEST_CASE("epoch loop: best.pt by val loss or by the metric, early stop after patience",
          "[epoch_loop]") {
  FakeTrainer t;
  t.val_loss = {1.0, 0.8, 0.795, 0.9, 0.85, 0.5};
  const std::string stem = floc::testing::TempDir("epoch_loop") + "/metrics";
  const floc::RunLog log(stem, {"epoch", "val_loss"}, floc::RunLog::Mode::kFresh);
  const floc::RunSummary s = floc::RunEpochs(Options(6, 2, 0), {}, t.Hooks(), &log);
  // 0.795 is within min_delta of 0.8: no improvement; epochs 2 and 3 without one -> stop.
  CHECK(t.ran == std::vector<int>{0, 1, 2, 3});
  CHECK(t.best_saved == std::vector<int>{0, 1});
  CHECK(t.last_saved == t.ran);
  CHECK(s.epochs_run == 4);
  CHECK(s.best_epoch == 1);
  CHECK(s.best_metric == -0.8);
  CHECK(s.best_metric_name == "-val_loss");
  CHECK(s.best_val_loss_epoch == 1);
  CHECK(s.stopped_early);
  CHECK(s.converged);
  CHECK(s.last_val_loss == 0.9);
  CHECK(s.last_train_loss == 4.0);
  CHECK(s.items_per_second == 5.0);
  CHECK(floc::ReadFile(stem + ".csv") == "epoch,val_loss\n0,1.0\n1,0.8\n2,0.795\n3,0.9\n");

  // A selection metric picks best.pt on its own (strictly higher), the plateau still stops.
  FakeTrainer m;
  m.val_loss = t.val_loss;
  m.metric = {0.1, 0.3, 0.35, 0.2, 0.0, 0.0};
  const floc::RunSummary sm = floc::RunEpochs(Options(6, 2, 0), {}, m.Hooks(), nullptr);
  CHECK(m.best_saved == std::vector<int>{0, 1, 2});
  CHECK(sm.best_epoch == 2);
  CHECK(sm.best_metric == 0.35);
  CHECK(sm.best_val_loss_epoch == 1);
}

TEST_CASE("epoch loop: min_epochs holds the early stop and a resumed stopped run stays stopped",
          "[epoch_loop]") {
  FakeTrainer t;
  t.val_loss = {1.0, 1.0, 1.0, 1.0, 0.5, 0.4};
  const floc::RunSummary s = floc::RunEpochs(Options(6, 1, 5), {}, t.Hooks(), nullptr);
  CHECK(t.ran == std::vector<int>{0, 1, 2, 3, 4, 5});  // no stop before 5 epochs, then gains
  CHECK_FALSE(s.stopped_early);
  CHECK_FALSE(s.converged);  // still improving at the last epoch
  CHECK(s.best_epoch == 5);

  // Resume from the record after epoch 1 of a run that stops at patience 1: epochs 2.. run.
  FakeTrainer a;
  a.val_loss = {1.0, 0.5, 0.6, 0.7};
  floc::RunEpochs(Options(2, 1, 0), {}, a.Hooks(), nullptr);
  FakeTrainer b;
  b.val_loss = a.val_loss;
  const floc::RunSummary sb = floc::RunEpochs(Options(4, 1, 0), a.last_record, b.Hooks(), nullptr);
  CHECK(b.ran == std::vector<int>{2});
  CHECK(sb.epochs_run == 3);
  CHECK(sb.best_epoch == 1);
  CHECK(sb.stopped_early);
  // A record that had stopped runs nothing more.
  FakeTrainer c;
  c.val_loss = a.val_loss;
  const floc::RunSummary sc = floc::RunEpochs(Options(4, 1, 0), b.last_record, c.Hooks(), nullptr);
  CHECK(c.ran.empty());
  CHECK(sc.epochs_run == 3);
  CHECK(sc.stopped_early);
  CHECK(sc.items_per_second == 5.0);
}
