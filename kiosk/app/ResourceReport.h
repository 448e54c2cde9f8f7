#pragma once
// --resource-report: what a leak would grow, as one log line (the soak test
// reads them from the journal).

#include <cstddef>
#include <string>

namespace volfocus::kiosk {

// The live GL objects per kind, the UI painter's `cachedTexts`, open file
// descriptors, resident memory and the heap, after `frame` frames.
std::string resourceReport(long frame, std::size_t cachedTexts);

}  // namespace volfocus::kiosk
