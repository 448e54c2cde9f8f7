// volfocus-cases: what is in the case library, and whether it is intact.
//
//   volfocus-cases [--cases DIR] [--verify] [--json]
//
// The library is --cases, else $VOLFOCUS_CASES, else /var/lib/volfocus/cases.
// --verify reads every volume and checks its checksum. Exit codes: 0 all
// cases intact, 1 some case is broken, 64 wrong command line, 66 the library
// cannot be read.

#include "core/CommandLine.h"
#include "core/Format.h"
#include "io/CaseLibrary.h"
#include "io/Json.h"

#include <exception>
#include <iostream>
#include <optional>
#include <string>

namespace {

using namespace volfocus;
using namespace volfocus::io;

constexpr const char* kUsage = "usage: volfocus-cases [--cases DIR] [--verify] [--json]\n";

Json summaryJson(const CaseSummary& c) {
    Json j;
    j["id"] = c.id;
    j["dir"] = c.dir.string();
    j["broken"] = c.broken;
    if (c.broken) {
        j["problem"] = c.problem;
        return j;
    }
    j["patient"]["name"] = c.info.patientName;
    j["patient"]["id"] = c.info.patientId;
    j["study"]["date"] = c.info.studyDate;
    j["series"]["description"] = c.info.seriesDescription;
    j["series"]["modality"] = c.info.modality;
    j["dimensions"] =
        Json::numbers({static_cast<double>(c.geometry.dimensions.x), static_cast<double>(c.geometry.dimensions.y),
                       static_cast<double>(c.geometry.dimensions.z)});
    j["spacing_mm"] = Json::numbers({c.geometry.spacingMm.x, c.geometry.spacingMm.y, c.geometry.spacingMm.z});
    j["resampled"] = c.info.resampled;
    j["thumbnail"] = c.thumbnail.string();
    Json::Array warnings;
    for (const std::string& w : c.info.warnings) warnings.emplace_back(w);
    j["warnings"] = std::move(warnings);
    return j;
}

int run(int argc, char** argv) {
    std::optional<std::filesystem::path> library;
    bool verify = false;
    bool json = false;
    bool help = false;
    CommandLine line(argc, argv);
    while (line.next()) {
        if (line.is("--cases")) library = line.value();
        else if (line.is("--verify")) verify = true;
        else if (line.is("--json")) json = true;
        else if (line.isHelp()) help = true;
        else line.unknown();
    }
    if (!line.ok()) return usageError("volfocus-cases", line.error().message, kUsage);
    if (help) {
        std::cout << kUsage;
        return 0;
    }
    const auto path = caseLibraryPath(library);
    auto cases = listCases(path, verify);
    if (!cases) {
        std::cerr << "volfocus-cases: " << cases.error().message << "\n";
        return 66;
    }
    bool anyBroken = false;
    Json::Array all;
    for (const CaseSummary& c : *cases) {
        anyBroken = anyBroken || c.broken;
        if (json) {
            all.push_back(summaryJson(c));
        } else if (c.broken) {
            std::cout << c.id << "\tBROKEN\t" << c.problem << "\n";
        } else {
            const glm::ivec3 n = c.geometry.dimensions;
            std::cout << format("{}\t{}\t{}\t{}\t{}\t{} x {} x {}{}\n", c.id, c.info.patientName, c.info.patientId,
                                c.info.studyDate, c.info.seriesDescription, n.x, n.y, n.z,
                                c.info.resampled ? "\tresampled" : "");
        }
    }
    if (json) {
        Json doc;
        doc["library"] = path.string();
        doc["cases"] = std::move(all);
        std::cout << doc.dump();
    } else if (cases->empty()) {
        std::cerr << "volfocus-cases: the library '" << path.string() << "' holds no cases.\n";
    }
    return anyBroken ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "volfocus-cases: internal error: " << e.what() << "\n";
        return 70;
    }
}
