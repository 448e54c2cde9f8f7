#include "io/ImageSet.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "core/ParseNumber.h"
#include "io/JpegImage.h"
#include "io/PngImage.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace volfocus::io {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

constexpr int kMaxImages = kMaxVolumeDimension;

}  // namespace

bool isImageSetFile(const fs::path& path) {
    const std::string ext = lower(path.extension().string());
    return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

fs::path ImageSetTemplate::file(int number) const {
    char digitsText[32];
    std::snprintf(digitsText, sizeof digitsText, "%0*d", digits, number);
    return folder / (base + digitsText + suffix);
}

Result<ImageSetTemplate> findImageSet(const fs::path& oneImage) {
    const std::string stem = oneImage.stem().string();
    if (!isImageSetFile(oneImage)) {
        return Error{format("'{}' is not a PNG or JPEG image (by its suffix).", oneImage.string())};
    }
    // The number is the run of digits that ends the name before its suffix.
    std::size_t start = stem.size();
    while (start > 0 && std::isdigit(static_cast<unsigned char>(stem[start - 1]))) --start;
    if (start == stem.size()) {
        return Error{format("'{}' has no number before its suffix, so it names no image set (e.g. img_000.png).",
                            oneImage.string())};
    }
    const std::string digits = stem.substr(start);
    if (digits.size() > 9) return Error{format("The number in '{}' is too long.", oneImage.string())};
    ImageSetTemplate t;
    t.folder = oneImage.parent_path();
    t.base = stem.substr(0, start);
    t.suffix = oneImage.extension().string();
    // A leading zero marks zero-padded numbers (img_004). Without one the
    // set is padded only if the largest shorter number exists padded
    // (img_099 beside img_123), else the numbers are plain (img_9, img_10).
    const int chosen = *parseWholeNumber<int>(digits);  // nine digits at most: always an int
    t.digits = static_cast<int>(digits.size());
    std::error_code ec;
    if (digits[0] != '0') {
        int below = 1;
        for (std::size_t i = 1; i < digits.size(); ++i) below *= 10;
        if (digits.size() == 1 || !fs::is_regular_file(t.file(below - 1), ec)) t.digits = 0;
    }
    if (!fs::is_regular_file(t.file(chosen), ec)) {
        return Error{format("'{}' does not exist.", oneImage.string())};
    }
    t.first = chosen;
    while (t.first > 0 && chosen - t.first < kMaxImages && fs::is_regular_file(t.file(t.first - 1), ec)) --t.first;
    t.last = chosen;
    while (t.last - t.first + 1 < kMaxImages && fs::is_regular_file(t.file(t.last + 1), ec)) ++t.last;
    return t;
}

Result<ImageSetRead> readImageSet(const fs::path& oneImage, const ImageSetOptions& options) {
    VOLFOCUS_TRY(const ImageSetTemplate set, findImageSet(oneImage));
    const bool jpeg = lower(set.suffix) != ".png";
    const auto read = [&](const fs::path& file) { return jpeg ? readJpegGrey(file) : readPng(file, 1); };

    VOLFOCUS_TRY(auto first, read(set.file(set.first)));
    const int width = first.width;
    const int height = first.height;
    const int count = set.last - set.first + 1;
    const std::size_t bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                              static_cast<std::size_t>(count) * sizeof(int16_t);
    if (width > kMaxVolumeDimension || height > kMaxVolumeDimension) {
        return Error{format("'{}' is {} x {} pixels; a slice may be at most {} pixels wide and high.",
                            set.file(set.first).string(), width, height, kMaxVolumeDimension)};
    }
    if (bytes > options.maxBytes) {
        return Error{format("The image set '{}' ({} images of {} x {}) needs {} MB; the import limit is {} MB.",
                            set.file(set.first).string(), count, width, height, bytes >> 20, options.maxBytes >> 20)};
    }
    std::vector<int16_t> voxels(bytes / sizeof(int16_t));
    const std::size_t slicePixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    for (int n = set.first; n <= set.last; ++n) {
        Result<Image> image = n == set.first ? std::move(first) : read(set.file(n));
        if (!image) return image.error();
        if (image->width != width || image->height != height) {
            return Error{format("'{}' is {} x {} pixels but '{}' is {} x {}; the images of a set must have one size.",
                                set.file(n).string(), image->width, image->height, set.file(set.first).string(), width,
                                height)};
        }
        int16_t* out = voxels.data() + static_cast<std::size_t>(n - set.first) * slicePixels;
        for (std::size_t p = 0; p < slicePixels; ++p) out[p] = image->pixels[p];
    }
    std::vector<std::string> warnings;
    warnings.push_back(format("Imported {} images, '{}' to '{}', as 8-bit grey values (0 to 255), not Hounsfield "
                              "units.",
                              count, set.file(set.first).filename().string(), set.file(set.last).filename().string()));
    if (!options.spacingGiven) warnings.push_back("Images carry no voxel spacing; 1 mm was assumed along each axis.");
    warnings.push_back("Images carry no patient orientation; rows were taken as running to the patient's left, "
                       "columns to posterior and the numbers to superior.");
    VOLFOCUS_TRY(auto volume,
                 Volume::create(makeAxisAlignedGeometry({width, height, count}, options.spacingMm), std::move(voxels)));
    return ImageSetRead{std::move(volume), set, std::move(warnings)};
}

}  // namespace volfocus::io
