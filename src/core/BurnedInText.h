#pragma once
// Text burned into a picture's pixels, for the words a DICOM secondary
// capture must carry in the image itself (Burned In Annotation (0028,0301)
// YES): "DISTORTED - NOT TO SCALE" where a mapping is on (issue 27). A 5 x 7
// bitmap font of capitals, digits and a little punctuation, white on a
// black outline so that it reads over any rendering.

#include "core/Image.h"
#include "core/Result.h"

#include <string_view>

namespace volfocus {

inline constexpr const char* kDistortedNotToScale = "DISTORTED - NOT TO SCALE";

// Draws `text` with its top left corner at (x, y), each font pixel `scale`
// pixels square; what falls off the picture is clipped. Refused for a
// character the font lacks (it holds A-Z, 0-9, space and - . : / ( )) or a
// picture that is not RGB or RGBA.
Result<void> burnInText(Image& picture, std::string_view text, int x, int y, int scale);

// The width and height burnInText covers, outline included.
int burnedInTextWidth(std::string_view text, int scale);
int burnedInTextHeight(int scale);

}  // namespace volfocus
