/// @file io/SurfaceMesh.cpp
/// @brief exportSurface()'s mesh (io/SurfaceExportSteps.h): the solid's surface, or the fluid
/// region (the container's inside between two heights minus the solid) with each face in
/// the part it lies on; volumeToMesh's vertices moved onto the level, coincident vertices
/// merged, the triangles turned outward; and checkMesh().
#include "io/SurfaceExportSteps.h"

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace vdbpack {

namespace detail {

namespace {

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

/// Triangles of a volumeToMesh soup (quads split along one diagonal).
void appendTriangles(const Soup& soup, std::vector<std::array<uint32_t, 3>>& out)
{
    for (const Vec3I& t : soup.triangles) out.push_back({t[0], t[1], t[2]});
    for (const Vec4I& q : soup.quads) {
        out.push_back({q[0], q[1], q[2]});
        out.push_back({q[0], q[2], q[3]});
    }
}

} // namespace

double signedVolume(const std::vector<Vec3d>& pts, const std::vector<std::array<uint32_t, 3>>& tris)
{
    double v = 0;
    for (const auto& t : tris) v += pts[t[0]].dot(pts[t[1]].cross(pts[t[2]]));
    return v / 6.0;
}

void meshSolid(const FloatGrid& solid, double h, const ExportOptions& opt, Soup& soup, PartMesh& mesh)
{
    openvdb::tools::volumeToMesh(solid, soup.points, soup.triangles, soup.quads, 0.0, opt.adaptivity);
    projectOntoLevel(solid, h, soup.points);
    mesh.parts.push_back({"pellets", {}});
    appendTriangles(soup, mesh.parts[0].triangles);
}

void meshFluidRegion(const FloatGrid& solid, const std::vector<Posed>& posed, const ContainerSdf& box, double h,
                     float band, const ExportOptions& opt, ExportReport& report, Soup& soup, PartMesh& mesh)
{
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
    FloatGrid::Ptr solidCopy = solid.deepCopy();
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
    openvdb::tools::GridSampler<FloatGrid, openvdb::tools::BoxSampler> sampler(solid);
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

void finishMesh(const Soup& soup, PartMesh& mesh, ExportReport& report)
{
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
}

} // namespace detail

MeshCheck checkMesh(const PartMesh& mesh)
{
    MeshCheck m;
    // Directed edges (from, to) as sorted keys: a run of equal keys is one directed edge
    // and its count; the reverse edge is found by binary search.
    std::vector<uint64_t> keys;
    keys.reserve(3 * mesh.triangleCount());
    for (const PartMesh::Part& p : mesh.parts) {
        m.volume += detail::signedVolume(mesh.points, p.triangles);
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
