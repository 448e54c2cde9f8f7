#include "core/CropBox.h"

#include "core/Format.h"

namespace volfocus {

Result<void> validateCrop(const CropBox& crop) {
    for (int a = 0; a < 3; ++a) {
        if (!(crop.min[a] >= 0.0 && crop.max[a] <= 1.0 && crop.min[a] < crop.max[a])) {
            return Error{format("The crop box runs from {} to {} along axis {}; it needs 0 <= min < max <= 1.",
                                crop.min[a], crop.max[a], a)};
        }
    }
    return success();
}

}  // namespace volfocus
