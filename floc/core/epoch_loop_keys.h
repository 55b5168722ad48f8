#pragma once
// The epoch loop's keys of a run config's `train:` section, which every trainer reads alike
// (observation models, PF-net, LASER): epochs, early stopping (patience, min_epochs,
// min_delta), seed, threads and log_every. The trainers' options name these fields the same;
// each keeps its own defaults (the value already in the field is the key's default).
#include <string>

#include "floc/core/config.h"
#include "floc/core/epoch_loop.h"

namespace floc {

template <class RunOptions>
void ReadEpochLoopKeys(const ConfigNode& train, RunOptions* o) {
  o->epochs = train.GetInt("epochs", o->epochs, 1, 100000);
  o->patience = train.GetInt("patience", o->patience, 0, 100000);
  o->min_epochs = train.GetInt("min_epochs", o->min_epochs, 0, 100000);
  o->min_delta = train.GetDouble("min_delta", o->min_delta, 0.0, 1.0);
  o->seed = static_cast<uint64_t>(train.Get<int64_t>("seed", 0));
  o->threads = train.GetInt("threads", o->threads, 0, 4096);
  o->log_every = train.GetInt("log_every", o->log_every, 1, 1000000);
}

// The loop's options from those fields; `tag` prefixes the loop's log lines.
template <class RunOptions>
EpochLoopOptions EpochLoopOptionsOf(const std::string& tag, const RunOptions& o) {
  EpochLoopOptions loop;
  loop.tag = tag;
  loop.epochs = o.epochs;
  loop.patience = o.patience;
  loop.min_epochs = o.min_epochs;
  loop.min_delta = o.min_delta;
  return loop;
}

}  // namespace floc
