#pragma once
// The room prior: room-type evidence of a frame as a per-cell factor on the ray likelihood.
//
// Floorplans whose rooms carry a type give every DESDF cell x a type id t(x) (0: unlabelled).
// For a frame with room-type probabilities p(t | I) (from an image classifier, or one-hot at
// the true type as an upper bound), every cell's likelihood over all orientations is multiplied
// by
//     f(x) = (eps + (1 - eps) * q(t(x)))^beta,   f = 1 on unlabelled cells,
// where q is p renormalized over the types present on this floor (a type the floor does not
// have says nothing about where on the floor the camera is). Hence eps = 1 is the identity, and
// a floor whose labelled cells all share one type gets q = 1 there, i.e. f = 1 everywhere: the
// result without the prior, exactly. When the floor's types have no probability mass at all the
// frame carries no evidence and the volume is left as it is.
//
// The histogram filter and MCL read the multiplied volume, so single-frame localization and
// tracking use the same factor. Torch-free.
#include <cstdint>
#include <vector>

#include "filters/likelihood.h"

namespace floc {
class ConfigNode;
}

namespace floc::filters {

struct RoomPriorOptions {
  double eps = 0.1;   // floor of the factor: (0, 1]; 1 turns the prior off
  double beta = 1.0;  // exponent (sharpness); > 0
};
// eps and beta (range-checked); the caller's map decides whether the prior is on.
RoomPriorOptions LoadRoomPriorOptions(const ConfigNode& node, RoomPriorOptions defaults);

// The factor of each type id 0..type_prob.size()-1 (entry 0, unlabelled: 1) on a floor whose
// cells hold the ids marked in `present` (same size as type_prob). Empty when the frame carries
// no evidence (eps = 1, or no probability on the floor's types).
std::vector<float> RoomPriorFactors(const std::vector<float>& type_prob,
                                    const std::vector<uint8_t>& present,
                                    const RoomPriorOptions& options);

// Which ids 1..num_types-1 occur in `cell_types` ([rows * cols]), as a mask of num_types.
std::vector<uint8_t> PresentRoomTypes(const std::vector<uint8_t>& cell_types, int num_types);

// Multiplies `volume` (prob and prob_2d; argmax_o is unchanged by a per-cell factor) by the
// prior of a frame. cell_types: [rows * cols] type ids on the volume's grid; ids at or above
// type_prob.size() count as unlabelled. Returns false (volume untouched) when the frame carries
// no evidence.
bool ApplyRoomPrior(const std::vector<uint8_t>& cell_types, const std::vector<float>& type_prob,
                    const RoomPriorOptions& options, LikelihoodVolume* volume);
// The same with the floor's types given (PresentRoomTypes(cell_types, type_prob.size()), made
// once per floor instead of once per frame).
bool ApplyRoomPrior(const std::vector<uint8_t>& cell_types, const std::vector<uint8_t>& present,
                    const std::vector<float>& type_prob, const RoomPriorOptions& options,
                    LikelihoodVolume* volume);

}  // namespace floc::filters
