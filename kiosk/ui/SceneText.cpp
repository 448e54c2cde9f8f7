#include "kiosk/ui/SceneText.h"

#include "core/Format.h"
#include "core/ParseNumber.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

namespace volfocus::ui {

namespace {
std::string num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}
std::string vec(glm::dvec3 v) { return num(v.x) + " " + num(v.y) + " " + num(v.z); }

const char* mappingName(MappingKind k) {
    constexpr const char* names[] = {"none", "bifocal", "fisheye", "lens"};
    return names[static_cast<int>(k)];
}
std::string presetNames() {
    std::string out;
    for (const RenderPreset& p : builtInPresets()) out += (out.empty() ? "" : ", ") + p.name;
    return out;
}
const char* attenuationName(AttenuationMode m) {
    constexpr const char* names[] = {"off", "distance", "viewpoint"};
    return names[static_cast<int>(m)];
}
}  // namespace

std::string viewStateText(const Scene& s) {
    const auto& c = s.camera;
    const auto& fx = s.effects;
    std::string out = "volfocus-view 1\n";
    out += "case " + s.caseId + "\n";
    out += volfocus::format("camera {} {} {} {} {} {} {} {} {}\n",
                            c.projection == Projection::Perspective ? "perspective" : "orthographic", vec(c.target),
                            num(c.orientation.w), num(c.orientation.x), num(c.orientation.y), num(c.orientation.z),
                            num(c.viewHeightMm), num(c.fieldOfViewY), num(c.sceneRadiusMm));
    out += "focus " + vec(s.focus.centreMm) + " " + vec(s.focus.halfSizeMm) + "\n";
    out += volfocus::format("mapping {} {} {} {}\n", mappingName(fx.mapping.kind), num(fx.mapping.magnification),
                            num(fx.mapping.distortion), num(fx.mapping.lensTransition));
    out += volfocus::format("attenuation {} {} {} {}\n", attenuationName(fx.attenuation.mode),
                            static_cast<int>(fx.attenuation.function), num(fx.attenuation.viewpointPower),
                            num(fx.attenuation.regionFraction));
    out += volfocus::format("highlight {} {} {} {}\n", fx.highlight.enabled ? 1 : 0,
                            static_cast<int>(fx.highlight.function), fx.highlight.restrictToFocus ? 1 : 0,
                            vec(fx.highlight.colour));
    // Written only while the effects are switched off, so that a view state
    // from before the switch reads and writes back to the same text.
    if (const auto& aside = s.effectsSetAside)
        out += volfocus::format("effects-off {} {} {}\n", mappingName(aside->mapping),
                                attenuationName(aside->attenuation), aside->highlight ? 1 : 0);
    out += "colour " + num(s.transfer.colour.centre) + " " + num(s.transfer.colour.width) + "\n";
    out += "opacity " + num(s.transfer.opacity.centre) + " " + num(s.transfer.opacity.width) + "\n";
    out += std::string("render ") + renderModeName(s) + "\n";
    // Written only when there is one, so that a view state from before
    // presets reads and writes back to the same text.
    if (!s.preset.empty()) out += "preset " + s.preset + "\n";
    out += std::string("outside-body ") + (s.hideOutsideBody ? "hidden" : "shown") + "\n";
    out += "crop " + vec(s.crop.min) + " " + vec(s.crop.max) + "\n";
    out += "slices " + vec(s.sliceCentreLps) + (s.slicesLockedToFocus ? " 1" : " 0");
    for (double h : s.sliceViewHeightMm) out += " " + num(h);
    for (const auto& p : s.slicePanMm) out += " " + num(p.x) + " " + num(p.y);
    out += "\n";
    out += volfocus::format("layout {} {}\n", static_cast<int>(s.layout.active),
                            s.layout.maximised ? static_cast<int>(*s.layout.maximised) : -1);
    // Written only when there are some, so that a view state from before
    // Measure mode reads and writes back to the same text.
    if (!s.measurements.empty()) {
        out += volfocus::format("measurements {}", s.measurements.size());
        for (const Measurement& m : s.measurements) out += " " + vec(m.fromLps) + " " + vec(m.toLps);
        out += "\n";
        // Also written only when needed: a list of distances reads as before.
        const bool widths = std::any_of(s.measurements.begin(), s.measurements.end(),
                                        [](const Measurement& m) { return m.kind != MeasurementKind::Distance; });
        if (widths) {
            out += "measurement-kinds";
            for (const Measurement& m : s.measurements) out += std::string(" ") + toString(m.kind);
            out += "\n";
        }
    }
    if (s.focusPickLps) out += "focus-pick " + vec(*s.focusPickLps) + "\n";
    return out;
}

std::string distanceText(const Scene& scene, const Measurement& m) {
    char mm[32];
    std::snprintf(mm, sizeof mm, "%.1f mm", m.distanceMm());
    const std::string kind = m.kind == MeasurementKind::Distance ? "" : std::string(toString(m.kind)) + " ";
    return kind + mm + (isDistorted(scene) ? ", true mm" : "");
}

bool sameView(const Scene& a, const Scene& b) { return viewStateText(a) == viewStateText(b); }

namespace {

// The whole number v from lo to hi (lo >= 0), else -1: a number read from a
// file may be any double, and one outside int is never cast.
int wholeIn(double v, int lo, int hi) {
    if (!(v >= lo && v <= hi) || v != std::floor(v)) return -1;
    return static_cast<int>(v);
}

// A view state's lines by key, each with its line number for messages.
struct ViewFields {
    std::string_view source;
    std::map<std::string, std::vector<std::string>> values;
    std::map<std::string, int> lineOf;

    bool has(const std::string& key) const { return values.count(key) != 0; }
    std::string word(const std::string& key, std::size_t i) const {
        auto it = values.find(key);
        return it != values.end() && it->second.size() > i ? it->second[i] : std::string();
    }
    int line(const std::string& key) const {
        auto it = lineOf.find(key);
        return it == lineOf.end() ? 0 : it->second;
    }
};

Result<ViewFields> readViewFields(std::string_view text, std::string_view source) {
    ViewFields f{source, {}, {}};
    std::istringstream in{std::string(text)};
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        std::istringstream words(line);
        std::string key;
        if (!(words >> key)) continue;
        if (n == 1) {
            if (line.rfind("volfocus-view 1", 0) != 0)
                return Error{
                    volfocus::format("{} is not a view state: it must start with \"volfocus-view 1\".", source)};
            continue;
        }
        std::vector<std::string> values;
        for (std::string w; words >> w;) values.push_back(w);
        if (f.has(key))
            return Error{
                volfocus::format("{} line {}: \"{}\" appears twice (first on line {}).", source, n, key, f.line(key))};
        f.values[key] = values;
        f.lineOf[key] = n;
    }
    if (n == 0) return Error{volfocus::format("{} is empty; a view state starts with \"volfocus-view 1\".", source)};
    return f;
}

// The numbers of the lines every view state has, each checked finite.
struct ViewNumbers {
    std::vector<double> camera, focus, mapping, attenuation, highlight, colour, opacity, crop, slices, layout;
};

Result<ViewNumbers> readViewNumbers(const ViewFields& f) {
    std::string problem;  // the first one
    const std::string projection = f.word("camera", 0);
    if (projection != "perspective" && projection != "orthographic")
        problem = volfocus::format("{}: the camera projection \"{}\" is neither perspective nor orthographic.",
                                   f.source, projection);
    auto numbers = [&](const std::string& key, std::size_t first, std::size_t count) -> std::vector<double> {
        std::vector<double> out;
        if (!problem.empty()) return out;
        auto it = f.values.find(key);
        if (it == f.values.end()) {
            problem = volfocus::format("{} has no \"{}\" line.", f.source, key);
            return out;
        }
        if (it->second.size() < first + count) {
            problem =
                volfocus::format("{} line {}: \"{}\" needs {} values.", f.source, f.line(key), key, first + count);
            return out;
        }
        for (std::size_t i = first; i < first + count; ++i) {
            const Result<double> v = parseNumber(it->second[i]);
            if (!v) {
                problem = volfocus::format("{} line {}: \"{}\" is not a finite number.", f.source, f.line(key),
                                           it->second[i]);
                return {};
            }
            out.push_back(*v);
        }
        return out;
    };
    ViewNumbers v{numbers("camera", 1, 10),     numbers("focus", 0, 6),     numbers("mapping", 1, 3),
                  numbers("attenuation", 1, 3), numbers("highlight", 0, 6), numbers("colour", 0, 2),
                  numbers("opacity", 0, 2),     numbers("crop", 0, 6),      numbers("slices", 0, 13),
                  numbers("layout", 0, 2)};
    if (!problem.empty()) return Error{problem};
    return v;
}

void applyCameraAndFocus(Scene& s, const ViewFields& f, const ViewNumbers& v) {
    const auto& cam = v.camera;
    s.camera.projection = f.word("camera", 0) == "perspective" ? Projection::Perspective : Projection::Orthographic;
    s.camera.target = {cam[0], cam[1], cam[2]};
    s.camera.orientation = glm::dquat(cam[3], cam[4], cam[5], cam[6]);
    s.camera.viewHeightMm = cam[7];
    s.camera.fieldOfViewY = cam[8];
    s.camera.sceneRadiusMm = cam[9];
    s.focus.centreMm = {v.focus[0], v.focus[1], v.focus[2]};
    s.focus.halfSizeMm = {v.focus[3], v.focus[4], v.focus[5]};
}

// The mapping (5.3.1), attenuation (eq. 5.1-5.4) and highlight (5.3.3).
Result<void> applyEffects(Scene& s, const ViewFields& f, const ViewNumbers& v) {
    const std::string kind = f.word("mapping", 0);
    const char* kinds[] = {"none", "bifocal", "fisheye", "lens"};
    int k = -1;
    for (int i = 0; i < 4; ++i)
        if (kind == kinds[i]) k = i;
    if (k < 0) return Error{volfocus::format("{} line {}: unknown mapping \"{}\".", f.source, f.line("mapping"), kind)};
    s.effects.mapping.kind = static_cast<MappingKind>(k);
    s.effects.mapping.magnification = v.mapping[0];
    s.effects.mapping.distortion = v.mapping[1];
    s.effects.mapping.lensTransition = v.mapping[2];
    const std::string mode = f.word("attenuation", 0);
    const char* modes[] = {"off", "distance", "viewpoint"};
    int a = -1;
    for (int i = 0; i < 3; ++i)
        if (mode == modes[i]) a = i;
    const int fn = wholeIn(v.attenuation[0], 1, 3);
    const int hfn = wholeIn(v.highlight[1], 1, 3);
    if (a < 0 || fn < 0 || hfn < 0)
        return Error{volfocus::format("{}: the attenuation \"{} {}\" or highlight function {} is unknown.", f.source,
                                      mode, f.word("attenuation", 1), v.highlight[1])};
    s.effects.attenuation.mode = static_cast<AttenuationMode>(a);
    s.effects.attenuation.function = static_cast<EffectFunction>(fn);
    s.effects.attenuation.viewpointPower = v.attenuation[1];
    s.effects.attenuation.regionFraction = v.attenuation[2];
    s.effects.highlight.enabled = v.highlight[0] != 0.0;
    s.effects.highlight.function = static_cast<EffectFunction>(hfn);
    s.effects.highlight.restrictToFocus = v.highlight[2] != 0.0;
    s.effects.highlight.colour = {v.highlight[3], v.highlight[4], v.highlight[5]};
    s.effectsSetAside.reset();
    if (f.has("effects-off")) {
        const auto& w = f.values.at("effects-off");
        int am = -1, aa = -1;
        for (int i = 0; i < 4 && w.size() == 3; ++i) {
            if (w[0] == kinds[i]) am = i;
            if (i < 3 && w[1] == modes[i]) aa = i;
        }
        if (am < 0 || aa < 0 || (w[2] != "0" && w[2] != "1"))
            return Error{volfocus::format(
                "{} line {}: \"effects-off\" needs a mapping, an attenuation and 0 or 1 for the highlight.", f.source,
                f.line("effects-off"))};
        s.effectsSetAside =
            EffectsSetAside{static_cast<MappingKind>(am), static_cast<AttenuationMode>(aa), w[2] == "1"};
    }
    return success();
}

// The windows, the rendering, the preset and the table.
Result<void> applyLook(Scene& s, const ViewFields& f, const ViewNumbers& v) {
    s.transfer.colour = {v.colour[0], v.colour[1]};
    s.transfer.opacity = {v.opacity[0], v.opacity[1]};
    // "composite" is the unshaded rendering: every view state written
    // before shading existed says it, and showed it.
    const std::string render = f.word("render", 0);
    if (render != "shaded" && render != "composite" && render != "mip") {
        return Error{volfocus::format("{} line {}: unknown rendering \"{}\"; it is shaded, composite or mip.", f.source,
                                      f.line("render"), render)};
    }
    s.compositeMode = render == "mip" ? CompositeMode::Mip : CompositeMode::Composite;
    s.shaded = render == "shaded";
    // Absent in every view state written before presets: those showed no preset.
    s.preset.clear();
    if (f.has("preset")) {
        const std::string name = f.word("preset", 0);
        if (f.values.at("preset").size() != 1 || !findPreset(name))
            return Error{volfocus::format("{} line {}: unknown preset \"{}\"; the built-in presets are {}.", f.source,
                                          f.line("preset"), name, presetNames())};
        s.preset = name;
    }
    // Absent before the body mask: hidden, the default.
    s.hideOutsideBody = true;
    if (f.has("outside-body")) {
        const std::string body = f.word("outside-body", 0);
        if (body != "hidden" && body != "shown")
            return Error{volfocus::format("{} line {}: outside-body is \"{}\"; it is hidden or shown.", f.source,
                                          f.line("outside-body"), body)};
        s.hideOutsideBody = body == "hidden";
    }
    return success();
}

// The crop box, the slice views and the pane layout.
Result<void> applyPanes(Scene& s, const ViewFields& f, const ViewNumbers& v) {
    s.crop.min = {v.crop[0], v.crop[1], v.crop[2]};
    s.crop.max = {v.crop[3], v.crop[4], v.crop[5]};
    s.sliceCentreLps = {v.slices[0], v.slices[1], v.slices[2]};
    s.slicesLockedToFocus = v.slices[3] != 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
        s.sliceViewHeightMm[i] = v.slices[4 + i];
        s.slicePanMm[i] = {v.slices[7 + 2 * i], v.slices[8 + 2 * i]};
    }
    const int active = wholeIn(v.layout[0], 0, kPaneCount - 1);
    const int maximised = v.layout[1] == -1.0 ? -1 : wholeIn(v.layout[1], 0, kPaneCount - 1);
    if (active < 0 || (maximised < 0 && v.layout[1] != -1.0))
        return Error{
            volfocus::format("{} line {}: pane numbers are 0 to 3 (and -1 for none).", f.source, f.line("layout"))};
    s.layout.active = static_cast<Pane>(active);
    s.layout.maximised = maximised < 0 ? std::nullopt : std::optional<Pane>(static_cast<Pane>(maximised));
    return success();
}

// Dome/neck mode's widths among the measurements; absent before it: all
// distances.
Result<void> applyMeasurementKinds(Scene& s, const ViewFields& f) {
    if (!f.has("measurement-kinds")) return success();
    const std::vector<std::string>& words = f.values.at("measurement-kinds");
    if (words.size() != s.measurements.size())
        return Error{volfocus::format("{} line {}: \"measurement-kinds\" names {} kinds for {} measurements.", f.source,
                                      f.line("measurement-kinds"), words.size(), s.measurements.size())};
    for (std::size_t i = 0; i < words.size(); ++i) {
        int kind = 0;
        while (kind < kMeasurementKindCount && words[i] != toString(static_cast<MeasurementKind>(kind))) ++kind;
        if (kind == kMeasurementKindCount)
            return Error{
                volfocus::format("{} line {}: \"{}\" is no measurement kind; it is distance, dome, neck or height.",
                                 f.source, f.line("measurement-kinds"), words[i])};
        s.measurements[i].kind = static_cast<MeasurementKind>(kind);
    }
    return success();
}

// Measure mode's distances; absent before it (and with none): none.
Result<void> applyMeasurements(Scene& s, const ViewFields& f) {
    s.measurements.clear();
    if (!f.has("measurements")) return success();
    const std::vector<std::string>& words = f.values.at("measurements");
    std::vector<double> v;
    for (const std::string& w : words) {
        const Result<double> number = parseNumber(w);
        if (!number)
            return Error{
                volfocus::format("{} line {}: \"{}\" is not a finite number.", f.source, f.line("measurements"), w)};
        v.push_back(*number);
    }
    // The count the numbers make, compared with the one written: a written
    // count is never cast, since it may be any double.
    const std::size_t count = v.empty() ? 0 : (v.size() - 1) / 6;
    if (v.empty() || v[0] != static_cast<double>(count) || v.size() != 1 + 6 * count)
        return Error{volfocus::format("{} line {}: \"measurements\" holds a count and then six numbers per "
                                      "measurement (from and to, LPS mm); it has {} numbers.",
                                      f.source, f.line("measurements"), v.size())};
    for (std::size_t i = 0; i < count; ++i) {
        const double* p = &v[1 + 6 * i];
        s.measurements.push_back({{p[0], p[1], p[2]}, {p[3], p[4], p[5]}});
    }
    return applyMeasurementKinds(s, f);
}

// "Focus here"'s mark; absent before it.
Result<void> applyFocusPick(Scene& s, const ViewFields& f) {
    s.focusPickLps.reset();
    if (!f.has("focus-pick")) return success();
    const std::vector<std::string>& words = f.values.at("focus-pick");
    glm::dvec3 p(0.0);
    for (std::size_t i = 0; i < 3; ++i) {
        const Result<double> number = i < words.size() ? parseNumber(words[i]) : Result<double>(Error{""});
        if (!number || words.size() != 3)
            return Error{volfocus::format("{} line {}: \"focus-pick\" holds three finite numbers (LPS mm).", f.source,
                                          f.line("focus-pick"))};
        p[static_cast<int>(i)] = *number;
    }
    s.focusPickLps = p;
    return success();
}

// The framework's own checks, and ours, on the scene as read.
Result<void> checkScene(Scene& s, std::string_view source) {
    if (auto r = validateMappingParams(s.effects.mapping); !r)
        return Error{volfocus::format("{}: {}", source, r.error().message)};
    if (auto r = validateAttenuationParams(s.effects.attenuation); !r)
        return Error{volfocus::format("{}: {}", source, r.error().message)};
    if (auto r = validateTransferFunction(s.transfer); !r)
        return Error{volfocus::format("{}: {}", source, r.error().message)};
    if (auto r = normalizeFocus(s.focus, s.geometry); !r)
        return Error{volfocus::format("{}: {}", source, r.error().message)};
    for (int i = 0; i < 3; ++i) {
        if (!(s.crop.min[i] >= 0.0 && s.crop.min[i] < s.crop.max[i] && s.crop.max[i] <= 1.0))
            return Error{volfocus::format("{}: the crop box {} to {} on axis {} is not inside 0 to 1.", source,
                                          s.crop.min[i], s.crop.max[i], i)};
    }
    if (!(s.camera.viewHeightMm > 0.0) || !(s.camera.sceneRadiusMm > 0.0) ||
        !(s.camera.fieldOfViewY > 0.0 && s.camera.fieldOfViewY < 3.0))
        return Error{volfocus::format(
            "{}: the camera's view height {} mm, scene radius {} mm or field of view {} is not positive.", source,
            s.camera.viewHeightMm, s.camera.sceneRadiusMm, s.camera.fieldOfViewY)};
    if (glm::length(s.camera.orientation) < 1e-6)
        return Error{volfocus::format("{}: the camera orientation is a zero quaternion.", source)};
    // Normalised only when it is not already, so that a stored view applies
    // and writes back to exactly the same text.
    if (std::abs(glm::length(s.camera.orientation) - 1.0) > 1e-12)
        s.camera.orientation = glm::normalize(s.camera.orientation);
    return success();
}

}  // namespace

Result<void> applyViewState(Scene& scene, std::string_view text, std::string_view source) {
    VOLFOCUS_TRY(auto fields, readViewFields(text, source));
    if (fields.word("case", 0) != scene.caseId)
        return Error{volfocus::format("{} is the view of case \"{}\", not of \"{}\".", source, fields.word("case", 0),
                                      scene.caseId)};
    VOLFOCUS_TRY(auto numbers, readViewNumbers(fields));
    Scene s = scene;
    applyCameraAndFocus(s, fields, numbers);
    VOLFOCUS_TRY(applyEffects(s, fields, numbers));
    VOLFOCUS_TRY(applyLook(s, fields, numbers));
    VOLFOCUS_TRY(applyPanes(s, fields, numbers));
    VOLFOCUS_TRY(applyMeasurements(s, fields));
    VOLFOCUS_TRY(applyFocusPick(s, fields));
    VOLFOCUS_TRY(checkScene(s, source));
    scene = s;
    return success();
}

}  // namespace volfocus::ui
