// The README's layer table ("Layers") as a test: the folder a file is in
// says what it may include, and dependencies point down only. Every
// `#include "..."` of src/, input/ and kiosk/ is read and checked against
// kLayers; a violation names the file, the line and the rule it breaks.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Layer {
    std::string_view name;
    std::string_view folder;               // from the source root; its files are this layer's
    std::string_view includePrefix;        // how others include its headers ("" for programs nobody includes)
    std::vector<std::string_view> mayUse;  // its own name included
};

// README.md, "Layers", top down. Programs (cli/) sit above their library
// and may use what it uses and the library itself.
const std::vector<Layer> kLayers{
    {"app", "kiosk/app", "kiosk/app/", {"app", "kiosk", "ui", "input", "render", "io", "core"}},  // SDL and GL too
    {"kiosk", "kiosk", "kiosk/", {"kiosk", "ui", "input", "io", "core"}},  // the app's services, no SDL, no GL
    {"ui", "kiosk/ui", "kiosk/ui/", {"ui", "input", "core"}},              // the state machine: InputEvent, no devices
    {"input-cli", "input/cli", "", {"input", "core"}},
    {"input", "input", "input/", {"input", "core"}},
    {"render-cli", "src/render/cli", "", {"render", "io", "core"}},
    {"render", "src/render", "render/", {"render", "core"}},
    {"inbox-cli", "src/inbox/cli", "", {"inbox", "io", "core"}},
    {"inbox", "src/inbox", "inbox/", {"inbox", "io", "core"}},  // the DICOM node: dcmnet, the spool
    {"outbox-cli", "src/outbox/cli", "", {"outbox", "io", "core"}},
    {"outbox", "src/outbox", "outbox/", {"outbox", "io", "core"}},  // the sender: dcmnet, the outbox
    {"io-cli", "src/io/cli", "", {"io", "core"}},
    {"io", "src/io", "io/", {"io", "core"}},
    {"core", "src/core", "core/", {"core"}},
};

// Libraries outside the project that a layer must not reach for: core is
// "pure C++20 + GLM", kiosk/ui has "no SDL", kiosk/'s services neither SDL
// nor GL (they are tested without a window).
struct ForeignRule {
    std::string_view layer;
    std::vector<std::string_view> forbidden;  // prefixes of <...> includes
};
const std::vector<ForeignRule> kForeign{
    {"core", {"SDL", "GLES", "EGL", "GL/", "dcmtk", "png.h", "jpeglib", "libevdev", "gtest"}},
    {"ui", {"SDL", "GLES", "EGL", "GL/", "dcmtk", "png.h", "jpeglib", "libevdev"}},
    {"kiosk", {"SDL", "GLES", "EGL", "GL/"}},
};

// Headers of a layer below that a layer still may not include. The CPU
// oracle is for the tests and volfocus-render's --reference: the GPU
// renderer and the kiosk share its ray model through core/RayModel.h, so
// that a change to the oracle cannot change what the kiosk draws.
struct HeaderRule {
    std::string_view layer;
    std::string_view header;
    std::string_view why;
};
constexpr std::string_view kOracleRule =
    "the CPU oracle is the tests' and --reference's; the ray model is core/RayModel.h";
const std::vector<HeaderRule> kHeaderRules{
    {"render", "core/ReferenceRenderer.h", kOracleRule},
    {"ui", "core/ReferenceRenderer.h", kOracleRule},
    {"kiosk", "core/ReferenceRenderer.h", kOracleRule},
    {"app", "core/ReferenceRenderer.h", kOracleRule},
};

// Known violations, each to be removed by the work named beside it. An
// entry that no longer matches an include fails too, so that the list only
// shrinks.
struct Allowed {
    std::string_view file;
    std::string_view include;
    std::string_view removedBy;
};
// Empty: every include keeps to the table.
const std::vector<Allowed> kAllowed{};

// The deepest layer folder holding `file` (relative to the root), or null.
const Layer* layerOfFile(const std::string& file) {
    const Layer* best = nullptr;
    for (const Layer& l : kLayers)
        if (file.rfind(std::string(l.folder) + "/", 0) == 0 && (!best || l.folder.size() > best->folder.size()))
            best = &l;
    return best;
}

// The layer whose headers `include` names, by the longest prefix, or null.
const Layer* layerOfInclude(const std::string& include) {
    const Layer* best = nullptr;
    for (const Layer& l : kLayers)
        if (!l.includePrefix.empty() && include.rfind(std::string(l.includePrefix), 0) == 0 &&
            (!best || l.includePrefix.size() > best->includePrefix.size()))
            best = &l;
    return best;
}

struct Violation {
    std::string file;
    int line;
    std::string include;
    std::string rule;
};

std::string toString(const Violation& v) {
    const std::string spelled = v.include.front() == '<' ? v.include : "\"" + v.include + "\"";
    return v.file + ":" + std::to_string(v.line) + ": #include " + spelled + ": " + v.rule;
}

// Every violation under `root` (the folders src, input, kiosk), and which
// allow-list entries were used.
std::vector<Violation> checkTree(const fs::path& root, std::vector<bool>& allowedUsed) {
    static const std::regex quoted(R"(^\s*#\s*include\s*"([^"]+)\")");
    static const std::regex angled(R"(^\s*#\s*include\s*<([^>]+)>)");
    allowedUsed.assign(kAllowed.size(), false);
    std::vector<Violation> found;
    for (const char* top : {"src", "input", "kiosk"}) {
        if (!fs::exists(root / top)) continue;
        for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
            const std::string ext = entry.path().extension().string();
            if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
            const std::string file = fs::relative(entry.path(), root).generic_string();
            const Layer* from = layerOfFile(file);
            std::ifstream in(entry.path());
            int number = 0;
            for (std::string text; std::getline(in, text);) {
                ++number;
                std::smatch m;
                if (from && std::regex_search(text, m, angled)) {
                    for (const ForeignRule& f : kForeign)
                        if (f.layer == from->name)
                            for (std::string_view prefix : f.forbidden)
                                if (m[1].str().rfind(std::string(prefix), 0) == 0)
                                    found.push_back({file, number, "<" + m[1].str() + ">",
                                                     std::string(from->name) + " may not use <" + std::string(prefix) +
                                                         "...> (README, \"Layers\")"});
                    continue;
                }
                if (!std::regex_search(text, m, quoted)) continue;
                const std::string include = m[1].str();
                if (!from) {
                    found.push_back({file, number, include, "the file is in no layer folder of the README's table"});
                    continue;
                }
                const Layer* to = layerOfInclude(include);
                std::string rule;
                if (!to)
                    rule = "includes are spelled from the source root with their layer's folder (core/, io/, "
                           "render/, input/, kiosk/ui/, kiosk/app/, kiosk/)";
                else if (std::find(from->mayUse.begin(), from->mayUse.end(), to->name) == from->mayUse.end())
                    rule = std::string(from->name) + " may not include " + std::string(to->name) +
                           " (README, \"Layers\": dependencies point down only)";
                for (const HeaderRule& h : kHeaderRules)
                    if (rule.empty() && h.layer == from->name && h.header == include)
                        rule = std::string(from->name) + " may not include it: " + std::string(h.why);
                if (rule.empty()) continue;
                bool allowed = false;
                for (std::size_t i = 0; i < kAllowed.size(); ++i)
                    if (kAllowed[i].file == file && kAllowed[i].include == include) allowed = allowedUsed[i] = true;
                if (!allowed) found.push_back({file, number, include, rule});
            }
        }
    }
    return found;
}

fs::path write(const fs::path& root, const std::string& file, const std::string& text) {
    fs::create_directories((root / file).parent_path());
    std::ofstream(root / file) << text;
    return root / file;
}

// checkTree's findings under a test's own tree, as the README's rule words them, sorted.
std::vector<std::string> violationsIn(const fs::path& root) {
    std::vector<bool> used;
    std::vector<std::string> found;
    for (const Violation& v : checkTree(root, used)) found.push_back(toString(v));
    std::sort(found.begin(), found.end());
    return found;
}

}  // namespace

TEST(LayerIncludeTest, EveryIncludeOfTheSourceTreeKeepsTheReadmesLayerTable) {
    std::vector<bool> used;
    const std::vector<Violation> found = checkTree(VOLFOCUS_SOURCE_DIR, used);
    for (const Violation& v : found) ADD_FAILURE() << toString(v);
    for (std::size_t i = 0; i < kAllowed.size(); ++i)
        EXPECT_TRUE(used[i]) << "the allow-list entry " << kAllowed[i].file << " -> " << kAllowed[i].include
                             << " matches no include any more (" << kAllowed[i].removedBy
                             << " is done?): delete it from kAllowed";
}

TEST(LayerIncludeTest, ANewIncludeFromRenderToIoFailsNamingFileLineAndRule) {
    const fs::path root = fs::path(testing::TempDir()) / "LayerIncludeTest-tree";
    fs::remove_all(root);
    write(root, "src/core/Volume.h", "#pragma once\n#include <vector>\n");
    write(root, "src/io/PngImage.h", "#pragma once\n#include \"core/Volume.h\"\n");
    write(root, "src/render/GpuVolume.h", "#pragma once\n#include \"core/Volume.h\"\n\n#include \"io/PngImage.h\"\n");
    write(root, "src/render/cli/RenderMain.cpp",
          "#include \"io/PngImage.h\"\n#include \"render/GpuVolume.h\"\n#include \"core/ReferenceRenderer.h\"\n");
    write(root, "src/render/VolumeRenderer.cpp",
          "#include \"core/RayModel.h\"\n#include \"core/ReferenceRenderer.h\"\n");
    write(root, "src/core/Camera.h", "#include \"render/GpuVolume.h\"\n#include <SDL.h>\n");
    write(root, "kiosk/ui/Scene.h", "#include \"kiosk/app/Kiosk.h\"\n#include \"input/InputEvent.h\"\n");
    write(root, "kiosk/app/Kiosk.h",
          "#include \"kiosk/ui/Scene.h\"\n#include \"render/GpuVolume.h\"\n#include \"Local.h\"\n");
    const std::vector<std::string> expected{
        "kiosk/app/Kiosk.h:3: #include \"Local.h\": includes are spelled from the source root with their layer's "
        "folder (core/, io/, render/, input/, kiosk/ui/, kiosk/app/, kiosk/)",
        "kiosk/ui/Scene.h:1: #include \"kiosk/app/Kiosk.h\": ui may not include app (README, \"Layers\": "
        "dependencies point down only)",
        "src/core/Camera.h:1: #include \"render/GpuVolume.h\": core may not include render (README, \"Layers\": "
        "dependencies point down only)",
        "src/core/Camera.h:2: #include <SDL.h>: core may not use <SDL...> (README, \"Layers\")",
        "src/render/GpuVolume.h:4: #include \"io/PngImage.h\": render may not include io (README, \"Layers\": "
        "dependencies point down only)",
        "src/render/VolumeRenderer.cpp:2: #include \"core/ReferenceRenderer.h\": render may not include it: the CPU "
        "oracle is the tests' and --reference's; the ray model is core/RayModel.h",
    };
    EXPECT_EQ(violationsIn(root), expected);
    fs::remove_all(root);
}

TEST(LayerIncludeTest, AKioskServiceThatUsesSdlOrGlFailsNamingFileLineAndRule) {
    const fs::path root = fs::path(testing::TempDir()) / "LayerIncludeTest-services";
    fs::remove_all(root);
    write(root, "kiosk/StatusFile.h", "#pragma once\n#include <string>\n");
    write(root, "kiosk/StatusFile.cpp", "#include \"kiosk/StatusFile.h\"\n\n#include <SDL.h>\n#include <string>\n");
    write(root, "kiosk/FrameTiming.cpp",
          "#include \"render/GlObjects.h\"\n#include <GLES3/gl3.h>\n#include \"kiosk/app/Kiosk.h\"\n");
    // The app above the services may use them, the renderer, SDL and GL.
    write(root, "kiosk/app/Kiosk.h",
          "#pragma once\n#include \"kiosk/StatusFile.h\"\n#include \"render/GpuVolume.h\"\n\n#include <SDL.h>\n"
          "#include <GLES3/gl3.h>\n");
    const std::vector<std::string> expected{
        "kiosk/FrameTiming.cpp:1: #include \"render/GlObjects.h\": kiosk may not include render (README, \"Layers\": "
        "dependencies point down only)",
        "kiosk/FrameTiming.cpp:2: #include <GLES3/gl3.h>: kiosk may not use <GLES...> (README, \"Layers\")",
        "kiosk/FrameTiming.cpp:3: #include \"kiosk/app/Kiosk.h\": kiosk may not include app (README, \"Layers\": "
        "dependencies point down only)",
        "kiosk/StatusFile.cpp:3: #include <SDL.h>: kiosk may not use <SDL...> (README, \"Layers\")",
    };
    EXPECT_EQ(violationsIn(root), expected);
    fs::remove_all(root);
}
