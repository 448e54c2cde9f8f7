#pragma once
// The log (stderr, the journal) never carries patient names or IDs in clear
// text, nor library case names, which the radiographer who imports a case
// chooses and which are often a patient's name or number; the screen shows
// them, the log does not. Every line for the log goes through redact().

#include "kiosk/ui/UiMachine.h"

#include <string>
#include <vector>

namespace volfocus::kiosk {

// How the log names a library case: "case #" and 8 hex digits of a hash of
// its folder name, the same in every run.
std::string caseAlias(const std::string& caseId);

class LogRedactor {
public:
    // `builtInIds`: the phantoms, which the log names as they are.
    explicit LogRedactor(std::vector<std::string> builtInIds = {}) : builtIn_(std::move(builtInIds)) {}

    // The library's cases: their ids, patient names (DICOM PN (0010,0010),
    // "FAMILY^GIVEN") and patient IDs (0010,0020) never reach the log. Added
    // to those known before, never forgotten: a case removed from the
    // library may still be open, or named by a later line.
    void addLibrary(const std::vector<ui::CaseTile>& cases);

    // How the log names `caseId`: an alias unless a built-in phantom. A case
    // met outside the library (resume, command line, sessions) is remembered,
    // so that its id is hidden from every later line too.
    std::string nameOf(const std::string& caseId);

    // `line` with every name, ID and case id above replaced (without regard
    // to ASCII case, "doe_john" for "DOE^JOHN").
    std::string redact(std::string line) const;

private:
    std::vector<std::string> builtIn_;
    std::vector<ui::CaseTile> library_;
    std::vector<std::string> seen_;
};

}  // namespace volfocus::kiosk
