/// @file io/SurfaceContacts.cpp
/// @brief exportSurface()'s contacts (io/SurfaceExportSteps.h): where two pellets' surfaces,
/// or a pellet's and a part of the container's, come within the contact tolerance.
#include "io/SurfaceExportSteps.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <utility>

namespace vdbpack::detail {

namespace {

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

} // namespace

ContactGraph findContacts(const std::vector<Posed>& posed, const ContainerSdf& box, double h, double tol,
                          const ExportOptions& opt, ExportReport& report)
{
    // Pellet pairs whose bounding spheres come within the tolerance, and each pellet
    // against each part of the container.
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
    ContactGraph graph;
    graph.neighbours.resize(posed.size());
    graph.wallParts.resize(posed.size());
    std::vector<std::vector<size_t>>& neighbours = graph.neighbours;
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
    std::vector<std::vector<size_t>>& wallParts = graph.wallParts;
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
    return graph;
}

} // namespace vdbpack::detail
