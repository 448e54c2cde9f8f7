// Contract violations end the process, naming the function and why.
#include "core/Volume.h"

// Whether the library was built with its contract checks (a debug or
// sanitizer build), before this file turns them on for its own uses.
#if !defined(NDEBUG) || defined(VOLFOCUS_ASSERTS)
constexpr bool kLibraryChecksContracts = true;
#else
constexpr bool kLibraryChecksContracts = false;
#endif
#ifndef VOLFOCUS_ASSERTS
#define VOLFOCUS_ASSERTS
#endif
#include "core/Assert.h"

#include <gtest/gtest.h>

#include <vector>

using namespace volfocus;

namespace {
double slicesPerMillimetre(double sliceMm) {
    VOLFOCUS_ASSERT(sliceMm > 0.0, "a slice spacing is positive");
    return 1.0 / sliceMm;
}
}  // namespace

TEST(AssertTest, AKeptContractReturnsNormally) { EXPECT_DOUBLE_EQ(slicesPerMillimetre(0.5), 2.0); }

TEST(AssertTest, ABrokenContractAbortsNamingTheFunctionTheReasonAndTheCondition) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_DEATH(slicesPerMillimetre(0.0),
                 "slicesPerMillimetre: contract violated: a slice spacing is positive \\(sliceMm > 0.0\\), at "
                 ".*AssertTest.cpp:[0-9]+");
}

TEST(AssertTest, AVoxelOutsideTheVolumeIsAContractViolationInCheckedBuilds) {
    if (!kLibraryChecksContracts) GTEST_SKIP() << "a release build: the library does not check its contracts";
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const VolumeGeometry g = makeAxisAlignedGeometry({4, 4, 4}, glm::dvec3(1.0), glm::dvec3(0.0));
    auto volume = Volume::create(g, std::vector<int16_t>(64, 0));
    ASSERT_TRUE(volume.ok());
    EXPECT_EQ(volume->at(3, 3, 3), 0);
    EXPECT_DEATH((void)volume->at(4, 0, 0), "index: contract violated: the voxel lies outside the volume");
}
