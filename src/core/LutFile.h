#pragma once
// The thesis' colour map file (B.3.2):
//   number_of_entries
//   R0 G0 B0 A0
//   ...
// one entry per line, components as integers 0 to 255. The entries span the
// volume's value range evenly, as in the thesis.

#include "core/Result.h"

#include <glm/vec4.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace volfocus {

inline constexpr int kMaxLutEntries = 65536;

// `source` names the text in error messages (normally the file name).
Result<std::vector<glm::vec4>> parseLut(std::string_view text, std::string_view source);
// Components are clamped to [0, 1] and rounded to the nearest 1/255.
std::string formatLut(const std::vector<glm::vec4>& entries);

Result<std::vector<glm::vec4>> readLutFile(const std::filesystem::path& path);
// The colour map's entry at `hu`, linearly interpolated, over the value
// range [huMin, huMax] (huMax > huMin) that the entries span.
glm::dvec4 colourMapAt(const std::vector<glm::vec4>& entries, double huMin, double huMax, double hu);

Result<void> writeLutFile(const std::filesystem::path& path, const std::vector<glm::vec4>& entries);

}  // namespace volfocus
