/// @file io/SurfaceLevelSets.cpp
/// @brief exportSurface()'s level sets (io/SurfaceExportSteps.h): each kind's surface in its
/// body frame, each pellet's level set at its pose, level sets from signed distance
/// functions, the container's signed distances, and unions.
#include "io/SurfaceExportSteps.h"

#include <vdbpack/Error.h>

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <tbb/parallel_for.h>

namespace vdbpack::detail {

namespace {

/// Samples per voxel edge of the body-frame coverage.
constexpr int SUB = 4;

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

} // namespace

openvdb::math::Transform::Ptr worldTransform(double h) { return openvdb::math::Transform::createLinearTransform(h); }

Coord toIndex(const Vec3d& p, double h, int pad, int sign)
{
    auto f = [&](double v) { return int(sign < 0 ? std::floor(v / h) - pad : std::ceil(v / h) + pad); };
    return Coord(f(p.x()), f(p.y()), f(p.z()));
}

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

std::map<const PelletKind*, FloatGrid::Ptr> bodyLevelSets(const std::vector<PelletRecord>& pellets,
                                                          const std::map<std::string, const PelletKind*>& kinds, double h,
                                                          float band, std::vector<const PelletKind*>& kindOf)
{
    std::map<const PelletKind*, FloatGrid::Ptr> bodies;
    kindOf.assign(pellets.size(), nullptr);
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
    return bodies;
}

std::vector<Posed> posedLevelSets(const std::vector<PelletRecord>& pellets, const std::vector<const PelletKind*>& kindOf,
                                  const std::map<const PelletKind*, FloatGrid::Ptr>& bodies, double h, float band)
{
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
    return posed;
}

FloatGrid::Ptr unite(const std::vector<FloatGrid::Ptr>& grids, double h, float band)
{
    FloatGrid::Ptr u = FloatGrid::create(float(band * h));
    u->setTransform(worldTransform(h));
    u->setGridClass(openvdb::GRID_LEVEL_SET);
    for (const FloatGrid::Ptr& g : grids) {
        FloatGrid::Ptr c = g->deepCopy();
        openvdb::tools::csgUnion(*u, *c);
    }
    return u;
}

} // namespace vdbpack::detail
