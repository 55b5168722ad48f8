#include "floc/synth/style.h"

#include <algorithm>
#include <map>

namespace floc::synth {
namespace {

struct MaterialChoice {
  MaterialKind kind;
  Rgb base, alt;
  float scale_m;
};

struct TypeCatalogue {
  std::vector<MaterialChoice> walls, floors;
  Rgb tint;
  std::vector<FurnitureSpec> furniture;
};

const std::map<std::string, TypeCatalogue>& Catalogue() {
  using K = MaterialKind;
  static const std::map<std::string, TypeCatalogue> c = {
      {"bedroom",
       {{{K::kPaint, {0.70f, 0.78f, 0.90f}, {0.6f, 0.6f, 0.6f}, 0.3f},
         {K::kStripes, {0.88f, 0.76f, 0.80f}, {0.80f, 0.62f, 0.70f}, 0.12f},
         {K::kPaint, {0.90f, 0.82f, 0.86f}, {0.6f, 0.6f, 0.6f}, 0.3f}},
        {{K::kCarpet, {0.55f, 0.45f, 0.60f}, {0.45f, 0.35f, 0.5f}, 0.05f},
         {K::kPlanks, {0.62f, 0.44f, 0.28f}, {0.52f, 0.36f, 0.22f}, 0.18f}},
        {1.0f, 0.95f, 0.88f},
        {{"bed", 1.6, 2.0, 0.55, 0, {0.85f, 0.85f, 0.95f}, 1, 1},
         {"wardrobe", 1.2, 0.6, 2.0, 0, {0.55f, 0.38f, 0.25f}, 1, 1},
         {"nightstand", 0.45, 0.4, 0.5, 0, {0.50f, 0.35f, 0.22f}, 0, 2}}}},
      {"bathroom",
       {{{K::kTiles, {0.92f, 0.95f, 0.97f}, {0.70f, 0.75f, 0.78f}, 0.15f},
         {K::kTiles, {0.55f, 0.80f, 0.82f}, {0.85f, 0.90f, 0.90f}, 0.12f}},
        {{K::kTiles, {0.80f, 0.82f, 0.85f}, {0.5f, 0.5f, 0.55f}, 0.25f},
         {K::kChecker, {0.15f, 0.15f, 0.18f}, {0.9f, 0.9f, 0.9f}, 0.2f}},
        {0.92f, 0.98f, 1.05f},
        {{"bathtub", 1.7, 0.75, 0.55, 0, {0.97f, 0.97f, 0.97f}, 0, 1},
         {"sink", 0.6, 0.45, 0.85, 0, {0.95f, 0.95f, 0.95f}, 1, 2},
         {"toilet", 0.4, 0.65, 0.75, 0, {0.98f, 0.98f, 0.98f}, 1, 1},
         {"mirror_cabinet", 0.6, 0.15, 0.7, 1.3, {0.75f, 0.85f, 0.9f}, 0, 1}}}},
      {"kitchen",
       {{{K::kTiles, {0.95f, 0.92f, 0.80f}, {0.75f, 0.72f, 0.60f}, 0.1f},
         {K::kPaint, {0.96f, 0.88f, 0.55f}, {0.6f, 0.6f, 0.6f}, 0.3f}},
        {{K::kChecker, {0.85f, 0.30f, 0.25f}, {0.92f, 0.90f, 0.85f}, 0.3f},
         {K::kTiles, {0.70f, 0.62f, 0.50f}, {0.45f, 0.40f, 0.32f}, 0.35f}},
        {1.05f, 1.0f, 0.9f},
        {{"counter", 2.4, 0.6, 0.9, 0, {0.35f, 0.45f, 0.35f}, 1, 2},
         {"fridge", 0.7, 0.7, 1.8, 0, {0.90f, 0.92f, 0.95f}, 1, 1},
         {"wall_cabinet", 1.6, 0.35, 0.7, 1.5, {0.35f, 0.45f, 0.35f}, 0, 1},
         {"table", 1.2, 0.8, 0.75, 0, {0.60f, 0.45f, 0.30f}, 0, 1}}}},
      {"living_room",
       {{{K::kPanels, {0.85f, 0.78f, 0.65f}, {0.50f, 0.35f, 0.22f}, 0.5f},
         {K::kPaint, {0.92f, 0.72f, 0.55f}, {0.6f, 0.6f, 0.6f}, 0.3f},
         {K::kStripes, {0.70f, 0.80f, 0.65f}, {0.60f, 0.72f, 0.55f}, 0.25f}},
        {{K::kPlanks, {0.70f, 0.50f, 0.30f}, {0.58f, 0.40f, 0.24f}, 0.2f},
         {K::kCarpet, {0.70f, 0.30f, 0.25f}, {0.6f, 0.25f, 0.2f}, 0.05f}},
        {1.05f, 0.95f, 0.85f},
        {{"sofa", 2.0, 0.9, 0.85, 0, {0.30f, 0.35f, 0.60f}, 1, 2},
         {"tv_stand", 1.5, 0.45, 0.5, 0, {0.15f, 0.15f, 0.15f}, 1, 1},
         {"shelf", 1.0, 0.35, 1.8, 0, {0.55f, 0.40f, 0.28f}, 0, 2},
         {"armchair", 0.8, 0.8, 0.8, 0, {0.65f, 0.30f, 0.30f}, 0, 1}}}},
      {"office",
       {{{K::kPaint, {0.88f, 0.88f, 0.86f}, {0.6f, 0.6f, 0.6f}, 0.3f},
         {K::kPanels, {0.80f, 0.82f, 0.85f}, {0.55f, 0.58f, 0.62f}, 0.6f}},
        {{K::kCarpet, {0.30f, 0.36f, 0.45f}, {0.25f, 0.3f, 0.38f}, 0.04f},
         {K::kTiles, {0.55f, 0.55f, 0.58f}, {0.45f, 0.45f, 0.48f}, 0.5f}},
        {0.95f, 1.0f, 1.08f},
        {{"desk", 1.4, 0.7, 0.75, 0, {0.75f, 0.70f, 0.62f}, 1, 3},
         {"shelf", 1.0, 0.4, 1.9, 0, {0.45f, 0.45f, 0.48f}, 1, 2},
         {"cabinet", 0.5, 0.6, 1.1, 0, {0.50f, 0.52f, 0.55f}, 0, 2}}}},
      {"corridor",
       {{{K::kPanels, {0.90f, 0.88f, 0.84f}, {0.40f, 0.30f, 0.22f}, 0.4f},
         {K::kPaint, {0.82f, 0.84f, 0.78f}, {0.6f, 0.6f, 0.6f}, 0.3f}},
        {{K::kTiles, {0.62f, 0.60f, 0.56f}, {0.40f, 0.38f, 0.35f}, 0.4f},
         {K::kPlanks, {0.55f, 0.42f, 0.30f}, {0.48f, 0.36f, 0.25f}, 0.15f}},
        {1.0f, 1.0f, 0.95f},
        {{"cabinet", 0.8, 0.35, 0.9, 0, {0.40f, 0.32f, 0.25f}, 0, 2}}}},
      {"meeting_room",
       {{{K::kPaint, {0.72f, 0.80f, 0.76f}, {0.6f, 0.6f, 0.6f}, 0.3f},
         {K::kStripes, {0.78f, 0.78f, 0.85f}, {0.66f, 0.66f, 0.76f}, 0.3f}},
        {{K::kCarpet, {0.25f, 0.42f, 0.30f}, {0.2f, 0.35f, 0.25f}, 0.04f}},
        {0.98f, 1.02f, 1.02f},
        {{"conference_table", 2.6, 1.2, 0.75, 0, {0.45f, 0.30f, 0.20f}, 1, 1},
         {"whiteboard", 1.8, 0.08, 1.0, 0.9, {0.97f, 0.97f, 0.97f}, 1, 1},
         {"cabinet", 0.8, 0.45, 1.0, 0, {0.35f, 0.35f, 0.38f}, 0, 1}}}},
      {"storage",
       {{{K::kPaint, {0.62f, 0.62f, 0.60f}, {0.6f, 0.6f, 0.6f}, 0.3f}},
        {{K::kTiles, {0.45f, 0.45f, 0.45f}, {0.35f, 0.35f, 0.35f}, 0.6f}},
        {0.9f, 0.9f, 0.85f},
        {{"rack", 1.2, 0.5, 2.0, 0, {0.60f, 0.45f, 0.20f}, 2, 4},
         {"crate", 0.6, 0.6, 0.6, 0, {0.55f, 0.42f, 0.25f}, 0, 3}}}},
  };
  return c;
}

Rgb Jitter(const Rgb& c, float amount, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-amount, amount);
  const float shared = u(rng);  // brightness
  Rgb out;
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(c[i] + shared + 0.5f * u(rng), 0.02f, 1.f);
  return out;
}

}  // namespace

const char* MaterialName(MaterialKind k) {
  switch (k) {
    case MaterialKind::kPaint:
      return "paint";
    case MaterialKind::kTiles:
      return "tiles";
    case MaterialKind::kStripes:
      return "stripes";
    case MaterialKind::kPanels:
      return "panels";
    case MaterialKind::kPlanks:
      return "planks";
    case MaterialKind::kCarpet:
      return "carpet";
    case MaterialKind::kChecker:
      return "checker";
  }
  return "?";
}

RoomStyle SampleRoomStyle(const std::string& type, std::mt19937_64& rng) {
  const TypeCatalogue& t = Catalogue().at(type);
  auto pick = [&](const std::vector<MaterialChoice>& v) {
    const MaterialChoice& m = v[std::uniform_int_distribution<size_t>(0, v.size() - 1)(rng)];
    std::uniform_real_distribution<float> scale(0.8f, 1.25f);
    Material out;
    out.kind = m.kind;
    out.base = Jitter(m.base, 0.08f, rng);
    out.alt = Jitter(m.alt, 0.08f, rng);
    out.scale_m = m.scale_m * scale(rng);
    out.noise = 0.03f;
    return out;
  };
  RoomStyle s;
  s.wall = pick(t.walls);
  s.floor = pick(t.floors);
  s.ceiling = Jitter({0.93f, 0.93f, 0.91f}, 0.04f, rng);
  s.tint = t.tint;
  std::uniform_real_distribution<float> ut(-0.04f, 0.04f);
  for (float& c : s.tint) c += ut(rng);
  return s;
}

const std::vector<FurnitureSpec>& FurnitureFor(const std::string& type) {
  return Catalogue().at(type).furniture;
}

std::vector<std::string> FurnitureKinds() {
  std::vector<std::string> kinds;
  for (const auto& [type, c] : Catalogue())
    for (const FurnitureSpec& f : c.furniture) kinds.push_back(f.kind);
  std::sort(kinds.begin(), kinds.end());
  kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
  return kinds;
}

}  // namespace floc::synth
