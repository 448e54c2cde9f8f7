// The privacy rule of the kiosk's log, without starting the kiosk: patient
// names, patient IDs and case folder names never reach it in clear text
// (LogPrivacyE2ETest checks the same through the real binary).
#include "kiosk/LogRedactor.h"

#include <gtest/gtest.h>

using namespace volfocus::kiosk;
using volfocus::ui::CaseTile;

namespace {
LogRedactor withLibrary() {
    LogRedactor r({"phantom-small", "phantom-full", "phantom-tiny"});
    CaseTile doe;
    doe.id = "doe_john";
    doe.patientName = "DOE^JOHN";
    doe.patientId = "MRN-4711";
    CaseTile ok;
    ok.id = "case-0002";
    ok.patientName = "OKONKWO^ADAEZE";
    ok.patientId = "MRN-4711-93";  // holds the other's ID
    r.addLibrary({doe, ok});
    return r;
}
}  // namespace

TEST(LogRedactorTest, AliasIsStablePerCaseAndDiffersBetweenCases) {
    EXPECT_EQ(caseAlias("doe_john"), caseAlias("doe_john"));
    EXPECT_NE(caseAlias("doe_john"), caseAlias("doe_jane"));
    EXPECT_EQ(caseAlias("doe_john").rfind("case #", 0), 0u);
    EXPECT_EQ(caseAlias("doe_john").size(), 14u);  // "case #" and 8 hex digits
}

TEST(LogRedactorTest, PatientNameIdAndFolderAreReplacedInEverySpelling) {
    const LogRedactor r = withLibrary();
    for (const std::string name : {"DOE^JOHN", "DOE JOHN", "doe.john", "Doe-John"})
        EXPECT_EQ(r.redact("Opened " + name + " at 10:02."), "Opened [patient name] at 10:02.") << name;
    EXPECT_EQ(r.redact("Study of MRN-4711 failed."), "Study of [patient ID] failed.");
    EXPECT_EQ(r.redact("Folder /cases/case-0002/ is broken."),
              "Folder /cases/" + caseAlias("case-0002") + "/ is broken.");
}

TEST(LogRedactorTest, ALongerIdHoldingAShorterOneIsReplacedWhole) {
    const LogRedactor r = withLibrary();
    EXPECT_EQ(r.redact("ID MRN-4711-93."), "ID [patient ID].");
}

TEST(LogRedactorTest, EveryOccurrenceIsReplaced) {
    const LogRedactor r = withLibrary();
    EXPECT_EQ(r.redact("DOE^JOHN, DOE^JOHN, doe^john"), "[patient name], [patient name], [patient name]");
}

TEST(LogRedactorTest, PhantomsAreNamedAsTheyAreAndOtherCasesByAlias) {
    LogRedactor r = withLibrary();
    EXPECT_EQ(r.nameOf("phantom-tiny"), "phantom-tiny");
    EXPECT_EQ(r.redact("Opened phantom-tiny."), "Opened phantom-tiny.");
    // A case met outside the library (a resumed or recorded one since
    // deleted) is hidden from then on, in lines that name it by folder.
    EXPECT_EQ(r.redact("No case nieminen^tuuli."), "No case nieminen^tuuli.");
    EXPECT_EQ(r.nameOf("nieminen^tuuli"), caseAlias("nieminen^tuuli"));
    EXPECT_EQ(r.redact("No case NIEMINEN^TUULI."), "No case " + caseAlias("nieminen^tuuli") + ".");
}

TEST(LogRedactorTest, ShortNamesDoNotHideOrdinaryWords) {
    LogRedactor r;
    CaseTile tiny;
    tiny.id = "ct";
    tiny.patientName = "LI";
    r.addLibrary({tiny});
    EXPECT_EQ(r.redact("CT case listed."), "CT case listed.");
}
