#pragma once
// A numbered set of PNG or JPEG images as a volume, the way the thesis'
// users had them (7.2.1): the user names one image, e.g. img_004.png, and
// the set is every file with the same base name, the same suffix and a
// number, found by going backwards from it to the first and forwards to the
// last of an unbroken run. Images are read as 8-bit grey; the slice order
// is the number order, and the spacing comes from the user.

#include "core/Result.h"
#include "core/Volume.h"

#include <filesystem>
#include <string>
#include <vector>

namespace volfocus::io {

struct ImageSetTemplate {
    std::filesystem::path folder;
    std::string base;    // up to the number, e.g. "img_"
    std::string suffix;  // from the dot, e.g. ".png"
    int digits = 0;      // zero-padded width; 0 when the numbers are not padded
    int first = 0;
    int last = 0;
    std::filesystem::path file(int number) const;
};

// The template and the run of numbers around `oneImage`.
Result<ImageSetTemplate> findImageSet(const std::filesystem::path& oneImage);

struct ImageSetOptions {
    glm::dvec3 spacingMm{1.0};
    bool spacingGiven = false;
    std::size_t maxBytes = std::size_t{4} << 30;
};

struct ImageSetRead {
    Volume volume;
    ImageSetTemplate set;
    std::vector<std::string> warnings;
};

Result<ImageSetRead> readImageSet(const std::filesystem::path& oneImage, const ImageSetOptions& options = {});

// True for the suffixes an image set may have (.png, .jpg, .jpeg, any case).
bool isImageSetFile(const std::filesystem::path& path);

}  // namespace volfocus::io
