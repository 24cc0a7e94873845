/// @file io/SurfaceExport.cpp
/// @brief Level sets of the posed pellets, their contacts and treatments, the fluid region,
/// and the mesh that volumeToMesh makes of them (docs/cli.md, *export*).
#include <vdbpack/io/SurfaceExport.h>

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/VdbFile.h>

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

namespace vdbpack {

const char* toString(ContactTreatment t)
{
    switch (t) {
    case ContactTreatment::None: return "none";
    case ContactTreatment::Bridges: return "bridges";
    case ContactTreatment::Gaps: return "gaps";
    case ContactTreatment::Shrink: return "shrink";
    }
    return "?";
}

size_t PartMesh::triangleCount() const
{
    size_t n = 0;
    for (const Part& p : parts) n += p.triangles.size();
    return n;
}

namespace {

using openvdb::FloatGrid;
using openvdb::Coord;
using openvdb::Vec3s;
using openvdb::Vec3I;
using openvdb::Vec4I;

/// Samples per voxel edge of the body-frame coverage.
constexpr int SUB = 4;
/// Narrow band of every level set, in voxels each side (widened for shrink and gaps).
constexpr float BASE_BAND = 3.0f;

/// A polygon soup in world coordinates (mm), as volumeToMesh and meshToLevelSet use it.
struct Soup {
    std::vector<Vec3s> points;
    std::vector<Vec3I> triangles;
    std::vector<Vec4I> quads;
};

/// The shape's surface in its body frame: the shape sampled SUB^3 times per voxel, and
/// meshed where half of a voxel is inside (so the surface lies between the samples, not on
/// the voxel faces).
Soup bodySurface(const Shape& shape, double h)
{
    const double R = shape.boundingRadius();
    const int n = int(std::ceil(R / h)) + 2; // voxels -n .. n-1 along each axis, centres at i h
    const int side = 2 * n;
    std::vector<uint16_t> count(size_t(side) * side * side, 0);
    tbb::parallel_for(0, side, [&](int a) {
        std::vector<Span> runs;
        for (int b = 0; b < side; ++b)
            for (int sa = 0; sa < SUB; ++sa)
                for (int sb = 0; sb < SUB; ++sb) {
                    const double x = (a - n - 0.5 + (sa + 0.5) / SUB) * h;
                    const double y = (b - n - 0.5 + (sb + 0.5) / SUB) * h;
                    runs.clear();
                    shape.insideRuns(Vec3d(x, y, 0), Vec3d::UnitZ(), (-n - 0.5 + 0.5 / SUB) * h, h / SUB, side * SUB, runs);
                    uint16_t* col = &count[(size_t(a) * side + b) * side];
                    for (const Span& s : runs)
                        for (int k = s.z0; k <= s.z1; ++k) ++col[k / SUB];
                }
    });
    FloatGrid::Ptr g = FloatGrid::create(0.5f);
    g->setTransform(openvdb::math::Transform::createLinearTransform(h));
    auto acc = g->getAccessor();
    const float full = float(SUB * SUB * SUB);
    for (int a = 0; a < side; ++a)
        for (int b = 0; b < side; ++b)
            for (int c = 0; c < side; ++c) {
                const uint16_t k = count[(size_t(a) * side + b) * side + c];
                if (k > 0) acc.setValue(Coord(a - n, b - n, c - n), 0.5f - float(k) / full);
            }
    Soup soup;
    openvdb::tools::volumeToMesh(*g, soup.points, soup.triangles, soup.quads, 0.0, 0.0);
    // volumeToMesh puts each vertex at the mean of its cell's edge crossings, which lies
    // inside a convex surface (this soup held 0.38 % less than a sphere 40 voxels across):
    // move every vertex onto the true surface, by bisection along the field's gradient.
    openvdb::tools::GridSampler<FloatGrid, openvdb::tools::BoxSampler> field(*g);
    tbb::parallel_for(size_t(0), soup.points.size(), [&](size_t v) {
        const Vec3d p(soup.points[v].x(), soup.points[v].y(), soup.points[v].z());
        auto f = [&](const Vec3d& x) { return double(field.wsSample(openvdb::Vec3d(x.x(), x.y(), x.z()))); };
        Vec3d d(f(p + Vec3d(0.5 * h, 0, 0)) - f(p - Vec3d(0.5 * h, 0, 0)), f(p + Vec3d(0, 0.5 * h, 0)) - f(p - Vec3d(0, 0.5 * h, 0)),
                f(p + Vec3d(0, 0, 0.5 * h)) - f(p - Vec3d(0, 0, 0.5 * h)));
        if (d.norm() == 0) return;
        d.normalize(); // outwards: the field grows outside
        double lo = -h, hi = h; // inside at lo, outside at hi
        if (!shape.contains(p + lo * d) || shape.contains(p + hi * d)) return;
        for (int it = 0; it < 24; ++it) {
            const double mid = 0.5 * (lo + hi);
            (shape.contains(p + mid * d) ? lo : hi) = mid;
        }
        const Vec3d q = p + 0.5 * (lo + hi) * d;
        soup.points[v] = Vec3s(float(q.x()), float(q.y()), float(q.z()));
    });
    return soup;
}

/// Move the vertices of a mesh of @a grid's zero level onto that level (two Newton steps
/// along the gradient, at most half a voxel), sampled triquadratically: volumeToMesh puts
/// its vertices on the trilinear level, which lies inside a convex surface (a sphere 40
/// voxels across: -0.50 % of its volume without this step, -0.35 % with it).
void projectOntoLevel(const FloatGrid& grid, double h, std::vector<Vec3s>& points)
{
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size()), [&](const tbb::blocked_range<size_t>& r) {
        // The sampler keeps a reference to the accessor: it must outlive it.
        const FloatGrid::ConstAccessor acc = grid.getConstAccessor();
        openvdb::tools::GridSampler<FloatGrid::ConstAccessor, openvdb::tools::QuadraticSampler> field(acc, grid.transform());
        auto f = [&](const Vec3d& x) { return double(field.wsSample(openvdb::Vec3d(x.x(), x.y(), x.z()))); };
        for (size_t v = r.begin(); v < r.end(); ++v) {
            const Vec3d p0(points[v].x(), points[v].y(), points[v].z());
            Vec3d p = p0;
            for (int it = 0; it < 2; ++it) {
                const Vec3d g(f(p + Vec3d(0.5 * h, 0, 0)) - f(p - Vec3d(0.5 * h, 0, 0)),
                              f(p + Vec3d(0, 0.5 * h, 0)) - f(p - Vec3d(0, 0.5 * h, 0)),
                              f(p + Vec3d(0, 0, 0.5 * h)) - f(p - Vec3d(0, 0, 0.5 * h)));
                const double g2 = g.squaredNorm() / (h * h);
                if (g2 < 0.25) break; // no clear gradient (a kink between two surfaces): leave it
                p -= f(p) * (g / h) / g2;
            }
            const Vec3d d = p - p0;
            if (d.norm() > 0.5 * h) p = p0 + d * (0.5 * h / d.norm());
            points[v] = Vec3s(float(p.x()), float(p.y()), float(p.z()));
        }
    });
}

openvdb::math::Transform::Ptr worldTransform(double h) { return openvdb::math::Transform::createLinearTransform(h); }

/// Fill a level set (negative inside) from a signed distance function over an index box:
/// band voxels get their value, the inside is flood-filled (the band must be closed
/// within the box).
FloatGrid::Ptr levelSetFromSdf(double h, float band, const Coord& lo, const Coord& hi,
                               const std::function<double(const Vec3d&)>& sdf)
{
    FloatGrid::Ptr g = FloatGrid::create(float(band * h));
    g->setTransform(worldTransform(h));
    g->setGridClass(openvdb::GRID_LEVEL_SET);
    const double bw = band * h;
    // Slabs of x in parallel, each into its own grid, merged in order (the result does not
    // depend on the thread count: the slabs do not overlap).
    const int nx = hi.x() - lo.x() + 1;
    std::vector<FloatGrid::Ptr> slabs(size_t(std::max(nx, 0)));
    tbb::parallel_for(0, nx, [&](int a) {
        FloatGrid::Ptr s = FloatGrid::create(float(bw));
        auto acc = s->getAccessor();
        const int i = lo.x() + a;
        for (int j = lo.y(); j <= hi.y(); ++j)
            for (int k = lo.z(); k <= hi.z(); ++k) {
                const double d = sdf(Vec3d(i * h, j * h, k * h));
                if (std::abs(d) < bw) acc.setValue(Coord(i, j, k), float(d));
            }
        slabs[size_t(a)] = s;
    });
    for (auto& s : slabs) g->tree().merge(s->tree());
    openvdb::tools::signedFloodFill(g->tree());
    return g;
}

/// The container's surfaces near a point: signed distance to each part of the container's
/// solid (positive in the interior), with the part's name. Column (with tubes) and box only.
struct ContainerSdf {
    enum Kind { Column, Box, Other } kind = Other;
    double radius = 0, sx = 0, sy = 0;
    std::vector<Tube> tubes;

    /// Parts: 0 = wall (outer wall), 1 = base, 2 + t = tube t.
    size_t partCount() const { return 2 + tubes.size(); }
    double part(size_t p, const Vec3d& x) const
    {
        if (p == 0) {
            if (kind == Column) return radius - std::hypot(x.x(), x.y());
            return std::min(0.5 * sx - std::abs(x.x()), 0.5 * sy - std::abs(x.y()));
        }
        if (p == 1) return x.z();
        const Tube& t = tubes[p - 2];
        return std::hypot(x.x() - t.x, x.y() - t.y) - 0.5 * t.diameter;
    }
    /// Outward normal of the container's interior at part @a p near @a x (towards the solid).
    Vec3d towardsSolid(size_t p, const Vec3d& x) const
    {
        if (p == 0) {
            if (kind == Column) {
                const double r = std::hypot(x.x(), x.y());
                return r > 0 ? Vec3d(x.x() / r, x.y() / r, 0) : Vec3d::UnitX();
            }
            const double dx = 0.5 * sx - std::abs(x.x()), dy = 0.5 * sy - std::abs(x.y());
            return dx < dy ? Vec3d(x.x() < 0 ? -1 : 1, 0, 0) : Vec3d(0, x.y() < 0 ? -1 : 1, 0);
        }
        if (p == 1) return -Vec3d::UnitZ();
        const Tube& t = tubes[p - 2];
        Vec3d d(t.x - x.x(), t.y - x.y(), 0);
        const double n = d.norm();
        return n > 0 ? Vec3d(d / n) : Vec3d::UnitX();
    }
    /// The lateral signed distance of the fluid region (negative inside): wall and tubes.
    double lateral(double x, double y) const
    {
        double d = -part(0, Vec3d(x, y, 0));
        for (size_t t = 0; t < tubes.size(); ++t) d = std::max(d, -part(2 + t, Vec3d(x, y, 0)));
        return d;
    }
};

ContainerSdf containerSdf(const Bed& bed)
{
    ContainerSdf c;
    const GeometrySpec& s = bed.containerSpec;
    if (s.type == "column") {
        c.kind = ContainerSdf::Column;
        c.radius = 0.5 * s.number("inner_diameter");
        c.tubes = s.tubes;
    } else if (s.type == "box") {
        c.kind = ContainerSdf::Box;
        c.sx = s.number("size_x");
        c.sy = s.number("size_y");
    }
    return c;
}

/// One posed pellet: its level set and what the contacts need.
struct Posed {
    const PelletRecord* rec = nullptr;
    const PelletKind* kind = nullptr;
    FloatGrid::Ptr ls;
    double radius = 0; ///< bounding radius (mm)
};

/// Central-difference gradient of a level set at index @a c.
Vec3d gradientAt(const FloatGrid& g, const Coord& c)
{
    auto acc = g.getConstAccessor();
    auto v = [&](int dx, int dy, int dz) { return double(acc.getValue(c.offsetBy(dx, dy, dz))); };
    return Vec3d(v(1, 0, 0) - v(-1, 0, 0), v(0, 1, 0) - v(0, -1, 0), v(0, 0, 1) - v(0, 0, -1));
}

/// Where two surfaces come within @a tol of each other: over the band voxels of @a a,
/// score(x) = max(phi_a, other(x)) is least at the contact; the contact point is the
/// centroid of the voxels within a quarter voxel of that least score (a single voxel would
/// wander along a tangent plane, where the score is flat). False when the least score
/// exceeds tol / 2.
template <typename Other>
bool findContact(const FloatGrid& a, double h, double tol, Other&& other, Vec3d& where)
{
    double best = INFINITY;
    for (auto it = a.cbeginValueOn(); it; ++it)
        if (*it <= 0.5 * tol) best = std::min(best, std::max(double(*it), other(it.getCoord())));
    if (!(best <= 0.5 * tol)) return false;
    Vec3d sum = Vec3d::Zero();
    double n = 0;
    for (auto it = a.cbeginValueOn(); it; ++it) {
        if (*it > best + 0.25 * h) continue;
        const Coord c = it.getCoord();
        if (std::max(double(*it), other(c)) <= best + 0.25 * h) {
            sum += Vec3d(c.x(), c.y(), c.z());
            ++n;
        }
    }
    where = sum / n * h;
    return true;
}

/// Signed distance of a capped cylinder (centre @a c, unit axis @a n, radius r, half length l).
double cappedCylinder(const Vec3d& p, const Vec3d& c, const Vec3d& n, double r, double l)
{
    const Vec3d d = p - c;
    const double ax = d.dot(n);
    const double rad = (d - ax * n).norm();
    const double qx = rad - r, qy = std::abs(ax) - l;
    return std::min(std::max(qx, qy), 0.0) + std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
}

Coord toIndex(const Vec3d& p, double h, int pad, int sign)
{
    auto f = [&](double v) { return int(sign < 0 ? std::floor(v / h) - pad : std::ceil(v / h) + pad); };
    return Coord(f(p.x()), f(p.y()), f(p.z()));
}

/// Triangles of a volumeToMesh soup (quads split along one diagonal).
void appendTriangles(const Soup& soup, std::vector<std::array<uint32_t, 3>>& out)
{
    for (const Vec3I& t : soup.triangles) out.push_back({t[0], t[1], t[2]});
    for (const Vec4I& q : soup.quads) {
        out.push_back({q[0], q[1], q[2]});
        out.push_back({q[0], q[2], q[3]});
    }
}

double signedVolume(const std::vector<Vec3d>& pts, const std::vector<std::array<uint32_t, 3>>& tris)
{
    double v = 0;
    for (const auto& t : tris) v += pts[t[0]].dot(pts[t[1]].cross(pts[t[2]]));
    return v / 6.0;
}

} // namespace

PartMesh exportSurface(const Bed& bed, const std::vector<PelletRecord>& pellets, const ExportOptions& opt,
                       ExportReport& report)
{
    initOpenVdb();
    report = ExportReport();
    auto clock = std::chrono::steady_clock::now();
    auto stage = [&](const char* name) {
        const auto now = std::chrono::steady_clock::now();
        report.stageSeconds.push_back({name, std::chrono::duration<double>(now - clock).count()});
        clock = now;
    };
    if (pellets.empty()) throw ExportError("the bed has no pellets: nothing to export");

    // Kinds by name, the export voxel and the checks that need it.
    std::map<std::string, const PelletKind*> kinds;
    double minWidth = INFINITY, minDpv = INFINITY;
    for (const PelletKind& k : bed.population.kinds) {
        kinds[k.name] = &k;
        minWidth = std::min(minWidth, k.shape->minWidth());
        minDpv = std::min(minDpv, k.shape->dpv());
    }
    const double h = opt.voxelSize > 0 ? opt.voxelSize : minWidth / 40.0;
    report.voxelSize = h;
    if (minWidth / h < 8.0)
        throw ExportError("--voxel-size " + formatNumber(h, 4) + " mm is too coarse for the smallest pellet (" + formatNumber(minWidth, 4) +
                          " mm across: " + formatNumber(minWidth / h, 4) + " voxels; at least 8 are needed, 40 give a surface within "
                          "about 0.5 % of its volume): use at most " + formatNumber(minWidth / 8.0, 4) + " mm");
    if (!(opt.adaptivity >= 0 && opt.adaptivity <= 1))
        throw ExportError("--adaptivity must lie in [0, 1], got " + formatNumber(opt.adaptivity, 4));
    const double tol = opt.tolerance > 0 ? opt.tolerance : bed.voxelSize;
    const double gap = opt.gap > 0 ? opt.gap : 2 * h;
    const double shrink = opt.shrink > 0 ? opt.shrink : h;
    if (opt.contacts == ContactTreatment::Bridges) {
        if (!(opt.bridgeRatio > 0 && opt.bridgeRatio < 1))
            throw ExportError("--bridge-ratio must lie in (0, 1), got " + formatNumber(opt.bridgeRatio, 4));
        if (opt.bridgeRatio * minDpv < 2 * h)
            throw ExportError("--bridge-ratio " + formatNumber(opt.bridgeRatio, 4) + " gives bridges of " + formatNumber(opt.bridgeRatio * minDpv, 4) +
                              " mm, under 2 export voxels (" + formatNumber(2 * h, 4) + " mm): raise --bridge-ratio or lower --voxel-size");
    }
    const ContainerSdf box = containerSdf(bed);
    if (opt.what == ExportWhat::Fluid && box.kind == ContainerSdf::Other)
        throw ExportError("--what fluid needs a column or a box container, the bed's is a \"" + bed.containerSpec.type +
                          "\": export --what pellets and subtract them from the vessel in the mesher");

    // The band must hold the distances the treatment reads: the gap around a neighbour,
    // the shrink, the contact tolerance.
    float band = BASE_BAND;
    if (opt.contacts == ContactTreatment::Shrink) band += float(shrink / h);
    if (opt.contacts == ContactTreatment::Gaps) band += float(gap / h);
    band = std::max(band, float(tol / h) + 2.0f);

    // 1. Every pellet's level set: its kind's surface made a level set once in the body
    //    frame, then sampled at the world voxels around the pose (a rigid motion keeps
    //    distances, so the sampled field is the posed pellet's signed distance).
    std::map<const PelletKind*, FloatGrid::Ptr> bodies;
    std::vector<const PelletKind*> kindOf(pellets.size());
    for (size_t n = 0; n < pellets.size(); ++n) {
        const PelletRecord& r = pellets[n];
        auto it = kinds.find(r.kind);
        if (it == kinds.end()) {
            if (kinds.size() == 1 && r.kind.empty()) it = kinds.begin();
            else throw ExportError("pellet " + std::to_string(r.id) + " is of kind \"" + r.kind + "\", which the bed file does not define");
        }
        kindOf[n] = it->second;
        if (!bodies.count(it->second)) {
            // (Half the export voxel here halves the volume error, -0.35 % to -0.17 % for a
            // sphere 40 voxels across, at three times the cost of this stage.)
            const Soup body = bodySurface(*it->second->shape, h);
            bodies[it->second] = openvdb::tools::meshToLevelSet<FloatGrid>(*worldTransform(h), body.points, body.triangles,
                                                                           body.quads, band + 2.0f);
        }
    }
    stage("body surfaces");
    const double bw = band * h;
    std::vector<Posed> posed(pellets.size());
    tbb::parallel_for(size_t(0), pellets.size(), [&](size_t n) {
        const PelletRecord& r = pellets[n];
        Posed& p = posed[n];
        p.rec = &r;
        p.kind = kindOf[n];
        p.radius = p.kind->shape->boundingRadius();
        const FloatGrid& body = *bodies.at(p.kind);
        const FloatGrid::ConstAccessor bodyAcc = body.getConstAccessor(); // outlives the sampler, which refers to it
        openvdb::tools::GridSampler<FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sample(bodyAcc, body.transform());
        const Eigen::Matrix3d toBody = r.pose.rotation.conjugate().toRotationMatrix();
        const Vec3d reach = Vec3d::Constant(p.radius + bw);
        const Coord lo = toIndex(r.pose.com - reach, h, 1, -1), hi = toIndex(r.pose.com + reach, h, 1, 1);
        p.ls = FloatGrid::create(float(bw));
        p.ls->setTransform(worldTransform(h));
        p.ls->setGridClass(openvdb::GRID_LEVEL_SET);
        auto acc = p.ls->getAccessor();
        for (int i = lo.x(); i <= hi.x(); ++i)
            for (int j = lo.y(); j <= hi.y(); ++j)
                for (int k = lo.z(); k <= hi.z(); ++k) {
                    const Vec3d b = toBody * (Vec3d(i * h, j * h, k * h) - r.pose.com);
                    const double v = sample.wsSample(openvdb::Vec3d(b.x(), b.y(), b.z()));
                    if (std::abs(v) < bw) acc.setValue(Coord(i, j, k), float(v));
                }
        openvdb::tools::signedFloodFill(p.ls->tree());
    });
    for (const Posed& p : posed) report.pelletVolume += p.kind->shape->volume();
    stage("level sets");

    // 2. Contacts: pellet pairs whose bounding spheres come within the tolerance, and each
    //    pellet against each part of the container.
    std::vector<std::pair<size_t, size_t>> pairs;
    for (size_t a = 0; a < posed.size(); ++a)
        for (size_t b = a + 1; b < posed.size(); ++b)
            if ((posed[a].rec->pose.com - posed[b].rec->pose.com).norm() <= posed[a].radius + posed[b].radius + tol)
                pairs.push_back({a, b});
    struct Found {
        bool hit = false;
        Vec3d at = Vec3d::Zero();
    };
    std::vector<Found> pairHits(pairs.size());
    tbb::parallel_for(size_t(0), pairs.size(), [&](size_t n) {
        Found& f = pairHits[n];
        auto acc = posed[pairs[n].second].ls->getConstAccessor();
        f.hit = findContact(*posed[pairs[n].first].ls, h, tol, [&](const Coord& c) { return double(acc.getValue(c)); }, f.at);
    });
    std::vector<std::vector<size_t>> neighbours(posed.size());
    for (size_t n = 0; n < pairs.size(); ++n) {
        if (!pairHits[n].hit) continue;
        const Posed& A = posed[pairs[n].first];
        const Posed& B = posed[pairs[n].second];
        ExportContact c;
        c.a = A.rec->id;
        c.b = B.rec->id;
        c.point = pairHits[n].at;
        const Coord w(int(std::lround(c.point.x() / h)), int(std::lround(c.point.y() / h)), int(std::lround(c.point.z() / h)));
        Vec3d nrm = gradientAt(*A.ls, w) - gradientAt(*B.ls, w);
        if (nrm.norm() < 1e-9) nrm = B.rec->pose.com - A.rec->pose.com;
        c.normal = nrm.normalized();
        report.contacts.push_back(c);
        neighbours[pairs[n].first].push_back(pairs[n].second);
        neighbours[pairs[n].second].push_back(pairs[n].first);
        ++report.pelletPelletContacts;
    }
    // Container parts a pellet touches (index into box parts), for contacts and gaps.
    std::vector<std::vector<size_t>> wallParts(posed.size());
    if (box.kind != ContainerSdf::Other) {
        std::vector<std::vector<std::pair<size_t, Vec3d>>> hits(posed.size());
        tbb::parallel_for(size_t(0), posed.size(), [&](size_t n) {
            for (size_t part = 0; part < box.partCount(); ++part) {
                // A fluid region that starts below the base (an empty entry section) has no
                // base: a bridge to it would hang as a stub in the entry section.
                if (part == 1 && opt.what == ExportWhat::Fluid && opt.z0 < 0) continue;
                // Distances to a part change by at most the distance moved: a pellet whose
                // centre lies farther than its bounding radius and the tolerance cannot touch it.
                if (box.part(part, posed[n].rec->pose.com) > posed[n].radius + tol) continue;
                Vec3d where;
                auto wall = [&](const Coord& c) { return box.part(part, Vec3d(c.x() * h, c.y() * h, c.z() * h)); };
                if (findContact(*posed[n].ls, h, tol, wall, where)) hits[n].push_back({part, where});
            }
        });
        for (size_t n = 0; n < posed.size(); ++n)
            for (const auto& [part, w] : hits[n]) {
                ExportContact c;
                c.a = posed[n].rec->id;
                c.b = 0;
                c.point = w;
                c.normal = box.towardsSolid(part, c.point);
                report.contacts.push_back(c);
                wallParts[n].push_back(part);
                ++report.pelletWallContacts;
            }
    } else {
        report.notes.push_back("contacts with the container are not looked for: its walls are a mesh (only columns and boxes are)");
    }

    stage("contacts");

    // 3. The untreated solid: the pellets united.
    auto unite = [&](const std::vector<FloatGrid::Ptr>& grids) {
        FloatGrid::Ptr u = FloatGrid::create(float(band * h));
        u->setTransform(worldTransform(h));
        u->setGridClass(openvdb::GRID_LEVEL_SET);
        for (const FloatGrid::Ptr& g : grids) {
            FloatGrid::Ptr c = g->deepCopy();
            openvdb::tools::csgUnion(*u, *c);
        }
        return u;
    };
    std::vector<FloatGrid::Ptr> grids;
    for (const Posed& p : posed) grids.push_back(p.ls);
    FloatGrid::Ptr solid = unite(grids);
    report.solidVolumeUntreated = openvdb::tools::levelSetVolume(*solid);
    stage("union");

    // 4. The treatment.
    if (opt.contacts == ContactTreatment::Shrink || opt.contacts == ContactTreatment::Gaps) {
        std::vector<FloatGrid::Ptr> treated(posed.size());
        tbb::parallel_for(size_t(0), posed.size(), [&](size_t n) {
            FloatGrid::Ptr g = posed[n].ls->deepCopy();
            if (opt.contacts == ContactTreatment::Shrink) {
                for (auto it = g->beginValueOn(); it; ++it) it.setValue(*it + float(shrink));
            } else {
                // Each pellet gives up what lies within gap / 2 of a neighbour (both sides:
                // the surfaces end gap apart) and within gap of a wall it touches.
                for (size_t m : neighbours[n]) {
                    auto acc = posed[m].ls->getConstAccessor();
                    for (auto it = g->beginValueOn(); it; ++it)
                        it.setValue(std::max(*it, float(0.5 * gap) - acc.getValue(it.getCoord())));
                }
                for (size_t part : wallParts[n])
                    for (auto it = g->beginValueOn(); it; ++it) {
                        const Coord c = it.getCoord();
                        it.setValue(std::max(double(*it), gap - box.part(part, Vec3d(c.x() * h, c.y() * h, c.z() * h))));
                    }
            }
            treated[n] = g;
        });
        solid = unite(treated);
    } else if (opt.contacts == ContactTreatment::Bridges) {
        // Each bridge a level set of its own (in parallel), united among themselves in
        // contact order, then with the solid once.
        std::vector<FloatGrid::Ptr> bridges(report.contacts.size());
        std::map<int, double> dpvOf;
        for (const Posed& p : posed) dpvOf[p.rec->id] = p.kind->shape->dpv();
        tbb::parallel_for(size_t(0), report.contacts.size(), [&](size_t n) {
            const ExportContact& c = report.contacts[n];
            const double dpv = c.b == 0 ? dpvOf.at(c.a) : std::min(dpvOf.at(c.a), dpvOf.at(c.b));
            const double r = 0.5 * opt.bridgeRatio * dpv;
            const double l = r + tol; // half length: well into both surfaces
            const double reach = std::hypot(r, l);
            const Vec3d lo = c.point - Vec3d::Constant(reach), hi = c.point + Vec3d::Constant(reach);
            bridges[n] = levelSetFromSdf(h, band, toIndex(lo, h, int(band) + 1, -1), toIndex(hi, h, int(band) + 1, 1),
                                         [&](const Vec3d& p) { return cappedCylinder(p, c.point, c.normal, r, l); });
        });
        if (!bridges.empty()) {
            FloatGrid::Ptr all = unite(bridges);
            openvdb::tools::csgUnion(*solid, *all);
        }
        report.bridges = long(bridges.size());
    }
    report.solidVolumeTreated = openvdb::tools::levelSetVolume(*solid);
    stage("treatment");

    // 5. What is meshed: the solid, or the fluid region around it.
    PartMesh mesh;
    Soup soup;
    if (opt.what == ExportWhat::Pellets) {
        openvdb::tools::volumeToMesh(*solid, soup.points, soup.triangles, soup.quads, 0.0, opt.adaptivity);
        projectOntoLevel(*solid, h, soup.points);
        mesh.parts.push_back({"pellets", {}});
        appendTriangles(soup, mesh.parts[0].triangles);
    } else {
        double top = 0;
        for (const Posed& p : posed) top = std::max(top, p.rec->pose.com.z() + p.radius);
        const double z0 = opt.z0, z1 = opt.z1 > 0 ? opt.z1 : top;
        report.z0 = z0;
        report.z1 = z1;
        if (!(z1 > z0 + 2 * h))
            throw ExportError("--z1 (" + formatNumber(z1, 4) + " mm) must lie above --z0 (" + formatNumber(z0, 4) + " mm) by more than 2 export voxels");
        const double R = box.kind == ContainerSdf::Column ? box.radius : 0.5 * std::hypot(box.sx, box.sy);
        auto regionSdf = [&](const Vec3d& p) { return std::max({box.lateral(p.x(), p.y()), z0 - p.z(), p.z() - z1}); };
        FloatGrid::Ptr region = levelSetFromSdf(h, band, toIndex(Vec3d(-R, -R, z0), h, int(band) + 1, -1),
                                                toIndex(Vec3d(R, R, z1), h, int(band) + 1, 1), regionSdf);
        report.regionVolume = openvdb::tools::levelSetVolume(*region);
        FloatGrid::Ptr solidCopy = solid->deepCopy();
        openvdb::tools::csgDifference(*region, *solidCopy);
        report.fluidVolume = openvdb::tools::levelSetVolume(*region);
        openvdb::tools::volumeToMesh(*region, soup.points, soup.triangles, soup.quads, 0.0, opt.adaptivity);
        projectOntoLevel(*region, h, soup.points);
        // Each face goes to the surface it lies on: the nearest of the planes, the walls and
        // the solid.
        std::vector<std::array<uint32_t, 3>> tris;
        appendTriangles(soup, tris);
        std::vector<std::string> names = {"inlet", "outlet", "wall", "pellets"};
        if (!box.tubes.empty()) names.push_back("tubes");
        for (const std::string& n : names) mesh.parts.push_back({n, {}});
        openvdb::tools::GridSampler<FloatGrid, openvdb::tools::BoxSampler> sampler(*solid);
        std::vector<int> owner(tris.size());
        tbb::parallel_for(size_t(0), tris.size(), [&](size_t t) {
            Vec3d c = Vec3d::Zero();
            for (uint32_t v : tris[t]) c += Vec3d(soup.points[v].x(), soup.points[v].y(), soup.points[v].z());
            c /= 3.0;
            double d[5] = {std::abs(c.z() - z0), std::abs(c.z() - z1), std::abs(box.part(0, c)),
                           std::abs(double(sampler.wsSample(openvdb::Vec3d(c.x(), c.y(), c.z())))), INFINITY};
            for (size_t k = 0; k < box.tubes.size(); ++k) d[4] = std::min(d[4], std::abs(box.part(2 + k, c)));
            owner[t] = int(std::min_element(d, d + names.size()) - d);
        });
        for (size_t t = 0; t < tris.size(); ++t) mesh.parts[size_t(owner[t])].triangles.push_back(tris[t]);
        mesh.parts.erase(std::remove_if(mesh.parts.begin(), mesh.parts.end(), [](const PartMesh::Part& p) { return p.triangles.empty(); }),
                         mesh.parts.end());
    }
    stage("mesh");
    mesh.points.reserve(soup.points.size());
    for (const Vec3s& p : soup.points) mesh.points.emplace_back(p.x(), p.y(), p.z());
    // Vertices at one position (volumeToMesh's seams, and vertices that the projection
    // brought together at a sharp edge) are merged, as every STL reader does, and the
    // triangles that this leaves with a vertex twice are dropped, so that the check below
    // sees the surface that a reader will.
    {
        std::vector<uint32_t> order(mesh.points.size());
        for (uint32_t v = 0; v < order.size(); ++v) order[v] = v;
        auto less = [&](uint32_t a, uint32_t b) {
            const Vec3d &p = mesh.points[a], &q = mesh.points[b];
            return p.x() < q.x() || (p.x() == q.x() && (p.y() < q.y() || (p.y() == q.y() && (p.z() < q.z() || (p.z() == q.z() && a < b)))));
        };
        std::sort(order.begin(), order.end(), less);
        std::vector<uint32_t> to(mesh.points.size());
        std::vector<Vec3d> kept;
        for (size_t n = 0; n < order.size(); ++n) {
            if (n == 0 || mesh.points[order[n]] != mesh.points[order[n - 1]]) kept.push_back(mesh.points[order[n]]);
            to[order[n]] = uint32_t(kept.size() - 1);
        }
        size_t dropped = 0;
        for (PartMesh::Part& part : mesh.parts) {
            std::vector<std::array<uint32_t, 3>> tris;
            tris.reserve(part.triangles.size());
            for (const auto& t : part.triangles) {
                const std::array<uint32_t, 3> w{to[t[0]], to[t[1]], to[t[2]]};
                if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) ++dropped;
                else tris.push_back(w);
            }
            part.triangles.swap(tris);
        }
        mesh.points.swap(kept);
        report.weldedTriangles = dropped;
    }
    // Outward triangles: flip all when the surface came out inside-out.
    double vol = 0;
    for (const PartMesh::Part& p : mesh.parts) vol += signedVolume(mesh.points, p.triangles);
    if (vol < 0) {
        for (PartMesh::Part& p : mesh.parts)
            for (auto& t : p.triangles) std::swap(t[1], t[2]);
        vol = -vol;
    }
    report.meshVolume = vol;
    report.triangles = mesh.triangleCount();
    return mesh;
}

MeshCheck checkMesh(const PartMesh& mesh)
{
    MeshCheck m;
    // Directed edges (from, to) as sorted keys: a run of equal keys is one directed edge
    // and its count; the reverse edge is found by binary search.
    std::vector<uint64_t> keys;
    keys.reserve(3 * mesh.triangleCount());
    for (const PartMesh::Part& p : mesh.parts) {
        m.volume += signedVolume(mesh.points, p.triangles);
        for (const auto& t : p.triangles)
            for (int e = 0; e < 3; ++e) keys.push_back((uint64_t(t[size_t(e)]) << 32) | t[size_t((e + 1) % 3)]);
    }
    std::sort(keys.begin(), keys.end());
    auto count = [&](uint64_t k) {
        const auto r = std::equal_range(keys.begin(), keys.end(), k);
        return size_t(r.second - r.first);
    };
    for (size_t i = 0; i < keys.size();) {
        size_t j = i;
        while (j < keys.size() && keys[j] == keys[i]) ++j;
        const size_t n = j - i;
        const uint32_t a = uint32_t(keys[i] >> 32), b = uint32_t(keys[i] & 0xffffffffu);
        const size_t back = count((uint64_t(b) << 32) | a);
        i = j;
        if (a > b && back > 0) continue; // each undirected edge once, from its smaller end
        const size_t uses = n + back;
        if (uses == 1) ++m.boundaryEdges;
        else if (uses > 2) ++m.nonManifoldEdges;
        else if (n == 2 || back == 2) ++m.misorientedEdges;
    }
    return m;
}

} // namespace vdbpack
