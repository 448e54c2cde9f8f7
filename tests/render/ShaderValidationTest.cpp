// Every shader variant the renderers compile goes through glslangValidator,
// which checks GLSL ES 3.00 strictly where Mesa's compiler forgives.
#include "render/ShaderProgram.h"
#include "render/ShaderSources.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace volfocus::render {
namespace {

struct Validation {
    int exitCode = -1;
    std::string output;
};

std::filesystem::path writeShader(const std::string& text, const std::string& stage, const std::string& label) {
    const auto dir = std::filesystem::temp_directory_path() / "volfocus-glslang";
    std::filesystem::create_directories(dir);
    const auto path = dir / (label + "." + stage);
    std::ofstream(path) << text;
    return path;
}

// One glslangValidator process checks every file it is given (its start
// costs far more than checking a shader), and fails when any file fails.
Validation validate(const std::vector<std::filesystem::path>& files, const std::string& stage) {
    std::string command = std::string(VOLFOCUS_GLSLANG) + " -S " + stage;
    for (const auto& f : files) command += " '" + f.string() + "'";
    command += " 2>&1";
    Validation v;
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) return v;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, pipe) != nullptr) v.output += buffer;
    const int status = pclose(pipe);
    v.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return v;
}

Validation validate(const std::string& text, const std::string& stage, const std::string& label) {
    return validate({writeShader(text, stage, label)}, stage);
}

// A define's value is in the label where it is not 1: the fetch kinds
// (VF_COUNT_FETCHES VF_FETCH_...) are variants of one name.
std::string variantLabel(const std::string& file, const std::vector<std::string>& defines) {
    std::string label = file;
    for (const auto& d : defines) {
        const auto space = d.find(' ');
        label += "-" + d.substr(0, space);
        if (space != std::string::npos && d.substr(space + 1) != "1") label += "-" + d.substr(space + 1);
    }
    return label;
}

TEST(ShaderValidationTest, EveryVariantIsValidGlslEs300) {
    const auto variants = allShaderVariants();
    ASSERT_GE(variants.size(), 20u);
    std::map<std::string, std::vector<std::filesystem::path>> filesByStage;
    std::set<std::string> fragmentLabels;
    for (const ShaderVariant& variant : variants) {
        // One file per variant: two of one name would validate one of them twice.
        EXPECT_TRUE(fragmentLabels.insert(variantLabel(variant.fragment, variant.defines)).second)
            << variantLabel(variant.fragment, variant.defines) << " is listed twice";
        for (const auto& [file, stage] :
             {std::pair{variant.vertex, std::string("vert")}, std::pair{variant.fragment, std::string("frag")}}) {
            auto text = shaderWithDefines(file, variant.defines);
            ASSERT_TRUE(text.ok()) << text.error().message;
            EXPECT_EQ(text->rfind("#version 300 es\n", 0), 0u) << file << " must be GLSL ES 3.00";
            filesByStage[stage].push_back(writeShader(*text, stage, variantLabel(file, variant.defines)));
        }
    }
    for (const auto& [stage, files] : filesByStage) {
        if (validate(files, stage).exitCode == 0) continue;
        // Name each variant that fails, with what the validator says of it.
        for (const auto& file : files) {
            const Validation v = validate({file}, stage);
            EXPECT_EQ(v.exitCode, 0) << file.filename().string() << ":\n" << v.output;
        }
    }
}

TEST(ShaderValidationTest, ValidatorRejectsWhatLlvmpipeWouldForgive) {
    // A desktop-GLSL builtin and an implicit int-to-float conversion: both
    // compile on some drivers, neither is GLSL ES 3.00.
    const std::string broken = "#version 300 es\nprecision highp float;\nuniform sampler3D v;\nout vec4 c;\n"
                               "void main() { float x = 1; c = texture3D(v, vec3(x)); }\n";
    const Validation v = validate(broken, "frag", "broken");
    EXPECT_NE(v.exitCode, 0) << v.output;
}

TEST(ShaderValidationTest, EveryFileInShadersIsEmbeddedVerbatim) {
    std::set<std::string> onDisk;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::path(VOLFOCUS_SOURCE_DIR) / "shaders")) {
        if (entry.path().extension() != ".glsl") continue;
        const std::string name = entry.path().filename().string();
        onDisk.insert(name);
        std::ifstream in(entry.path());
        std::stringstream text;
        text << in.rdbuf();
        auto embedded = findShader(name);
        ASSERT_TRUE(embedded.ok()) << embedded.error().message;
        EXPECT_EQ(std::string(*embedded), text.str()) << name << " is embedded out of date";
    }
    EXPECT_EQ(onDisk.size(), embeddedShaders().size());
}

TEST(ShaderValidationTest, DefinesFollowTheVersionLineAndKeepLineNumbers) {
    auto text = shaderWithDefines("raycast.frag.glsl", {"VF_MIP 1"});
    ASSERT_TRUE(text.ok());
    EXPECT_EQ(text->rfind("#version 300 es\n#define VF_MIP 1\n#line 2\n", 0), 0u);
    EXPECT_FALSE(shaderWithDefines("missing.frag.glsl", {}).ok());
}

TEST(ShaderValidationTest, AnIncludeBecomesTheFileAndKeepsLineNumbers) {
    const std::string_view raw = findShader("slice.frag.glsl").value();
    const std::string include = "#include \"volume-sampling.glsl\"\n";
    const auto at = raw.find(include);
    ASSERT_NE(at, std::string_view::npos);
    const auto includeLine = 1 + std::count(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    auto text = shaderWithDefines("slice.frag.glsl", {});
    ASSERT_TRUE(text.ok()) << text.error().message;
    const std::string expanded = "#line 1 1\n" + std::string(findShader("volume-sampling.glsl").value()) + "#line " +
                                 std::to_string(includeLine + 1) + " 0\n";
    EXPECT_NE(text->find(expanded), std::string::npos);
    EXPECT_EQ(text->find("\n#include"), std::string::npos);
}

}  // namespace
}  // namespace volfocus::render
