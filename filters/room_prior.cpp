#include "filters/room_prior.h"

#include <fmt/format.h>

#include <cmath>

#include "floc/core/config.h"
#include "floc/core/error.h"

namespace floc::filters {

RoomPriorOptions LoadRoomPriorOptions(const ConfigNode& n, RoomPriorOptions d) {
  RoomPriorOptions o;
  // eps = 0 would give zero likelihood to every cell of another type: a wrong classification
  // would then remove the true pose for good, so the floor is kept above 0.
  o.eps = n.GetDouble("eps", d.eps, 1e-6, 1.0);
  o.beta = n.GetDouble("beta", d.beta, 1e-3, 100.0);
  return o;
}

std::vector<uint8_t> PresentRoomTypes(const std::vector<uint8_t>& cell_types, int num_types) {
  std::vector<uint8_t> present(static_cast<size_t>(std::max(num_types, 0)), 0);
  for (const uint8_t t : cell_types)
    if (t > 0 && t < num_types) present[t] = 1;
  return present;
}

std::vector<float> RoomPriorFactors(const std::vector<float>& p,
                                    const std::vector<uint8_t>& present,
                                    const RoomPriorOptions& o) {
  FLOC_CHECK(p.size() == present.size(), "one presence flag per room type");
  if (o.eps >= 1.0) return {};
  double mass = 0;
  for (size_t t = 1; t < p.size(); ++t) {
    if (!std::isfinite(p[t]) || p[t] < 0)
      throw Error(
          fmt::format("room prior: probability of type {} is {} (not a probability)", t, p[t]));
    if (present[t]) mass += p[t];
  }
  if (!(mass > 0)) return {};
  std::vector<float> f(p.size(), 1.0f);
  for (size_t t = 1; t < p.size(); ++t) {
    if (!present[t]) continue;
    const double q = p[t] / mass;
    f[t] = static_cast<float>(std::pow(o.eps + (1.0 - o.eps) * q, o.beta));
  }
  return f;
}

bool ApplyRoomPrior(const std::vector<uint8_t>& cell_types, const std::vector<float>& type_prob,
                    const RoomPriorOptions& o, LikelihoodVolume* v) {
  return ApplyRoomPrior(cell_types,
                        PresentRoomTypes(cell_types, static_cast<int>(type_prob.size())), type_prob,
                        o, v);
}

bool ApplyRoomPrior(const std::vector<uint8_t>& cell_types, const std::vector<uint8_t>& present,
                    const std::vector<float>& type_prob, const RoomPriorOptions& o,
                    LikelihoodVolume* v) {
  const size_t cells = static_cast<size_t>(v->rows) * v->cols;
  FLOC_CHECK(cell_types.size() == cells, "room types on the likelihood's grid");
  FLOC_CHECK(v->prob.size() == cells * v->orientations && v->prob_2d.size() == cells,
             "a computed likelihood volume");
  const int types = static_cast<int>(type_prob.size());
  const std::vector<float> f = RoomPriorFactors(type_prob, present, o);
  if (f.empty()) return false;
  const int O = v->orientations;
  for (size_t c = 0; c < cells; ++c) {
    const uint8_t t = cell_types[c];
    if (t == 0 || t >= types) continue;
    const float k = f[t];
    float* row = v->prob.data() + c * O;
    for (int o_i = 0; o_i < O; ++o_i) row[o_i] *= k;
    v->prob_2d[c] *= k;
  }
  return true;
}

}  // namespace floc::filters
