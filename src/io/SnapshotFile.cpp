#include "io/SnapshotFile.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "core/ParseNumber.h"
#include "core/TextWords.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace volfocus::io {

namespace {

constexpr std::size_t kMaxSnapshotBytes = 1 << 20;
constexpr double kMaxMagnification = 1000.0;  // validateMappingParams' bound

class Reader {
public:
    Reader(std::string_view source, SnapshotRead& out) : source_(source), out_(out) {}

    void warn(const std::string& what) { out_.warnings.push_back(format("{} line {}: {}", source_, line, what)); }

    // `count` numbers, or nothing (with a warning).
    bool numbers(std::string_view key, std::string_view value, std::size_t count, double* v) {
        const auto w = splitWords(value);
        bool ok = w.size() == count;
        for (std::size_t i = 0; ok && i < count; ++i) {
            const Result<double> number = parseNumber(w[i]);
            ok = number.ok();
            if (ok) v[i] = *number;
        }
        if (!ok)
            warn(format("'{}' needs {} number{}, not '{}'; it was ignored.", key, count, count > 1 ? "s" : "", value));
        return ok;
    }

    double clamp(std::string_view key, double v, double lo, double hi) {
        if (v < lo || v > hi) {
            const double c = std::clamp(v, lo, hi);
            warn(format("{} = {} is outside {} to {}; it was clamped to {}.", key, v, lo, hi, c));
            return c;
        }
        return v;
    }

    // A whole-number choice in [lo, hi].
    bool choice(std::string_view key, std::string_view value, int lo, int hi, int& out) {
        double v = 0;
        if (!numbers(key, value, 1, &v)) return false;
        out = static_cast<int>(std::lround(clamp(key, v, lo, hi)));
        if (out != v && v >= lo && v <= hi) warn(format("{} = {} is not a whole number; {} was used.", key, v, out));
        return true;
    }

    int line = 0;

private:
    std::string_view source_;
    SnapshotRead& out_;
};

EffectFunction functionFor(int level) { return static_cast<EffectFunction>(std::clamp(level, 1, 3)); }

WindowRamp rampBetween(double lo, double hi) { return {0.5 * (lo + hi), std::max(1.0, hi - lo)}; }

std::string number(double v) { return format("{}", v); }

// A line's key and value: "key = value", or "key value" (B.3.3 writes
// "colourmap file" without '='; "colourmap = file" is read too, so a file
// name may itself contain '=').
std::pair<std::string_view, std::string_view> splitKeyValue(std::string_view line) {
    constexpr std::string_view kColourMap = "colourmap";
    if (line.starts_with(kColourMap) && line.size() > kColourMap.size() &&
        (line[kColourMap.size()] == ' ' || line[kColourMap.size()] == '\t')) {
        std::string_view value = trim(line.substr(kColourMap.size()));
        if (value.starts_with('=')) value = trim(value.substr(1));
        return {kColourMap, value};
    }
    if (const auto eq = line.find('='); eq != std::string_view::npos)
        return {trim(line.substr(0, eq)), trim(line.substr(eq + 1))};
    const auto space = line.find_first_of(" \t");
    return {line.substr(0, space), space == std::string_view::npos ? std::string_view() : trim(line.substr(space))};
}

// The thesis' effect levels as a snapshot stores them (B.3.3): they become
// the framework's parameters once every line is read (applyEffectLevels).
struct EffectLevels {
    int highlighting = 0;    // 0 off, 1..3 the function
    int attenuation = 0;     // 0 off, 1..3 the function
    int attendist = 0;       // 0..9: the focus' share of the distance, in tenths
    double viewatten = 0.0;  // 0: distance attenuation, else the viewpoint power
};

// What the views show, and of which files: false for a key of another kind.
bool readDisplayKey(std::string_view key, std::string_view value, Reader& r, Snapshot& s) {
    double v[3] = {};
    int c = 0;
    if (key == "volume") {
        s.volumeFile = value;
    } else if (key == "colourmap") {
        s.colourMapFile = value;
    } else if (key == "multi") {
        if (r.choice(key, value, 0, 4, c)) s.layout = static_cast<ViewLayout>(c);
    } else if (key == "focus") {
        if (r.choice(key, value, 0, 1, c)) s.effectsEnabled = c == 1;
    } else if (key == "rendering") {
        if (r.choice(key, value, 0, 1, c)) s.rendering = static_cast<RenderMode>(c);
    } else if (key == "axis") {
        if (r.choice(key, value, 0, 1, c)) s.showAxes = c == 1;
    } else if (key == "planes") {
        if (r.numbers(key, value, 3, v))
            for (int i = 0; i < 3; ++i)
                s.planes[i] = static_cast<int>(std::lround(r.clamp(key, v[i], 0.0, kMaxVolumeDimension - 1)));
    } else if (key == "background") {
        if (r.numbers(key, value, 3, v)) {
            // The thesis does not say 0..1 or 0..255; values above 1
            // are taken as bytes.
            const bool bytes = v[0] > 1.0 || v[1] > 1.0 || v[2] > 1.0;
            for (int i = 0; i < 3; ++i) s.background[i] = r.clamp(key, bytes ? v[i] / 255.0 : v[i], 0.0, 1.0);
        }
    } else if (key == "thickness") {
        if (r.numbers(key, value, 1, v)) s.sliceThicknessMm = r.clamp(key, v[0], 0.01, 1000.0);
    } else if (key == "orthocolour") {
        if (r.choice(key, value, 0, 1, c)) s.colourInSliceViews = c == 1;
    } else {
        return false;
    }
    return true;
}

// The roi in voxels, each axis' limits in order.
void readRoi(std::string_view key, std::string_view value, Reader& r, Snapshot& s) {
    double v[6] = {};
    if (!r.numbers(key, value, 6, v)) return;
    for (int i = 0; i < 6; ++i)
        s.roi[static_cast<std::size_t>(i)] =
            static_cast<int>(std::lround(r.clamp(key, v[i], 0.0, kMaxVolumeDimension - 1)));
    for (int a = 0; a < 3; ++a) {
        auto& lo = s.roi[static_cast<std::size_t>(2 * a)];
        auto& hi = s.roi[static_cast<std::size_t>(2 * a + 1)];
        if (lo > hi) {
            r.warn(format("roi runs from {} down to {} along {}; the limits were swapped.", lo, hi, "xyz"[a]));
            std::swap(lo, hi);
        }
    }
}

// The colour and opacity ramps from their limits, each in order.
void readRamps(std::string_view key, std::string_view value, Reader& r, Snapshot& s) {
    double v[4] = {};
    if (!r.numbers(key, value, 4, v)) return;
    for (int ramp = 0; ramp < 2; ++ramp) {
        double& lo = v[2 * ramp];
        double& hi = v[2 * ramp + 1];
        if (hi < lo) {
            r.warn(format("the {} ramp runs from {} down to {}; the limits were swapped.",
                          ramp == 0 ? "colour" : "opacity", lo, hi));
            std::swap(lo, hi);
        }
    }
    s.transfer.colour = rampBetween(v[0], v[1]);
    s.transfer.opacity = rampBetween(v[2], v[3]);
}

// The focus+context effects and the transfer function: false for a key of
// another kind.
bool readEffectKey(std::string_view key, std::string_view value, Reader& r, Snapshot& s, EffectLevels& levels) {
    double v[1] = {};
    int c = 0;
    if (key == "distmode") {
        if (r.choice(key, value, 0, 2, c)) {
            static constexpr MappingKind kinds[] = {MappingKind::Bifocal, MappingKind::Fisheye,
                                                    MappingKind::VolumeLens};
            s.effects.mapping.kind = kinds[c];
        }
    } else if (key == "roi") {
        readRoi(key, value, r, s);
    } else if (key == "mag") {
        if (r.numbers(key, value, 1, v)) s.effects.mapping.magnification = r.clamp(key, v[0], 1.0, kMaxMagnification);
    } else if (key == "highlighting") {
        r.choice(key, value, 0, 3, levels.highlighting);
    } else if (key == "attenuation") {
        r.choice(key, value, 0, 3, levels.attenuation);
    } else if (key == "attendist") {
        r.choice(key, value, 0, 9, levels.attendist);
    } else if (key == "viewatten") {
        if (r.numbers(key, value, 1, v)) levels.viewatten = v[0] == 0.0 ? 0.0 : r.clamp(key, v[0], 1.0, 64.0);
    } else if (key == "ramps") {
        readRamps(key, value, r, s);
    } else {
        return false;
    }
    return true;
}

void applyEffectLevels(const EffectLevels& levels, Snapshot& s) {
    s.effects.highlight.enabled = levels.highlighting > 0;
    if (levels.highlighting > 0) s.effects.highlight.function = functionFor(levels.highlighting);
    if (levels.attenuation == 0) {
        s.effects.attenuation.mode = AttenuationMode::Off;
    } else {
        s.effects.attenuation.function = functionFor(levels.attenuation);
        s.effects.attenuation.mode = levels.viewatten > 0.0 ? AttenuationMode::Viewpoint : AttenuationMode::Distance;
    }
    if (levels.viewatten > 0.0) s.effects.attenuation.viewpointPower = levels.viewatten;
    s.effects.attenuation.regionFraction = levels.attendist / 10.0;  // 0 = 0 %, ..., 9 = 90 %
    // The fisheye's magnification at its focus is d + 1 (5.3.1.2).
    s.effects.mapping.distortion = std::max(0.0, s.effects.mapping.magnification - 1.0);
}

}  // namespace

Result<SnapshotRead> parseSnapshot(std::string_view text, std::string_view source) {
    SnapshotRead out;
    Snapshot& s = out.snapshot;
    Reader r(source, out);
    std::size_t pos = 0;
    bool sawHeader = false;
    EffectLevels levels;
    while (pos <= text.size()) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        const std::string_view line = trim(text.substr(pos, end - pos));
        pos = end + 1;
        ++r.line;
        if (line.empty()) continue;
        if (!sawHeader) {
            if (line != "SNAPSHOT") {
                return Error{format("{} is not a VolFocus snapshot: its first line must be 'SNAPSHOT'.", source)};
            }
            sawHeader = true;
            continue;
        }
        const auto [key, value] = splitKeyValue(line);
        if (!readDisplayKey(key, value, r, s) && !readEffectKey(key, value, r, s, levels))
            r.warn(format("the key '{}' is not part of a snapshot; it was ignored.", key));
    }
    if (!sawHeader) return Error{format("{} is empty: a snapshot starts with the line 'SNAPSHOT'.", source)};
    applyEffectLevels(levels, s);
    return out;
}

std::string formatSnapshot(const Snapshot& s) {
    const auto rampLimits = [](const WindowRamp& r) {
        return format("{} {}", number(r.centre - 0.5 * r.width), number(r.centre + 0.5 * r.width));
    };
    int distmode = 0;
    switch (s.effects.mapping.kind) {
    case MappingKind::Fisheye: distmode = 1; break;
    case MappingKind::VolumeLens: distmode = 2; break;
    default: distmode = 0; break;
    }
    const double mag = s.effects.mapping.kind == MappingKind::Fisheye ? s.effects.mapping.distortion + 1.0
                                                                      : s.effects.mapping.magnification;
    const AttenuationParams& a = s.effects.attenuation;
    const int attenuation = a.mode == AttenuationMode::Off ? 0 : static_cast<int>(a.function);
    const int highlighting = s.effects.highlight.enabled ? static_cast<int>(s.effects.highlight.function) : 0;
    std::ostringstream out;
    out << "SNAPSHOT\n";
    out << "volume = " << s.volumeFile << "\n";
    out << "multi = " << static_cast<int>(s.layout) << "\n";
    out << "focus = " << (s.effectsEnabled ? 1 : 0) << "\n";
    out << "rendering = " << static_cast<int>(s.rendering) << "\n";
    out << "distmode = " << distmode << "\n";
    out << format("roi = {} {} {} {} {} {}\n", s.roi[0], s.roi[1], s.roi[2], s.roi[3], s.roi[4], s.roi[5]);
    out << "mag = " << number(mag) << "\n";
    out << "axis = " << (s.showAxes ? 1 : 0) << "\n";
    out << format("planes = {} {} {}\n", s.planes.x, s.planes.y, s.planes.z);
    out << format("background = {} {} {}\n", number(s.background.x), number(s.background.y), number(s.background.z));
    out << "thickness = " << number(s.sliceThicknessMm) << "\n";
    out << "orthocolour = " << (s.colourInSliceViews ? 1 : 0) << "\n";
    out << "highlighting = " << highlighting << "\n";
    out << "attenuation = " << attenuation << "\n";
    out << "attendist = " << std::clamp(static_cast<int>(std::lround(a.regionFraction * 10.0)), 0, 9) << "\n";
    out << "viewatten = " << (a.mode == AttenuationMode::Viewpoint ? number(a.viewpointPower) : std::string("0"))
        << "\n";
    out << "ramps = " << rampLimits(s.transfer.colour) << " " << rampLimits(s.transfer.opacity) << "\n";
    // A name that starts with '=' gets the '=' form, or reading it back
    // would take that '=' for the separator.
    out << "colourmap " << (s.colourMapFile.starts_with('=') ? "= " : "") << s.colourMapFile << "\n";
    return out.str();
}

Result<SnapshotRead> readSnapshotFile(const std::filesystem::path& path) {
    VOLFOCUS_TRY(auto text, readFile(path, kMaxSnapshotBytes));
    return parseSnapshot(text, path.string());
}

Result<void> writeSnapshotFile(const std::filesystem::path& path, const Snapshot& snapshot) {
    return writeFileAtomically(path, formatSnapshot(snapshot));
}

FocusRegion focusFromRoi(const std::array<int, 6>& roi, const VolumeGeometry& geometry) {
    FocusRegion f;
    for (int a = 0; a < 3; ++a) {
        const int last = geometry.dimensions[a] - 1;
        const double lo = std::clamp(roi[static_cast<std::size_t>(2 * a)], 0, last);
        const double hi = std::clamp(roi[static_cast<std::size_t>(2 * a + 1)], 0, last);
        // Voxels lo..hi inclusive span from lo's outer face to hi's.
        f.centreMm[a] = 0.5 * (lo + hi + 1.0) * geometry.spacingMm[a];
        f.halfSizeMm[a] = 0.5 * (hi - lo + 1.0) * geometry.spacingMm[a];
    }
    return f;
}

std::array<int, 6> roiFromFocus(const FocusRegion& focus, const VolumeGeometry& geometry) {
    std::array<int, 6> roi{};
    for (int a = 0; a < 3; ++a) {
        const int last = geometry.dimensions[a] - 1;
        const double s = geometry.spacingMm[a];
        const double lo = (focus.centreMm[a] - focus.halfSizeMm[a]) / s;
        const double hi = (focus.centreMm[a] + focus.halfSizeMm[a]) / s - 1.0;
        roi[static_cast<std::size_t>(2 * a)] = std::clamp(static_cast<int>(std::lround(lo)), 0, last);
        roi[static_cast<std::size_t>(2 * a + 1)] =
            std::clamp(static_cast<int>(std::lround(hi)), roi[static_cast<std::size_t>(2 * a)], last);
    }
    return roi;
}

}  // namespace volfocus::io
