#pragma once
// What the render tests share: one headless context per process, the test
// volumes, and the comparison with the CPU reference that writes the
// actual, expected and difference PNGs when it fails.

#include "core/CtaPhantom.h"
#include "core/ReferenceRenderer.h"
#include "core/Volume.h"
#include "io/PngImage.h"
#include "render/EglContext.h"
#include "support/ChildProcess.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace volfocus::test {

// Created on first use; a test fails (not skips) when EGL cannot give one.
render::EglContext& glContext();

// Where images go: $VOLFOCUS_TEST_OUTPUT, else render-test-output in the
// build folder of tests/render (wherever the test runs from: the tests'
// images are no files of the source tree).
std::filesystem::path outputDirectory();

void writeImage(const std::string& name, const Image& image);

using volfocus::testing::CommandRun;
using volfocus::testing::runCommand;

// Tolerance against the reference, with the reason for its size.
struct Tolerance {
    double maxRmse = 0.0;  // full scale 1
    double maxAbs = 1.0;   // largest channel difference
    const char* reason = "";
};

// Compares, and on failure writes NAME-actual.png, NAME-expected.png and
// NAME-diff.png (absolute difference, times 4) to outputDirectory().
::testing::AssertionResult matchesReference(const std::string& name, const Image& actual, const RgbaImage& reference,
                                            const Tolerance& tolerance);

// The reference taking the GPU's samples: same step, same refinement.
ReferenceQuality sameSamples(const VolumeRenderParams& params);

// A 1-slice volume: a disc of bone in soft tissue.
Volume makeOneSliceVolume();

// The tiny CTA phantom (64 x 64 x 48), generated once per process.
const CtaPhantom& tinyPhantom();

// The real CT of ../shared/data/dicom/phantom-tilt (gantry tilt, resampled
// by the importer onto a regular grid) through DCMTK, imported once per
// process; a failed import fails the test and aborts.
const Volume& tiltedPhantom();

}  // namespace volfocus::test
