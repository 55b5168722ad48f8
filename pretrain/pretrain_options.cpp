#include "pretrain/pretrain_options.h"

#include <fmt/format.h>

#include "floc/core/config.h"
#include "floc/core/file_io.h"
#include "floc/models/observation_model.h"
#include "pretrain/method_registry.h"

namespace floc::pretrain {

PretrainOptions LoadPretrainOptions(const ConfigNode& n) {
  PretrainOptions o;
  std::vector<std::string> names;
  for (const MethodEntry& m : PretrainMethods()) names.emplace_back(m.name);
  o.method = n.GetChoice("method", o.method, names);
  for (const MethodEntry& m : PretrainMethods()) {
    if (m.name != o.method && n.Has(m.name))
      n.Fail(m.name,
             fmt::format("only applies to method: {} (this config trains {})", m.name, o.method));
  }
  const ConfigNode d = n.Child("data");
  o.data.episodes_dir = d.Require<std::string>("episodes");
  o.data.split_file = d.Get<std::string>("split_file", "");
  o.data.max_images = d.GetInt("max_images", 0, 0, 100000000);
  o.holdout_fraction = d.GetDouble("holdout_fraction", o.holdout_fraction, 0.0, 0.9);
  d.Finish();
  if (!DirExists(o.data.episodes_dir))
    d.Fail("episodes", fmt::format("'{}' does not exist", o.data.episodes_dir));
  if (!o.data.split_file.empty() && !FileExists(o.data.split_file))
    d.Fail("split_file", fmt::format("'{}' does not exist", o.data.split_file));
  const ConfigNode im = n.Child("images");
  o.width = im.GetInt("width", o.width, 16, 4096);
  o.height = im.GetInt("height", o.height, 16, 4096);
  o.augment.min_crop_scale = im.GetDouble("min_crop_scale", o.augment.min_crop_scale, 0.05, 1.0);
  o.augment.flip = im.Get<bool>("flip", o.augment.flip);
  o.augment.color_jitter = im.GetDouble("color_jitter", o.augment.color_jitter, 0.0, 1.0);
  im.Finish();
  o.cleaning = LoadCleaningOptions(n.Child("cleaning"));
  const ConfigNode en = n.Child("encoder");
  o.trunk = models::LoadResNetOptions(en.Child("trunk"), o.trunk);
  o.trunk.last_layer = 4;
  o.init = en.Get<std::string>("init", "");
  o.init_prefix = en.Get<std::string>("init_prefix", "");
  en.Finish();
  if (!o.init.empty() && !FileExists(o.init)) en.Fail("init", MissingWeightsMessage(o.init));
  const ConfigNode g = n.Child("graph");
  o.knn.k = g.GetInt("k", o.knn.k, 1, 1000);
  o.knn.min_similarity =
      static_cast<float>(g.GetDouble("min_similarity", o.knn.min_similarity, -1.0, 1.0));
  o.knn.block_rows = g.GetInt("block_rows", o.knn.block_rows, 1, 1000000);
  g.Finish();
  const ConfigNode c = n.Child("clustering");
  o.clustering.trials = c.GetInt("trials", o.clustering.trials, 1, 1000);
  o.clustering.min_cluster_size =
      c.GetInt("min_cluster_size", o.clustering.min_cluster_size, 1, 1000000);
  c.Finish();
  const ConfigNode op = n.Child("optim");
  o.lr = op.GetDouble("lr", o.lr, 0.0, 10.0);
  o.weight_decay = op.GetDouble("weight_decay", o.weight_decay, 0.0, 1.0);
  op.Finish();
  const ConfigNode t = n.Child("train");
  o.epochs = t.GetInt("epochs", o.epochs, 1, 100000);
  o.batch_size = t.GetInt("batch_size", o.batch_size, 2, 100000);
  o.steps_per_epoch = t.GetInt("steps_per_epoch", 0, 0, 100000000);
  o.embed_batch = t.GetInt("embed_batch", o.embed_batch, 1, 100000);
  o.threads = t.GetInt("threads", o.threads, 0, 4096);
  o.seed = static_cast<uint64_t>(t.Get<int64_t>("seed", 0));
  o.snapshot_epochs = t.Get<std::vector<int>>("snapshot_epochs", {});
  for (size_t i = 0; i < o.snapshot_epochs.size(); ++i) {
    const int e = o.snapshot_epochs[i];
    if (e < 1 || e > o.epochs || (i > 0 && e <= o.snapshot_epochs[i - 1]))
      t.Fail("snapshot_epochs",
             fmt::format("{} is not an ascending epoch in 1..{} (train.epochs)", e, o.epochs));
  }
  t.Finish();
  o.knn.threads = o.cleaning.threads = o.threads;
  o.clustering.seed = o.seed;
  o.spec = FindPretrainMethod(o.method).load(n.Child(o.method), o);
  n.Finish();
  return o;
}

}  // namespace floc::pretrain
