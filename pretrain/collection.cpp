#include "pretrain/collection.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/dataset.h"
#include "floc/data/text_io.h"

namespace floc::pretrain {
using data::CsvRows;
using data::ReadCsv;

Difficulty ParseDifficulty(const std::string& s, const std::string& where) {
  if (s == "easy") return Difficulty::kEasy;
  if (s == "medium") return Difficulty::kMedium;
  if (s == "hard") return Difficulty::kHard;
  throw Error(fmt::format("{}: unknown difficulty '{}' (easy, medium or hard)", where, s));
}

Collection ReadCollection(const CollectionOptions& o) {
  const std::string path = o.episodes_dir + "/captures.csv";
  const CsvRows csv = ReadCsv(path);
  const int c_img = data::CsvColumn(csv, "image", path),
            c_scene = data::CsvColumn(csv, "scene", path),
            c_ep = data::CsvColumn(csv, "episode", path),
            c_diff = data::CsvColumn(csv, "difficulty", path),
            c_pos = data::CsvColumn(csv, "position_id", path);
  const int c_x = data::OptionalCsvColumn(csv, "x"), c_y = data::OptionalCsvColumn(csv, "y"),
            c_yaw = data::OptionalCsvColumn(csv, "yaw");
  const int pose_columns = (c_x >= 0) + (c_y >= 0) + (c_yaw >= 0);
  if (pose_columns != 0 && pose_columns != 3)
    throw Error(fmt::format("{}: header has some of x, y, yaw but not all three", path));
  std::set<std::string> allowed;
  if (!o.split_file.empty()) {
    const data::Split split = data::LoadSplit(o.split_file);
    allowed.insert(split.train.begin(), split.train.end());
  }
  Collection c;
  c.dir = o.episodes_dir;
  std::map<std::string, int> scene_id;
  std::map<std::pair<int, int>, int> episode_id, position_id;
  std::map<int, Difficulty> episode_difficulty;
  int skipped = 0;
  for (const auto& [no, f] : csv.rows) {
    const std::string where = fmt::format("{}:{}", path, no);
    const std::string& scene = f[c_scene];
    if (scene.empty()) throw Error(where + ": empty scene");
    if (!allowed.empty() && !allowed.count(scene)) {
      ++skipped;  // not a training scene: never used for pre-training
      continue;
    }
    const Difficulty d = ParseDifficulty(f[c_diff], where);
    const int ep = data::ParseIntField(f[c_ep], where + " (episode)"),
              pos = data::ParseIntField(f[c_pos], where + " (position_id)");
    if (o.check_images && !FileExists(o.episodes_dir + "/" + f[c_img])) {
      throw Error(
          fmt::format("{}: image {} does not exist (in {})", where, f[c_img], o.episodes_dir));
    }
    const int s = scene_id.emplace(scene, static_cast<int>(scene_id.size())).first->second;
    if (s == static_cast<int>(c.scene_names.size())) c.scene_names.push_back(scene);
    ImageMeta m;
    m.scene = s;
    m.episode = episode_id.emplace(std::make_pair(s, ep), static_cast<int>(episode_id.size()))
                    .first->second;
    m.position = position_id.emplace(std::make_pair(s, pos), static_cast<int>(position_id.size()))
                     .first->second;
    m.difficulty = d;
    const auto [it, fresh] = episode_difficulty.emplace(m.episode, d);
    if (!fresh && it->second != d)
      throw Error(fmt::format("{}: episode {} of {} changes difficulty", where, ep, scene));
    if (o.max_images > 0 && static_cast<int>(c.size()) >= o.max_images) break;
    c.images.push_back(f[c_img]);
    c.meta.push_back(m);
    if (pose_columns == 3) {
      c.poses.push_back({data::ParseFiniteField(f[c_x], where + " (x)"),
                         data::ParseFiniteField(f[c_y], where + " (y)"),
                         data::ParseFiniteField(f[c_yaw], where + " (yaw)")});
    }
  }
  if (c.images.empty())
    throw Error(fmt::format("{}: no images{}", path, skipped ? " of training scenes" : ""));
  if (skipped)
    spdlog::info("pretrain: {} captures of non-training scenes skipped ({})", skipped,
                 o.split_file);
  c.episodes = static_cast<int>(episode_id.size());
  c.positions = static_cast<int>(position_id.size());
  return c;
}

Collection Subset(const Collection& c, const std::vector<bool>& keep) {
  Collection out;
  out.dir = c.dir;
  out.scene_names = c.scene_names;
  std::map<int, int> ep, pos;
  for (size_t i = 0; i < c.size(); ++i) {
    if (!keep[i]) continue;
    ImageMeta m = c.meta[i];
    m.episode = ep.emplace(m.episode, static_cast<int>(ep.size())).first->second;
    m.position = pos.emplace(m.position, static_cast<int>(pos.size())).first->second;
    out.images.push_back(c.images[i]);
    out.meta.push_back(m);
    if (!c.poses.empty()) out.poses.push_back(c.poses[i]);
  }
  out.episodes = static_cast<int>(ep.size());
  out.positions = static_cast<int>(pos.size());
  return out;
}

std::vector<EvalRoom> ReadEvalRoomTable(const Collection& c) {
  const std::string path = c.dir + "/captures_eval_only.csv";
  if (!FileExists(path)) return {};
  const CsvRows csv = ReadCsv(path);
  const int c_img = data::CsvColumn(csv, "image", path),
            c_room = data::CsvColumn(csv, "room_id", path),
            c_type = data::OptionalCsvColumn(csv, "room_type");
  std::map<std::string, EvalRoom> room_of;
  for (const auto& [no, f] : csv.rows) {
    room_of[f[c_img]] = {data::ParseIntField(f[c_room], fmt::format("{}:{}", path, no)),
                         c_type >= 0 ? f[c_type] : std::string()};
  }
  std::vector<EvalRoom> rooms(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    const auto it = room_of.find(c.images[i]);
    if (it == room_of.end())
      throw Error(fmt::format("{}: no room for image {}", path, c.images[i]));
    rooms[i] = it->second;
  }
  return rooms;
}

std::vector<int> ReadEvalRooms(const Collection& c) {
  const std::vector<EvalRoom> table = ReadEvalRoomTable(c);
  if (table.empty()) return {};
  std::map<std::pair<int, int>, int> dense;
  std::vector<int> rooms(c.size(), -1);
  for (size_t i = 0; i < c.size(); ++i) {
    if (table[i].room_id < 0) continue;
    rooms[i] = dense
                   .emplace(std::make_pair(c.meta[i].scene, table[i].room_id),
                            static_cast<int>(dense.size()))
                   .first->second;
  }
  return rooms;
}

}  // namespace floc::pretrain
