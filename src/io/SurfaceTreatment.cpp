/// @file io/SurfaceTreatment.cpp
/// @brief exportSurface()'s treatment of the contacts (io/SurfaceExportSteps.h), so that a
/// mesher never meets a zero-width gap: every pellet shrunk, flattened near its contacts,
/// or a bridge across each contact (docs/cli.md, *export*, --contacts).
#include "io/SurfaceExportSteps.h"

#include <openvdb/tools/Composite.h>

#include <tbb/parallel_for.h>

#include <cmath>

namespace vdbpack::detail {

namespace {

/// Signed distance of a capped cylinder (centre @a c, unit axis @a n, radius r, half length l).
double cappedCylinder(const Vec3d& p, const Vec3d& c, const Vec3d& n, double r, double l)
{
    const Vec3d d = p - c;
    const double ax = d.dot(n);
    const double rad = (d - ax * n).norm();
    const double qx = rad - r, qy = std::abs(ax) - l;
    return std::min(std::max(qx, qy), 0.0) + std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
}

} // namespace

FloatGrid::Ptr treatContacts(FloatGrid::Ptr solid, const std::vector<Posed>& posed, const ContactGraph& graph,
                             const ContainerSdf& box, double h, float band, double tol, double gap, double shrink,
                             const ExportOptions& opt, ExportReport& report)
{
    if (opt.contacts == ContactTreatment::Shrink || opt.contacts == ContactTreatment::Gaps) {
        std::vector<FloatGrid::Ptr> treated(posed.size());
        tbb::parallel_for(size_t(0), posed.size(), [&](size_t n) {
            FloatGrid::Ptr g = posed[n].ls->deepCopy();
            if (opt.contacts == ContactTreatment::Shrink) {
                for (auto it = g->beginValueOn(); it; ++it) it.setValue(*it + float(shrink));
            } else {
                // Each pellet gives up what lies within gap / 2 of a neighbour (both sides:
                // the surfaces end gap apart) and within gap of a wall it touches.
                for (size_t m : graph.neighbours[n]) {
                    auto acc = posed[m].ls->getConstAccessor();
                    for (auto it = g->beginValueOn(); it; ++it)
                        it.setValue(std::max(*it, float(0.5 * gap) - acc.getValue(it.getCoord())));
                }
                for (size_t part : graph.wallParts[n])
                    for (auto it = g->beginValueOn(); it; ++it) {
                        const Coord c = it.getCoord();
                        it.setValue(std::max(double(*it), gap - box.part(part, Vec3d(c.x() * h, c.y() * h, c.z() * h))));
                    }
            }
            treated[n] = g;
        });
        solid = unite(treated, h, band);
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
            FloatGrid::Ptr all = unite(bridges, h, band);
            openvdb::tools::csgUnion(*solid, *all);
        }
        report.bridges = long(bridges.size());
    }
    return solid;
}

} // namespace vdbpack::detail
