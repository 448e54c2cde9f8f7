// A case folder's case.json as the case library reads it
// (io/CaseLibrary.h): any bytes give a case summary or a broken case with
// its reason, never a crash. There is no volume.raw, so a case whose
// case.json is valid is listed as broken for that.

#include "FuzzSupport.h"
#include "io/CaseLibrary.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace volfocus;
    using namespace volfocus::io;
    const auto dir = fuzz::scratchDir() / "case";
    static const bool made = std::filesystem::create_directories(dir);
    (void)made;
    fuzz::writeFile(dir / "case.json", fuzz::asText(data, size));
    const CaseSummary summary = summarizeCase(dir);
    if (!summary.broken || summary.problem.empty()) std::abort();
    return 0;
}
