#include "core/RenderPreset.h"

#include "core/Assert.h"
#include "core/Format.h"
#include "core/LutFile.h"
#include "core/ParseNumber.h"
#include "core/TextWords.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace volfocus {

const char* toString(ValueKind kind) { return kind == ValueKind::Unsigned8 ? "u8" : "hu"; }

namespace {

// The checks shared by the parser and validateRenderPreset: each returns
// the end of a sentence ("the opacity 1.4 at 300 HU is outside [0, 1]."),
// empty when all is well, and the caller says where.

std::string at(double value, ValueKind kind) {
    return kind == ValueKind::Hounsfield ? format("{} HU", value) : format("value {}", value);
}

std::string nameProblem(std::string_view name) {
    const bool allowed = std::all_of(
        name.begin(), name.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-'; });
    if (name.empty() || name.size() > 40 || !allowed) {
        return format("the name '{}' needs 1 to 40 of the characters a-z, 0-9 and '-'.", name);
    }
    return {};
}

// A title is one label in the kiosk; '#' would start a comment in the file.
std::string titleProblem(std::string_view title) {
    const bool printable = std::none_of(title.begin(), title.end(), [](char c) {
        return static_cast<unsigned char>(c) < 0x20 || c == 0x7f || c == '#';
    });
    if (title.empty() || title.size() > 48 || !printable || title.front() == ' ' || title.back() == ' ') {
        return format("the title '{}' needs 1 to 48 bytes, no control characters, no '#' and no spaces "
                      "at its ends.",
                      title);
    }
    return {};
}

std::string rampProblem(const char* what, const WindowRamp& ramp, ValueKind kind) {
    if (!std::isfinite(ramp.centre) || !std::isfinite(ramp.width) || ramp.width < 1.0) {
        return format("the {} (centre {}, width {}) needs a finite centre and a width of at least 1{}.", what,
                      ramp.centre, ramp.width, kind == ValueKind::Hounsfield ? " HU" : "");
    }
    return {};
}

std::string valueRangeProblem(const char* what, double hu, ValueKind kind) {
    if (kind == ValueKind::Hounsfield && !(hu >= -32768.0 && hu <= 32767.0)) {
        return format("the {} point at {} HU lies outside the volume's values, -32768 to 32767 HU.", what, hu);
    }
    if (kind == ValueKind::Unsigned8 && !(hu >= 0.0 && hu <= 255.0)) {
        return format("the {} point at value {} lies outside the 8-bit values 0 to 255.", what, hu);
    }
    return {};
}

std::string unitProblem(const char* what, double v, double hu, ValueKind kind) {
    if (!(v >= 0.0 && v <= 1.0)) return format("the {} {} at {} is outside [0, 1].", what, v, at(hu, kind));
    return {};
}

std::string colourPointProblem(const ColourPoint& p, ValueKind kind) {
    if (auto r = valueRangeProblem("colour", p.hu, kind); !r.empty()) return r;
    static constexpr const char* kComponent[] = {"red", "green", "blue"};
    for (int c = 0; c < 3; ++c) {
        if (auto u = unitProblem(kComponent[c], p.rgb[c], p.hu, kind); !u.empty()) return u;
    }
    return {};
}

std::string opacityPointProblem(const OpacityPoint& p, ValueKind kind) {
    if (auto r = valueRangeProblem("opacity", p.hu, kind); !r.empty()) return r;
    return unitProblem("opacity", p.alpha, p.hu, kind);
}

// `previousWhere` places the earlier point, e.g. " on line 9".
std::string orderProblem(const char* what, double previous, double hu, ValueKind kind,
                         const std::string& previousWhere = {}) {
    if (!(hu > previous)) {
        return format("the {} point at {} does not come after the one at {}{}; points go in strictly "
                      "increasing value.",
                      what, at(hu, kind), at(previous, kind), previousWhere);
    }
    return {};
}

// validateLighting's sentence, to follow "where: ".
std::string lightingProblem(const Lighting& lighting) {
    const auto v = validateLighting(lighting);
    if (v) return {};
    std::string message = v.error().message;
    if (!message.empty() && message.front() >= 'A' && message.front() <= 'Z') {
        message.front() = static_cast<char>(message.front() - 'A' + 'a');
    }
    return message;
}

// The first point after `hu` (upper_bound), read linearly between its
// neighbours, so that a point's own value comes back exactly.
template <typename Point, typename Value>
auto piecewise(const std::vector<Point>& points, double hu, Value value) {
    const auto after =
        std::upper_bound(points.begin(), points.end(), hu, [](double x, const Point& p) { return x < p.hu; });
    if (after == points.begin()) return value(points.front());
    if (after == points.end()) return value(points.back());
    const Point& a = *(after - 1);
    const Point& b = *after;
    const double t = (hu - a.hu) / (b.hu - a.hu);
    return value(a) + t * (value(b) - value(a));
}

double toNominal(const WindowRamp& nominal, const WindowRamp& current, double hu) {
    VOLFOCUS_ASSERT(current.width > 0.0, "a window has a positive width (validateTransferFunction)");
    if (current == nominal) return hu;  // exact, whatever the rounding below
    return nominal.centre + (hu - current.centre) * (nominal.width / current.width);
}

}  // namespace

Result<void> validateRenderPreset(const RenderPreset& p) {
    const auto fail = [&](const std::string& problem) { return Error{format("Preset '{}': {}", p.name, problem)}; };
    if (auto s = nameProblem(p.name); !s.empty()) return fail(s);
    if (auto s = titleProblem(p.title); !s.empty()) return fail(s);
    if (auto s = rampProblem("window", p.window.colour, p.values); !s.empty()) return fail(s);
    if (auto s = rampProblem("opacity window", p.window.opacity, p.values); !s.empty()) return fail(s);
    if (p.lighting) {
        if (auto s = lightingProblem(*p.lighting); !s.empty()) return fail(s);
    }
    if (p.colour.size() > kMaxPresetPoints || p.opacity.size() > kMaxPresetPoints) {
        return fail(format("it has {} colour and {} opacity points; at most {} each.", p.colour.size(),
                           p.opacity.size(), kMaxPresetPoints));
    }
    for (std::size_t i = 0; i < p.colour.size(); ++i) {
        if (auto s = colourPointProblem(p.colour[i], p.values); !s.empty()) return fail(s);
        if (i > 0) {
            if (auto s = orderProblem("colour", p.colour[i - 1].hu, p.colour[i].hu, p.values); !s.empty()) {
                return fail(s);
            }
        }
    }
    for (std::size_t i = 0; i < p.opacity.size(); ++i) {
        if (auto s = opacityPointProblem(p.opacity[i], p.values); !s.empty()) return fail(s);
        if (i > 0) {
            if (auto s = orderProblem("opacity", p.opacity[i - 1].hu, p.opacity[i].hu, p.values); !s.empty()) {
                return fail(s);
            }
        }
    }
    return success();
}

glm::dvec4 classify(const RenderPreset& preset, const TransferFunction& current, double hu) {
    glm::dvec3 rgb;
    if (preset.colour.empty()) {
        rgb = glm::dvec3(rampValue(current.colour, hu));
    } else {
        const double x = toNominal(preset.window.colour, current.colour, hu);
        rgb = piecewise(preset.colour, x, [](const ColourPoint& p) { return p.rgb; });
    }
    double alpha;
    if (preset.opacity.empty()) {
        alpha = rampValue(current.opacity, hu);
    } else {
        const double x = toNominal(preset.window.opacity, current.opacity, hu);
        alpha = piecewise(preset.opacity, x, [](const OpacityPoint& p) { return p.alpha; });
    }
    return glm::dvec4(rgb, alpha);
}

Result<ColourLut> buildColourLut(const RenderPreset& preset, const TransferFunction& current, double huMin,
                                 double huMax, int size) {
    VOLFOCUS_TRY(validateRenderPreset(preset));
    // The window ramps' LUT checks the rest and lays the entries out.
    auto lut = buildColourLut(current, huMin, huMax, size);
    if (!lut) return lut;
    for (int i = 0; i < size; ++i) {
        const double hu = huMin + (huMax - huMin) * i / (size - 1);
        lut->entries[static_cast<std::size_t>(i)] = glm::vec4(classify(preset, current, hu));
    }
    return lut;
}

glm::dvec4 classifyVolume(const TransferFunction& current, const RenderPreset* preset,
                          const std::vector<glm::vec4>& colourMap, double huMin, double huMax, double hu) {
    glm::dvec4 c = preset ? classify(*preset, current, hu)
                          : glm::dvec4(glm::dvec3(rampValue(current.colour, hu)), rampValue(current.opacity, hu));
    if (!colourMap.empty()) {
        const glm::dvec4 m = colourMapAt(colourMap, huMin, huMax, hu);
        c = glm::dvec4(glm::mix(glm::dvec3(c), glm::dvec3(m), m.a), c.a);
    }
    return c;
}

Result<ColourLut> buildVolumeColourLut(const TransferFunction& current, const RenderPreset* preset,
                                       const std::vector<glm::vec4>& colourMap, double huMin, double huMax, int size) {
    if (preset) {
        VOLFOCUS_TRY(validateRenderPreset(*preset));
    }
    auto lut = buildColourLut(current, huMin, huMax, size);
    if (!lut) return lut;
    if (!preset && colourMap.empty()) return lut;
    for (int i = 0; i < size; ++i) {
        const double hu = huMin + (huMax - huMin) * i / (size - 1);
        lut->entries[static_cast<std::size_t>(i)] =
            glm::vec4(classifyVolume(current, preset, colourMap, huMin, huMax, hu));
    }
    return lut;
}

namespace {

struct Statement {
    int line = 0;
    std::string_view key;
    std::vector<std::string_view> args;  // the words after the key
    std::string_view rest;               // the text after the key, trimmed
};

constexpr std::string_view kSingleKeys[] = {"name",    "title", "values", "mode",
                                            "shading", "gate",  "window", "opacity-window"};
constexpr std::string_view kRequiredKeys[] = {"name", "title", "values", "mode", "shading", "window", "opacity-window"};

bool isKey(std::string_view word) {
    return std::find(std::begin(kSingleKeys), std::end(kSingleKeys), word) != std::end(kSingleKeys) ||
           word == "colour" || word == "opacity";
}

class Parser {
public:
    explicit Parser(std::string_view source) : source_(source) {}

    Error at(const Statement& s, const std::string& problem) const {
        return Error{format("'{}' line {}: {}", source_, s.line, problem)};
    }

    // `names` says what the numbers are, for the message: "HU red green blue".
    Result<std::vector<double>> numbers(const Statement& s, std::size_t count, const char* names) const {
        if (s.args.size() != count) {
            return at(s, format("{} takes {} numbers ({}), this line has {}.", s.key, count, names, s.args.size()));
        }
        std::vector<double> out(count);
        for (std::size_t i = 0; i < count; ++i) {
            const Result<double> number = parseNumber(s.args[i]);
            if (!number) return at(s, format("'{}' is not a finite number.", s.args[i]));
            out[i] = *number;
        }
        return out;
    }

    Result<std::string_view> oneWord(const Statement& s, const char* what) const {
        if (s.args.size() != 1) {
            return at(s, format("{} takes one word ({}), this line has {}.", s.key, what, s.args.size()));
        }
        return s.args[0];
    }

private:
    std::string_view source_;
};

// The preset's lines as statements: comments dropped, every key known,
// each given once (colour and opacity points apart), the required ones all
// there.
Result<std::vector<Statement>> readStatements(std::string_view text, std::string_view sourceName,
                                              const Parser& parser) {
    std::vector<Statement> statements;
    int lineNumber = 0;
    for (std::string_view line : splitLines(text)) {
        ++lineNumber;
        if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
        auto words = splitWords(line);
        if (words.empty()) continue;
        Statement s{lineNumber, words[0], {words.begin() + 1, words.end()}, {}};
        // After the key where splitWords found it: trim's spaces are not
        // splitWords' (a carriage return starts a word but is trimmed).
        s.rest = trim(line.substr(static_cast<std::size_t>(s.key.data() - line.data()) + s.key.size()));
        if (!isKey(s.key)) {
            return parser.at(s, format("'{}' is not a preset key; the keys are name, title, values, mode, "
                                       "shading, gate, window, opacity-window, colour and opacity.",
                                       s.key));
        }
        if (s.key != "colour" && s.key != "opacity") {
            for (const auto& earlier : statements) {
                if (earlier.key == s.key) {
                    return parser.at(s, format("{} is given again; line {} gave it already.", s.key, earlier.line));
                }
            }
        }
        statements.push_back(std::move(s));
    }
    for (std::string_view key : kRequiredKeys) {
        const bool present =
            std::any_of(statements.begin(), statements.end(), [&](const Statement& s) { return s.key == key; });
        if (!present) {
            return Error{format("'{}' has no {} line; a preset gives name, title, values, mode, shading, "
                                "window and opacity-window.",
                                sourceName, key)};
        }
    }
    return statements;
}

// The value kind, read before the rest: the messages about values name
// their unit.
Result<ValueKind> readValueKind(const std::vector<Statement>& statements, const Parser& parser) {
    ValueKind kind = RenderPreset{}.values;
    for (const auto& s : statements) {
        if (s.key != "values") continue;
        VOLFOCUS_TRY(auto word, parser.oneWord(s, "hu or u8"));
        if (word == "hu") {
            kind = ValueKind::Hounsfield;
        } else if (word == "u8") {
            kind = ValueKind::Unsigned8;
        } else {
            return parser.at(s, format("the values are '{}'; they are hu (Hounsfield units) or u8 (0 to 255, "
                                       "not HU).",
                                       word));
        }
    }
    return kind;
}

// One colour or opacity point, in value order after the one on `previous`
// (null for the first), at most kMaxPresetPoints of them.
template <typename Point>
Result<void> addPoint(const Statement& s, const Point& point, std::string problem, const char* what,
                      const Statement*& previous, std::vector<Point>& points, ValueKind kind, const Parser& parser) {
    if (!problem.empty()) return parser.at(s, problem);
    if (previous) {
        const auto where = format(" on line {}", previous->line);
        if (auto p = orderProblem(what, points.back().hu, point.hu, kind, where); !p.empty()) return parser.at(s, p);
    }
    if (points.size() == kMaxPresetPoints)
        return parser.at(s, format("a preset has at most {} {} points.", kMaxPresetPoints, what));
    points.push_back(point);
    previous = &s;
    return success();
}

// Shading's terms are checked on their own line, its gate on the gate's.
Result<void> readGate(const Statement* shadingLine, const Statement* gateLine, RenderPreset& preset,
                      const Parser& parser) {
    if (preset.lighting) {
        if (auto p = lightingProblem(*preset.lighting); !p.empty()) return parser.at(*shadingLine, p);
    }
    if (!gateLine) return success();
    if (!preset.lighting) {
        return parser.at(*gateLine, format("a gate needs shading; line {} turns it off.", shadingLine->line));
    }
    VOLFOCUS_TRY(auto n, parser.numbers(*gateLine, 2, "start full, in value per mm"));
    preset.lighting->gateStartHuPerMm = n[0];
    preset.lighting->gateFullHuPerMm = n[1];
    if (auto p = lightingProblem(*preset.lighting); !p.empty()) return parser.at(*gateLine, p);
    return success();
}

// "shading off", or its four terms.
Result<void> readShading(const Statement& s, RenderPreset& preset, const Parser& parser) {
    if (s.args.size() == 1 && s.args[0] == "off") return success();
    VOLFOCUS_TRY(auto n, parser.numbers(s, 4, "ambient diffuse specular power, or off"));
    Lighting lighting;
    lighting.ambient = n[0];
    lighting.diffuse = n[1];
    lighting.specular = n[2];
    lighting.specularPower = n[3];
    preset.lighting = lighting;
    return success();
}

}  // namespace

Result<RenderPreset> parseRenderPreset(std::string_view text, std::string_view sourceName) {
    const Parser parser(sourceName);
    VOLFOCUS_TRY(auto statements, readStatements(text, sourceName, parser));
    RenderPreset preset;
    VOLFOCUS_TRY(auto values, readValueKind(statements, parser));
    preset.values = values;
    const ValueKind kind = preset.values;
    const Statement* shadingLine = nullptr;
    const Statement* gateLine = nullptr;
    const Statement* previousColour = nullptr;
    const Statement* previousOpacity = nullptr;
    for (const auto& s : statements) {
        Result<void> read = success();
        if (s.key == "name") {
            VOLFOCUS_TRY(auto word, parser.oneWord(s, "the preset's key"));
            if (auto p = nameProblem(word); !p.empty()) return parser.at(s, p);
            preset.name = std::string(word);
        } else if (s.key == "title") {
            if (auto p = titleProblem(s.rest); !p.empty()) return parser.at(s, p);
            preset.title = std::string(s.rest);
        } else if (s.key == "mode") {
            VOLFOCUS_TRY(auto word, parser.oneWord(s, "composite or mip"));
            if (word == toString(CompositeMode::Composite)) {
                preset.mode = CompositeMode::Composite;
            } else if (word == toString(CompositeMode::Mip)) {
                preset.mode = CompositeMode::Mip;
            } else {
                return parser.at(s, format("the mode is '{}'; it is composite or mip.", word));
            }
        } else if (s.key == "shading") {
            shadingLine = &s;
            read = readShading(s, preset, parser);
        } else if (s.key == "gate") {
            gateLine = &s;
        } else if (s.key == "window" || s.key == "opacity-window") {
            VOLFOCUS_TRY(auto n, parser.numbers(s, 2, "centre width"));
            const WindowRamp ramp{n[0], n[1]};
            const bool colour = s.key == "window";
            if (auto p = rampProblem(colour ? "window" : "opacity window", ramp, kind); !p.empty()) {
                return parser.at(s, p);
            }
            (colour ? preset.window.colour : preset.window.opacity) = ramp;
        } else if (s.key == "colour") {
            VOLFOCUS_TRY(auto n, parser.numbers(s, 4, "value red green blue"));
            const ColourPoint point{n[0], {n[1], n[2], n[3]}};
            read = addPoint(s, point, colourPointProblem(point, kind), "colour", previousColour, preset.colour, kind,
                            parser);
        } else if (s.key == "opacity") {
            VOLFOCUS_TRY(auto n, parser.numbers(s, 2, "value alpha"));
            const OpacityPoint point{n[0], n[1]};
            read = addPoint(s, point, opacityPointProblem(point, kind), "opacity", previousOpacity, preset.opacity,
                            kind, parser);
        }
        if (!read) return read.error();
    }
    VOLFOCUS_TRY(readGate(shadingLine, gateLine, preset, parser));
    return preset;
}

namespace {

// The shortest text that reads back as the same double.
std::string number(double v) {
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    return ec == std::errc() ? std::string(buffer, end) : std::string("nan");
}

}  // namespace

std::string formatRenderPreset(const RenderPreset& p) {
    std::string out;
    const auto line = [&](std::string_view key, std::initializer_list<std::string> words) {
        out += key;
        for (const auto& w : words) {
            out += ' ';
            out += w;
        }
        out += '\n';
    };
    line("name", {p.name});
    line("title", {p.title});
    line("values", {toString(p.values)});
    line("mode", {toString(p.mode)});
    if (p.lighting) {
        const Lighting& l = *p.lighting;
        line("shading", {number(l.ambient), number(l.diffuse), number(l.specular), number(l.specularPower)});
        line("gate", {number(l.gateStartHuPerMm), number(l.gateFullHuPerMm)});
    } else {
        line("shading", {"off"});
    }
    line("window", {number(p.window.colour.centre), number(p.window.colour.width)});
    line("opacity-window", {number(p.window.opacity.centre), number(p.window.opacity.width)});
    for (const auto& c : p.colour) {
        line("colour", {number(c.hu), number(c.rgb.r), number(c.rgb.g), number(c.rgb.b)});
    }
    for (const auto& o : p.opacity) line("opacity", {number(o.hu), number(o.alpha)});
    return out;
}

namespace {

Result<RenderPreset> parseBuiltIn(const PresetSource& source) {
    auto preset = parseRenderPreset(source.text, source.fileName);
    if (preset && source.fileName != preset->name + ".preset") {
        return Error{format("'{}' holds the preset '{}'; a preset file is named after its preset.", source.fileName,
                            preset->name)};
    }
    return preset;
}

}  // namespace

// File names are unique, so the names of the presets are too.
Result<std::vector<RenderPreset>> loadBuiltInPresets() {
    std::vector<RenderPreset> presets;
    for (const auto& source : embeddedPresetSources()) {
        VOLFOCUS_TRY(auto preset, parseBuiltIn(source));
        presets.push_back(std::move(preset));
    }
    return presets;
}

std::span<const RenderPreset> builtInPresets() {
    static const std::vector<RenderPreset> presets = [] {
        std::vector<RenderPreset> good;
        for (const auto& source : embeddedPresetSources()) {
            if (auto preset = parseBuiltIn(source)) good.push_back(std::move(preset).value());
        }
        return good;
    }();
    return presets;
}

const RenderPreset* findPreset(std::string_view name) {
    for (const auto& p : builtInPresets()) {
        if (p.name == name) return &p;
    }
    return nullptr;
}

const RenderPreset& defaultPreset(std::string_view modality, double huMin, double huMax) {
    const auto isCt = [&] {
        return modality.size() == 2 && (modality[0] == 'C' || modality[0] == 'c') &&
               (modality[1] == 'T' || modality[1] == 't');
    };
    const char* name = "mip";
    if (huMin >= 0.0 && huMax <= 255.0) {
        name = "angio-8bit";
    } else if ((modality.empty() || isCt()) && huMin < -200.0) {
        name = "ct-angio";
    }
    if (const RenderPreset* p = findPreset(name)) return *p;
    static const RenderPreset plain{"window", "Window", CompositeMode::Composite, Lighting{}, {},
                                    {},       {},       ValueKind::Hounsfield};
    return plain;
}

}  // namespace volfocus
