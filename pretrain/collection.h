#pragma once
// Stage 1 of the method: the images of the navigation episodes with their metadata (scene,
// episode, difficulty, capture position), read from <episodes>/captures.csv as the synthetic
// benchmark writes it (a user's own data in the same layout works unchanged). Ground-truth
// rooms live in a separate file that only the evaluation reads (cluster purity, NMI).
#include <cstdint>
#include <string>
#include <vector>

#include "floc/geometry/pose.h"

namespace floc::pretrain {

enum class Difficulty : int8_t { kEasy = 0, kMedium = 1, kHard = 2 };
// "easy" | "medium" | "hard"; anything else throws naming `where`.
Difficulty ParseDifficulty(const std::string& s, const std::string& where);

// What training may know about an image. Ids are dense indices into Collection's name tables.
struct ImageMeta {
  int32_t scene = 0;
  int32_t episode = 0;  // unique over the whole collection (scene and episode number)
  int32_t position =
      0;  // unique over the whole collection: images of one capture position share it
  Difficulty difficulty = Difficulty::kEasy;
};

struct Collection {
  std::string dir;                  // the episodes folder
  std::vector<std::string> images;  // paths relative to dir
  std::vector<ImageMeta> meta;
  // World-frame capture poses from the optional x, y, yaw columns (all three or none); empty
  // when captures.csv has none. Only the cross-modal pre-training (depth_align) reads them.
  std::vector<geometry::Pose2> poses;
  std::vector<std::string> scene_names;
  int episodes = 0, positions = 0;
  size_t size() const { return images.size(); }
  std::string ImagePath(size_t i) const { return dir + "/" + images[i]; }
};

struct CollectionOptions {
  std::string episodes_dir;  // holds captures.csv
  std::string split_file;    // optional split.yaml: keep only its `train` scenes
  int max_images = 0;        // 0: all (a deterministic prefix of the scenes otherwise)
  bool check_images = true;  // every listed image must exist
};

// Reads captures.csv strictly: every error names the file and line (missing column, unknown
// difficulty, non-number, an image that does not exist).
Collection ReadCollection(const CollectionOptions& options);
// Keeps the images whose flag is set (ids stay dense).
Collection Subset(const Collection& c, const std::vector<bool>& keep);

// EVALUATION ONLY: each image's row of captures_eval_only.csv beside captures.csv, in the
// order of `c` (room_id -1 outside any room; room_type empty when the file has no such column).
// Empty when that file is absent; an image it does not list is an error naming the file.
struct EvalRoom {
  int room_id = -1;
  std::string room_type;
};
std::vector<EvalRoom> ReadEvalRoomTable(const Collection& c);
// EVALUATION ONLY: the ground-truth room of each image of `c`, as one integer per image
// (rooms of different scenes get different ids; -1 outside any room), from
// captures_eval_only.csv beside captures.csv. Empty when that file is absent.
std::vector<int> ReadEvalRooms(const Collection& c);

}  // namespace floc::pretrain
