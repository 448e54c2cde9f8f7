#include "core/BodyMask.h"

#include "core/Format.h"
#include "core/HugePages.h"
#include "core/ParallelFor.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>
#include <queue>
#include <utility>

namespace volfocus {

namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();

// Where the body touches something else (a cushion), the body's core grows
// back this much ahead of the other's, so that a tie never takes skin and
// the body keeps about half of this of what touches it.
constexpr double kContactKeepMm = 4.0;

struct CellGrid {
    glm::ivec3 n{0};
    glm::dvec3 sizeMm{1.0};

    std::size_t count() const {
        return static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) * static_cast<std::size_t>(n.z);
    }
    std::size_t index(int x, int y, int z) const {
        return (static_cast<std::size_t>(z) * static_cast<std::size_t>(n.y) + static_cast<std::size_t>(y)) *
                   static_cast<std::size_t>(n.x) +
               static_cast<std::size_t>(x);
    }
    std::size_t stride(int axis) const {
        if (axis == 0) return 1;
        if (axis == 1) return static_cast<std::size_t>(n.x);
        return static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y);
    }
};

// Cells holding at least one voxel at or above the threshold. A row's
// largest value first: that reduction vectorizes, and rows of air (most of
// them) end there.
std::vector<std::uint8_t> thresholdCells(const Volume& volume, const CellGrid& grid, glm::ivec3 cellVoxels,
                                         double thresholdHu, int threads) {
    const glm::ivec3 n = volume.dimensions();
    const auto threshold = static_cast<std::int16_t>(std::clamp(std::ceil(thresholdHu), -32768.0, 32767.0));
    std::vector<std::uint8_t> cells(grid.count(), 0);
    const auto voxels = volume.voxels();
    // One layer of cells per part: the slices of a layer write only its cells.
    parallelFor(static_cast<std::size_t>(grid.n.z), threads, [&](std::size_t layer) {
        const int kEnd = std::min(n.z, (static_cast<int>(layer) + 1) * cellVoxels.z);
        for (int k = static_cast<int>(layer) * cellVoxels.z; k < kEnd; ++k) {
            for (int j = 0; j < n.y; ++j) {
                const std::int16_t* row = voxels.data() + volume.index(0, j, k);
                std::int16_t hi = row[0];
                for (int i = 1; i < n.x; ++i) hi = std::max(hi, row[i]);
                if (hi < threshold) continue;
                std::uint8_t* out = cells.data() + grid.index(0, j / cellVoxels.y, k / cellVoxels.z);
                for (int x = 0, i = 0; x < grid.n.x; ++x) {
                    const int end = std::min(n.x, i + cellVoxels.x);
                    std::int16_t cellHi = row[i];
                    for (++i; i < end; ++i) cellHi = std::max(cellHi, row[i]);
                    out[x] = static_cast<std::uint8_t>(out[x] | (cellHi >= threshold));
                }
            }
        }
    });
    return cells;
}

// Squared Euclidean distance in mm to the nearest cell whose value is 0 (the
// others start at kFar), exact and separable (Felzenszwalb and Huttenlocher's
// lower envelope of parabolas, one axis at a time, with that axis' cell size).
void distanceTransform(std::vector<float>& d, const CellGrid& grid, int threads) {
    // Lines are taken kGroup at a time, neighbours across the line, and
    // copied into a tile whose rows are each one cache line of `d`: lines
    // along z, read one cell at a time, stride 64 KB apart for the full
    // phantom, which put every cell of a line in one cache set (a third of
    // the transform's time went on those loads; issue 28).
    constexpr int kGroup = 16;
    const int longest = std::max({grid.n.x, grid.n.y, grid.n.z});
    for (int axis = 0; axis < 3; ++axis) {
        const int length = grid.n[axis];
        const auto w = grid.sizeMm[axis];
        const std::size_t stride = grid.stride(axis);
        const int a1 = axis == 0 ? 1 : 0;
        const int a2 = axis == 2 ? 1 : 2;
        const std::size_t across = grid.stride(a1);
        // One plane of lines per part: lines along one axis share no cell.
        parallelFor(static_cast<std::size_t>(grid.n[a2]), threads, [&](std::size_t plane) {
            const int u = static_cast<int>(plane);
            std::vector<float> tile(static_cast<std::size_t>(longest) * kGroup);
            std::vector<float> line(static_cast<std::size_t>(longest));
            std::vector<int> apex(static_cast<std::size_t>(longest));
            std::vector<double> from(static_cast<std::size_t>(longest) + 1);
            for (int t0 = 0; t0 < grid.n[a1]; t0 += kGroup) {
                const int group = std::min(kGroup, grid.n[a1] - t0);
                glm::ivec3 start(0);
                start[a1] = t0;
                start[a2] = u;
                const std::size_t base = grid.index(start.x, start.y, start.z);
                for (int p = 0; p < length; ++p) {
                    const float* in = d.data() + base + static_cast<std::size_t>(p) * stride;
                    float* row = tile.data() + static_cast<std::size_t>(p) * kGroup;
                    for (int g = 0; g < group; ++g) row[g] = in[static_cast<std::size_t>(g) * across];
                }
                bool changed = false;
                for (int g = 0; g < group; ++g) {
                    bool allZero = true;
                    for (int p = 0; p < length; ++p) {
                        const float f = tile[static_cast<std::size_t>(p) * kGroup + static_cast<std::size_t>(g)];
                        line[static_cast<std::size_t>(p)] = f;
                        allZero = allZero && f == 0.0f;
                    }
                    // Every cell its own nearest: the line stays 0 (the
                    // envelope below gives exactly that, more slowly). Most
                    // lines of the erosion's distances lie in air.
                    if (allZero) continue;
                    int parabolas = 0;
                    for (int p = 0; p < length; ++p) {
                        const float f = line[static_cast<std::size_t>(p)];
                        if (f == kFar) continue;
                        // The crossing of p's parabola with the envelope's last.
                        const double xp = p * w;
                        double s = -std::numeric_limits<double>::infinity();
                        while (parabolas > 0) {
                            const int q = apex[static_cast<std::size_t>(parabolas - 1)];
                            const double xq = q * w;
                            s = ((static_cast<double>(f) + xp * xp) -
                                 (static_cast<double>(line[static_cast<std::size_t>(q)]) + xq * xq)) /
                                (2.0 * (xp - xq));
                            if (s > from[static_cast<std::size_t>(parabolas - 1)]) break;
                            --parabolas;
                        }
                        if (parabolas == 0) s = -std::numeric_limits<double>::infinity();
                        apex[static_cast<std::size_t>(parabolas)] = p;
                        from[static_cast<std::size_t>(parabolas)] = s;
                        ++parabolas;
                    }
                    if (parabolas == 0) continue;  // nothing along this line; stays far
                    changed = true;
                    int current = 0;
                    for (int p = 0; p < length; ++p) {
                        const double xp = p * w;
                        while (current + 1 < parabolas && from[static_cast<std::size_t>(current + 1)] < xp) ++current;
                        const int q = apex[static_cast<std::size_t>(current)];
                        const double dx = xp - q * w;
                        tile[static_cast<std::size_t>(p) * kGroup + static_cast<std::size_t>(g)] =
                            static_cast<float>(dx * dx + static_cast<double>(line[static_cast<std::size_t>(q)]));
                    }
                }
                if (!changed) continue;
                for (int p = 0; p < length; ++p) {
                    float* out = d.data() + base + static_cast<std::size_t>(p) * stride;
                    const float* row = tile.data() + static_cast<std::size_t>(p) * kGroup;
                    for (int g = 0; g < group; ++g) out[static_cast<std::size_t>(g) * across] = row[g];
                }
            }
        });
    }
}

// Squared distance from every cell to the nearest cell where `is` is set.
std::vector<float> distanceTo(const std::vector<std::uint8_t>& is, const CellGrid& grid, int threads) {
    auto d = zeroedVector<float>(is.size());
    for (std::size_t c = 0; c < is.size(); ++c) d[c] = is[c] ? 0.0f : kFar;
    distanceTransform(d, grid, threads);
    return d;
}

template <typename Visit>
void forEachFaceNeighbour(const CellGrid& grid, std::size_t c, Visit visit) {
    const auto nx = static_cast<std::size_t>(grid.n.x);
    const auto plane = nx * static_cast<std::size_t>(grid.n.y);
    const std::size_t x = c % nx;
    const std::size_t y = (c / nx) % static_cast<std::size_t>(grid.n.y);
    const std::size_t z = c / plane;
    if (x > 0) visit(c - 1);
    if (x + 1 < nx) visit(c + 1);
    if (y > 0) visit(c - nx);
    if (y + 1 < static_cast<std::size_t>(grid.n.y)) visit(c + nx);
    if (z > 0) visit(c - plane);
    if (z + 1 < static_cast<std::size_t>(grid.n.z)) visit(c + plane);
}

// Labels the 6-connected components of the set cells (1, 2, ...) and returns
// the label of the largest, 0 when there are none.
std::uint32_t largestComponent(const std::vector<std::uint8_t>& set, const CellGrid& grid,
                               std::vector<std::uint32_t>& labels) {
    labels = zeroedVector<std::uint32_t>(set.size());
    std::vector<std::size_t> stack;
    std::uint32_t next = 0;
    std::uint32_t best = 0;
    std::size_t bestSize = 0;
    for (std::size_t seed = 0; seed < set.size(); ++seed) {
        if (!set[seed] || labels[seed]) continue;
        const std::uint32_t label = ++next;
        std::size_t size = 0;
        labels[seed] = label;
        stack.push_back(seed);
        while (!stack.empty()) {
            const std::size_t c = stack.back();
            stack.pop_back();
            ++size;
            forEachFaceNeighbour(grid, c, [&](std::size_t m) {
                if (set[m] && !labels[m]) {
                    labels[m] = label;
                    stack.push_back(m);
                }
            });
        }
        if (size > bestSize) {
            bestSize = size;
            best = label;
        }
    }
    return best;
}

enum Claim : std::uint8_t { kUnclaimed = 0, kBody = 1, kOther = 2 };

// Step 4: every eroded component grows back into the thresholded cells at
// once, by geodesic distance in mm over the 26 neighbours; the body's core
// starts `headStartMm` ahead, so that at a contact the body keeps its own
// skin and a little of what touches it, and it stops at `reachMm`.
std::vector<std::uint8_t> claimCells(const std::vector<std::uint8_t>& thresholded,
                                     const std::vector<std::uint32_t>& labels, std::uint32_t core, const CellGrid& grid,
                                     double headStartMm, double reachMm) {
    std::vector<std::uint8_t> claim(thresholded.size(), kUnclaimed);
    auto dist = filledVector<float>(thresholded.size(), kFar);
    // The queue's order is (distance, claimant, cell), the least first, kept
    // as two integers: no distance is negative, and the bits of non-negative
    // floats order as their values do (the float pair's compares were a third
    // of the regrowth; issue 28).
    struct Entry {
        std::uint64_t key;  // the distance's bits, then the claimant
        std::size_t cell;
        bool operator>(const Entry& other) const { return key != other.key ? key > other.key : cell > other.cell; }
    };
    const auto keyOf = [](float d, std::uint8_t who) {
        return (std::uint64_t{std::bit_cast<std::uint32_t>(d)} << 8) | who;
    };
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    const auto headStart = static_cast<float>(headStartMm);
    for (std::size_t c = 0; c < labels.size(); ++c) {
        if (!labels[c]) continue;
        const bool body = labels[c] == core;
        claim[c] = body ? kBody : kOther;
        dist[c] = body ? 0.0f : headStart;
        // Only the cores' rims can reach anything.
        bool rim = false;
        forEachFaceNeighbour(grid, c, [&](std::size_t m) { rim = rim || !labels[m]; });
        if (rim) queue.push({keyOf(dist[c], claim[c]), c});
    }
    struct Step {
        glm::ivec3 d;
        float mm;
        std::ptrdiff_t offset;  // from a cell to this neighbour
    };
    std::vector<Step> steps;
    const auto planeCells = static_cast<std::ptrdiff_t>(grid.stride(2));
    const auto rowCells = static_cast<std::ptrdiff_t>(grid.stride(1));
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                if (dx == 0 && dy == 0 && dz == 0) continue;
                const glm::dvec3 mm = glm::dvec3(dx, dy, dz) * grid.sizeMm;
                steps.push_back({{dx, dy, dz},
                                 static_cast<float>(std::sqrt(mm.x * mm.x + mm.y * mm.y + mm.z * mm.z)),
                                 dz * planeCells + dy * rowCells + dx});
            }
    const auto reach = static_cast<float>(reachMm);
    const auto nx = static_cast<std::size_t>(grid.n.x);
    const auto ny = static_cast<std::size_t>(grid.n.y);
    while (!queue.empty()) {
        const Entry top = queue.top();
        queue.pop();
        const std::size_t c = top.cell;
        const float d = std::bit_cast<float>(static_cast<std::uint32_t>(top.key >> 8));
        const auto who = static_cast<std::uint8_t>(top.key & 0xFF);
        if (d > dist[c] || who != claim[c]) continue;  // superseded
        const glm::ivec3 p(static_cast<int>(c % nx), static_cast<int>((c / nx) % ny), static_cast<int>(c / (nx * ny)));
        // A cell off the grid's faces has all 26 neighbours on the grid.
        const bool inner = glm::all(glm::greaterThan(p, glm::ivec3(0))) && glm::all(glm::lessThan(p, grid.n - 1));
        for (const Step& s : steps) {
            std::size_t m = 0;
            if (inner) {
                m = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) + s.offset);
            } else {
                const glm::ivec3 q = p + s.d;
                if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= grid.n.x || q.y >= grid.n.y || q.z >= grid.n.z) continue;
                m = grid.index(q.x, q.y, q.z);
            }
            if (!thresholded[m] || labels[m]) continue;
            const float nd = d + s.mm;
            if (who == kBody && nd > reach) continue;
            // Ties go to the body.
            if (nd < dist[m] || (nd == dist[m] && who == kBody && claim[m] != kBody)) {
                dist[m] = nd;
                claim[m] = who;
                queue.push({keyOf(nd, who), m});
            }
        }
    }
    return claim;
}

// Step 5: in every slice across `axis`, the cells outside `body` that the
// slice's border cannot reach without crossing it become body. The slice is
// copied once into a frame of two rings: an outer one of body, so that no
// step needs a bounds check, and an inner one of open cells, joined all
// round, from whose corner one flood reaches every open cell that the
// slice's border reaches. (Reading the neighbours in place, at the strides
// of slices across x and y, was 12 % of an import; issue 28.)
void fillSliceHoles(const std::vector<std::uint8_t>& body, std::vector<std::uint8_t>& filled, const CellGrid& grid,
                    int axis, int threads) {
    const int a1 = axis == 0 ? 1 : 0;
    const int a2 = axis == 2 ? 1 : 2;
    const int n1 = grid.n[a1];
    const int n2 = grid.n[a2];
    const std::size_t s1 = grid.stride(a1);
    const std::size_t s2 = grid.stride(a2);
    const std::size_t width = static_cast<std::size_t>(n1) + 4;
    const std::size_t height = static_cast<std::size_t>(n2) + 4;
    enum State : std::uint8_t { kOpen = 0, kWall = 1, kReached = 2 };
    // One slice per part: a slice writes only its own cells.
    parallelFor(static_cast<std::size_t>(grid.n[axis]), threads, [&](std::size_t slice) {
        glm::ivec3 origin(0);
        origin[axis] = static_cast<int>(slice);
        const std::size_t base = grid.index(origin.x, origin.y, origin.z);
        std::vector<std::uint8_t> state(width * height, kOpen);
        for (std::size_t u = 0; u < width; ++u) state[u] = state[(height - 1) * width + u] = kWall;
        for (std::size_t v = 0; v < height; ++v) state[v * width] = state[v * width + width - 1] = kWall;
        for (int v = 0; v < n2; ++v) {
            const std::uint8_t* in = body.data() + base + static_cast<std::size_t>(v) * s2;
            std::uint8_t* row = state.data() + (static_cast<std::size_t>(v) + 2) * width + 2;
            for (int u = 0; u < n1; ++u) row[u] = in[static_cast<std::size_t>(u) * s1] ? kWall : kOpen;
        }
        std::vector<std::size_t> stack{width + 1};
        state[width + 1] = kReached;
        while (!stack.empty()) {
            const std::size_t c = stack.back();
            stack.pop_back();
            for (const std::size_t m : {c - 1, c + 1, c - width, c + width}) {
                if (state[m] != kOpen) continue;
                state[m] = kReached;
                stack.push_back(m);
            }
        }
        for (int v = 0; v < n2; ++v) {
            const std::uint8_t* row = state.data() + (static_cast<std::size_t>(v) + 2) * width + 2;
            std::uint8_t* out = filled.data() + base + static_cast<std::size_t>(v) * s2;
            for (int u = 0; u < n1; ++u)
                if (row[u] != kReached) out[static_cast<std::size_t>(u) * s1] = 1;
        }
    });
}

Result<void> validate(const BodyMaskParams& p) {
    if (!std::isfinite(p.thresholdHu))
        return Error{format("The body threshold is {} HU; it must be finite.", p.thresholdHu)};
    const std::pair<const char*, double> lengths[] = {
        {"separation", p.separationMm}, {"reclaim distance", p.reclaimMm}, {"margin", p.marginMm}};
    for (const auto& [name, mm] : lengths) {
        if (!std::isfinite(mm) || mm < 0.0 || mm > 1000.0)
            return Error{format("The body mask's {} is {} mm; it must be 0 to 1000 mm.", name, mm)};
    }
    if (!std::isfinite(p.cellMm) || p.cellMm <= 0.0 || p.cellMm > 100.0)
        return Error{
            format("The body mask's cell size is {} mm; it must be more than 0 and at most 100 mm.", p.cellMm)};
    return success();
}

}  // namespace

bool BodyMask::insideVoxel(glm::ivec3 v) const {
    const glm::ivec3 c = v / cellVoxels;
    return inside[(static_cast<std::size_t>(c.z) * static_cast<std::size_t>(cells.y) + static_cast<std::size_t>(c.y)) *
                      static_cast<std::size_t>(cells.x) +
                  static_cast<std::size_t>(c.x)] != 0;
}

Result<BodyMask> computeBodyMask(const Volume& volume, const BodyMaskParams& params) {
    VOLFOCUS_TRY(validate(params));
    BodyMask mask;
    const glm::ivec3 n = volume.dimensions();
    const glm::dvec3 spacing = volume.spacingMm();
    mask.dimensions = n;
    for (int a = 0; a < 3; ++a) {
        mask.cellVoxels[a] =
            std::clamp(static_cast<int>(std::floor(params.cellMm / spacing[a] + 1e-9)), 1, std::max(1, n[a]));
    }
    mask.cells = (n + mask.cellVoxels - 1) / mask.cellVoxels;
    CellGrid grid{mask.cells, glm::dvec3(mask.cellVoxels) * spacing};
    mask.inside.assign(grid.count(), 1);
    mask.boundsMin = glm::ivec3(0);
    mask.boundsMax = n - 1;

    // 1. Threshold, with the holes filled: air inside the body (a sinus, the
    // airway) would otherwise erode the body into pieces that compete with
    // the body's core for the tissue between them.
    std::vector<std::uint8_t> thresholded =
        thresholdCells(volume, grid, mask.cellVoxels, params.thresholdHu, params.threads);
    {
        const std::vector<std::uint8_t> solid = thresholded;
        for (int axis = 0; axis < 3; ++axis) fillSliceHoles(solid, thresholded, grid, axis, params.threads);
    }

    // 2. Erosion: the distance to the nearest cell below the threshold. The
    // volume's border is not air (the field of view may cut the body), so a
    // scan with no air at all keeps everything.
    std::vector<std::uint8_t> core(grid.count());
    {
        std::vector<std::uint8_t> below(grid.count());
        for (std::size_t c = 0; c < below.size(); ++c) below[c] = !thresholded[c];
        const std::vector<float> toAir = distanceTo(below, grid, params.threads);
        const auto r2 = static_cast<float>(params.separationMm * params.separationMm);
        for (std::size_t c = 0; c < core.size(); ++c) core[c] = thresholded[c] && toAir[c] > r2;
    }

    // 3. The body's core.
    std::vector<std::uint32_t> labels;
    const std::uint32_t body = largestComponent(core, grid, labels);
    if (body == 0) return mask;  // nothing of a body: hide nothing
    core.clear();
    core.shrink_to_fit();

    // 4. Grow back.
    std::vector<std::uint8_t> inBody =
        claimCells(thresholded, labels, body, grid, kContactKeepMm, params.separationMm + params.reclaimMm);
    for (auto& c : inBody) c = c == kBody;
    labels.clear();
    labels.shrink_to_fit();

    // 5. Holes.
    std::vector<std::uint8_t> filled = inBody;
    for (int axis = 0; axis < 3; ++axis) fillSliceHoles(inBody, filled, grid, axis, params.threads);

    glm::ivec3 lo(std::numeric_limits<int>::max());
    glm::ivec3 hi(std::numeric_limits<int>::min());
    for (int z = 0; z < grid.n.z; ++z)
        for (int y = 0; y < grid.n.y; ++y)
            for (int x = 0; x < grid.n.x; ++x)
                if (filled[grid.index(x, y, z)]) {
                    lo = glm::min(lo, glm::ivec3(x, y, z));
                    hi = glm::max(hi, glm::ivec3(x, y, z));
                }
    mask.bodyFound = true;
    mask.boundsMin = lo * mask.cellVoxels;
    mask.boundsMax = glm::min((hi + 1) * mask.cellVoxels, n) - 1;

    // 6. Margin.
    const std::vector<float> toBody = distanceTo(filled, grid, params.threads);
    const auto m2 = static_cast<float>(params.marginMm * params.marginMm);
    for (std::size_t c = 0; c < toBody.size(); ++c) mask.inside[c] = toBody[c] <= m2;

    // Cells on the far faces may hold fewer voxels than cellVoxels.
    const auto cellSpan = [&](int a, int c) { return std::min(mask.cellVoxels[a], n[a] - c * mask.cellVoxels[a]); };
    for (int z = 0; z < grid.n.z; ++z)
        for (int y = 0; y < grid.n.y; ++y)
            for (int x = 0; x < grid.n.x; ++x)
                if (!mask.inside[grid.index(x, y, z)])
                    mask.outsideVoxels += std::int64_t{cellSpan(0, x)} * cellSpan(1, y) * cellSpan(2, z);
    return mask;
}

std::vector<std::uint8_t> voxelMask(const BodyMask& mask) {
    const glm::ivec3 n = mask.dimensions;
    std::vector<std::uint8_t> out(static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) *
                                  static_cast<std::size_t>(n.z));
    std::size_t v = 0;
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j) {
            const std::uint8_t* cellRow = mask.inside.data() + (static_cast<std::size_t>(k / mask.cellVoxels.z) *
                                                                    static_cast<std::size_t>(mask.cells.y) +
                                                                static_cast<std::size_t>(j / mask.cellVoxels.y)) *
                                                                   static_cast<std::size_t>(mask.cells.x);
            for (int i = 0; i < n.x; ++i) out[v++] = cellRow[i / mask.cellVoxels.x];
        }
    return out;
}

}  // namespace volfocus
