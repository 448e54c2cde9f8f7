#include "render/ViewMarkers.h"

#include "core/DisplayedPoint.h"
#include "core/Format.h"
#include "render/ShaderProgram.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus::render {

void displayedFocusBox(const FocusContext& context, glm::dvec3& min, glm::dvec3& max) {
    for (int a = 0; a < 3; ++a) {
        min[a] = context.axes[a].displayedMin;
        max[a] = context.axes[a].displayedMax;
    }
    min = fromBox(context.domain, min);
    max = fromBox(context.domain, max);
}

namespace {
glm::dvec3 boxCorner(glm::dvec3 min, glm::dvec3 max, int corner) {
    return {(corner & 1) ? max.x : min.x, (corner & 2) ? max.y : min.y, (corner & 4) ? max.z : min.z};
}

// The 12 edges as pairs of corner indices differing in one bit.
std::vector<std::pair<int, int>> boxEdges() {
    std::vector<std::pair<int, int>> edges;
    for (int c = 0; c < 8; ++c)
        for (int bit : {1, 2, 4})
            if (!(c & bit)) edges.emplace_back(c, c | bit);
    return edges;
}
}  // namespace

std::vector<ViewMarkerLine> focusBoxLines(const Camera& camera, const VolumeGeometry& geometry,
                                          const FocusContext& context, int width, int height, glm::vec4 colour) {
    glm::dvec3 lo, hi;
    displayedFocusBox(context, lo, hi);
    const glm::dmat4 toLps = textureToLps(geometry);
    std::vector<ViewMarkerLine> lines;
    for (const auto& [a, b] : boxEdges()) {
        const auto pa =
            projectToScreen(camera, width, height, glm::dvec3(toLps * glm::dvec4(boxCorner(lo, hi, a), 1.0)));
        const auto pb =
            projectToScreen(camera, width, height, glm::dvec3(toLps * glm::dvec4(boxCorner(lo, hi, b), 1.0)));
        if (pa && pb) lines.push_back({*pa, *pb, colour});
    }
    return lines;
}

namespace {

constexpr double kTickPixels = 6.0;

std::vector<ViewMarkerLine> polylineWithTicks(const std::vector<glm::dvec2>& curve) {
    std::vector<ViewMarkerLine> lines;
    for (std::size_t i = 1; i < curve.size(); ++i) lines.push_back({curve[i - 1], curve[i], kRulerColour});
    if (curve.size() < 2) return lines;
    // Ticks square to the chord; a segment shorter than a pixel gets none.
    const glm::dvec2 chord = curve.back() - curve.front();
    if (glm::length(chord) < 1.0) return lines;
    const glm::dvec2 across = kTickPixels * glm::normalize(glm::dvec2(-chord.y, chord.x));
    for (glm::dvec2 end : {curve.front(), curve.back()}) lines.push_back({end - across, end + across, kRulerColour});
    return lines;
}

}  // namespace

std::vector<ViewMarkerLine> sliceRulerLines(const SliceScreen& screen, glm::dvec3 fromLps, glm::dvec3 toLps) {
    if (!pixelShowing(screen, fromLps) && !pixelShowing(screen, toLps)) return {};
    return polylineWithTicks(segmentOnSlice(screen, fromLps, toLps));
}

std::vector<ViewMarkerLine> volumeRulerLines(const Camera& camera, const VolumeGeometry& geometry,
                                             const std::optional<FocusContext>& context, glm::dvec3 fromLps,
                                             glm::dvec3 toLps, int width, int height, const std::vector<bool>* hidden) {
    std::vector<glm::dvec2> curve;
    for (int i = 0; i <= kRulerSegments; ++i) {
        const glm::dvec3 p = glm::mix(fromLps, toLps, static_cast<double>(i) / kRulerSegments);
        const auto displayed = displayedPatientPoint(geometry, context, p);
        const auto pixel = projectToScreen(camera, width, height, displayed ? *displayed : p);
        if (!pixel) return {};  // an end behind the eye
        curve.push_back(*pixel);
    }
    std::vector<ViewMarkerLine> lines = polylineWithTicks(curve);
    if (!hidden || hidden->size() != static_cast<std::size_t>(kRulerSegments)) return lines;
    // The pieces come first, in order: a hidden one is dimmed, and every
    // other one of a hidden run left out (dashes).
    std::vector<ViewMarkerLine> tested;
    int run = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const bool piece = i < static_cast<std::size_t>(kRulerSegments);
        if (!piece || !(*hidden)[i]) {
            run = 0;
            tested.push_back(lines[i]);
            continue;
        }
        if (run++ % 2 == 0) tested.push_back({lines[i].from, lines[i].to, kHiddenRulerColour});
    }
    return tested;
}

std::vector<ViewMarkerLine> sliceMarkerLines(const SliceView& view, const VolumeGeometry& geometry,
                                             const std::optional<FocusContext>& context, glm::dvec3 axesCentreLps,
                                             int width, int height) {
    std::vector<ViewMarkerLine> lines;
    // Slice axes: a vertical and a horizontal line through the centre, in the
    // colour of the plane each one is (axial blue, coronal green, sagittal red).
    const glm::dvec2 c = sliceScreenPoint(view, width, height, axesCentreLps);
    const glm::vec4 axialColour(0.3f, 0.6f, 1.0f, 1.0f), coronalColour(0.3f, 1.0f, 0.3f, 1.0f),
        sagittalColour(1.0f, 0.3f, 0.3f, 1.0f);
    const glm::vec4 vertical = view.orientation == SliceOrientation::Sagittal ? coronalColour : sagittalColour;
    const glm::vec4 horizontal = view.orientation == SliceOrientation::Axial ? coronalColour : axialColour;
    lines.push_back({{c.x, 0.0}, {c.x, static_cast<double>(height)}, vertical});
    lines.push_back({{0.0, c.y}, {static_cast<double>(width), c.y}, horizontal});
    if (!context) return lines;

    // Where the plane cuts the box's edges, in order around their centroid.
    glm::dvec3 lo, hi;
    displayedFocusBox(*context, lo, hi);
    const glm::dmat4 toLps = textureToLps(geometry);
    const glm::dvec3 n = sliceBasis(view.orientation).normal;
    const double plane = glm::dot(n, view.centreLps);
    std::vector<glm::dvec2> cut;
    for (const auto& [a, b] : boxEdges()) {
        const glm::dvec3 pa(toLps * glm::dvec4(boxCorner(lo, hi, a), 1.0));
        const glm::dvec3 pb(toLps * glm::dvec4(boxCorner(lo, hi, b), 1.0));
        const double da = glm::dot(n, pa) - plane, db = glm::dot(n, pb) - plane;
        if ((da < 0.0) == (db < 0.0) || da == db) continue;
        const double t = da / (da - db);
        cut.push_back(sliceScreenPoint(view, width, height, pa + (pb - pa) * t));
    }
    if (cut.size() < 3) return lines;
    glm::dvec2 centroid(0.0);
    for (const auto& p : cut) centroid += p;
    centroid /= static_cast<double>(cut.size());
    std::sort(cut.begin(), cut.end(), [&](const glm::dvec2& p, const glm::dvec2& q) {
        return std::atan2(p.y - centroid.y, p.x - centroid.x) < std::atan2(q.y - centroid.y, q.x - centroid.x);
    });
    for (std::size_t i = 0; i < cut.size(); ++i) lines.push_back({cut[i], cut[(i + 1) % cut.size()], kFocusColour});
    return lines;
}

Result<ViewMarkerRenderer> ViewMarkerRenderer::create() {
    ViewMarkerRenderer r;
    VOLFOCUS_TRY(auto program, buildProgram("view-markers.vert.glsl", "view-markers.frag.glsl", {}));
    r.program_ = std::move(program);
    r.vertexArray_ = makeVertexArray();
    r.vertices_ = makeBuffer();
    return r;
}

Result<void> ViewMarkerRenderer::draw(const std::vector<ViewMarkerLine>& lines, const RenderTarget& target) {
    if (lines.empty()) return success();
    std::vector<float> data;
    data.reserve(lines.size() * 12);
    for (const ViewMarkerLine& l : lines) {
        for (const glm::dvec2& p : {l.from, l.to}) {
            data.insert(data.end(), {static_cast<float>(p.x), static_cast<float>(p.y), l.colour.r, l.colour.g,
                                     l.colour.b, l.colour.a});
        }
    }
    target.bind();
    glUseProgram(program_.id());
    glUniform2f(glGetUniformLocation(program_.id(), "uViewport"), static_cast<float>(target.width()),
                static_cast<float>(target.height()));
    glBindVertexArray(vertexArray_.id());
    glBindBuffer(GL_ARRAY_BUFFER, vertices_.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
    const auto position = static_cast<GLuint>(glGetAttribLocation(program_.id(), "aPosition"));
    const auto colour = static_cast<GLuint>(glGetAttribLocation(program_.id(), "aColour"));
    glEnableVertexAttribArray(position);
    glVertexAttribPointer(position, 2, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(colour);
    glVertexAttribPointer(colour, 4, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(2 * sizeof(float)));
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines.size() * 2));
    glDisable(GL_BLEND);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    if (const char* e = takeGlError()) return Error{format("Drawing {} view marker lines raised {}.", lines.size(), e)};
    return success();
}

}  // namespace volfocus::render
