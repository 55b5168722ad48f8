#pragma once
// The positive control of the room-style question: the same captures, encoder, images and
// budget as the room style pre-training, trained with cross-entropy on each capture's TRUE room
// type (a linear head on the embedding). It uses room labels, which the paper's method never
// sees: it is the upper bound of what room-type knowledge in the encoder can give the bench,
// not a method to compare as an equal. The types come from captures_eval_only.csv (the file
// the purity metric reads); captures outside any room are left out of the loss.
#include <memory>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

// The room type of each image of `c` as an index into `types` (-1: none), from
// captures_eval_only.csv beside captures.csv; `types` gets the names sorted. Throws naming the
// file when it is absent or lacks an image.
std::vector<int> ReadEvalRoomTypes(const Collection& c, std::vector<std::string>* types);

std::shared_ptr<const MethodSpec> LoadRoomType(const ConfigNode& section,
                                               const PretrainOptions& common);

}  // namespace floc::pretrain
