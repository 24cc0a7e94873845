/// @file io/SurfaceExportSteps.h
/// @brief The steps of exportSurface() (private to src/io; docs/cli.md, *export*), in
/// their order: the pellets' level sets (SurfaceLevelSets.cpp), their contacts with each
/// other and the container (SurfaceContacts.cpp), the contacts' treatment
/// (SurfaceTreatment.cpp), and the mesh of the solid or of the fluid region around it
/// (SurfaceMesh.cpp). Every level set is on the export voxel h (mm), world positions in
/// mm. Includes OpenVDB: for those files alone.
#pragma once

#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/SurfaceExport.h>

#include <openvdb/openvdb.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace vdbpack::detail {

using openvdb::Coord;
using openvdb::FloatGrid;
using openvdb::Vec3I;
using openvdb::Vec3s;
using openvdb::Vec4I;

/// A polygon soup in world coordinates (mm), as volumeToMesh and meshToLevelSet use it.
struct Soup {
    std::vector<Vec3s> points;
    std::vector<Vec3I> triangles;
    std::vector<Vec4I> quads;
};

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

/// One posed pellet: its level set and what the contacts need.
struct Posed {
    const PelletRecord* rec = nullptr;
    const PelletKind* kind = nullptr;
    FloatGrid::Ptr ls;
    double radius = 0; ///< bounding radius (mm)
};

/// Who touches whom: per pellet (index into the posed pellets), its neighbours and the
/// container parts (ContainerSdf::part) it touches.
struct ContactGraph {
    std::vector<std::vector<size_t>> neighbours;
    std::vector<std::vector<size_t>> wallParts;
};

// ---- Level sets (SurfaceLevelSets.cpp)

/// The linear transform of voxel size @a h (mm).
openvdb::math::Transform::Ptr worldTransform(double h);
/// The index box corner of @a p padded by @a pad voxels: below it (@a sign < 0) or above it.
Coord toIndex(const Vec3d& p, double h, int pad, int sign);
/// Fill a level set (negative inside) from a signed distance function over an index box:
/// band voxels get their value, the inside is flood-filled (the band must be closed
/// within the box). The result does not depend on the thread count.
FloatGrid::Ptr levelSetFromSdf(double h, float band, const Coord& lo, const Coord& hi,
                               const std::function<double(const Vec3d&)>& sdf);
/// The container of @a bed as signed distances (Other for a mesh vessel).
ContainerSdf containerSdf(const Bed& bed);
/// Each pellet's kind (from @a kinds by name; the only kind for a row without one), and
/// each kind's surface made a level set once in its body frame, of band @a band voxels.
/// @throws ExportError naming a pellet whose kind the bed file does not define
std::map<const PelletKind*, FloatGrid::Ptr> bodyLevelSets(const std::vector<PelletRecord>& pellets,
                                                          const std::map<std::string, const PelletKind*>& kinds, double h,
                                                          float band, std::vector<const PelletKind*>& kindOf);
/// Every pellet's level set: its kind's body-frame level set sampled at the world voxels
/// around its pose (a rigid motion keeps distances, so the sampled field is the posed
/// pellet's signed distance).
std::vector<Posed> posedLevelSets(const std::vector<PelletRecord>& pellets, const std::vector<const PelletKind*>& kindOf,
                                  const std::map<const PelletKind*, FloatGrid::Ptr>& bodies, double h, float band);
/// The union of @a grids (copies; the grids stay as they are), in their order.
FloatGrid::Ptr unite(const std::vector<FloatGrid::Ptr>& grids, double h, float band);

// ---- Contacts (SurfaceContacts.cpp)

/// Pellet pairs whose surfaces come within @a tol (mm) of each other, and pellets within
/// @a tol of a part of a column or box container: each added to report.contacts (point,
/// normal) and counted; returns who touches whom.
ContactGraph findContacts(const std::vector<Posed>& posed, const ContainerSdf& box, double h, double tol,
                          const ExportOptions& opt, ExportReport& report);

// ---- Treatment (SurfaceTreatment.cpp)

/// The solid with the contacts treated as @a opt.contacts asks: every pellet shrunk by
/// @a shrink, flattened to @a gap from its neighbours and walls, or bridged at each
/// contact of report.contacts; the untreated @a solid when none.
FloatGrid::Ptr treatContacts(FloatGrid::Ptr solid, const std::vector<Posed>& posed, const ContactGraph& graph,
                             const ContainerSdf& box, double h, float band, double tol, double gap, double shrink,
                             const ExportOptions& opt, ExportReport& report);

// ---- The mesh (SurfaceMesh.cpp)

/// The mesh of the solid's surface, as one part "pellets", into @a soup and @a mesh.
void meshSolid(const FloatGrid& solid, double h, const ExportOptions& opt, Soup& soup, PartMesh& mesh);
/// The fluid region (the container's inside between opt.z0 and opt.z1, or the top of the
/// pellets, minus the solid) meshed, each face in the part of the surface it lies on:
/// inlet, outlet, wall, pellets, tubes.
/// @throws ExportError when z1 does not lie above z0 by more than 2 voxels
void meshFluidRegion(const FloatGrid& solid, const std::vector<Posed>& posed, const ContainerSdf& box, double h,
                     float band, const ExportOptions& opt, ExportReport& report, Soup& soup, PartMesh& mesh);
/// The mesh's vertices from @a soup, those at one position merged (and the triangles this
/// leaves with a vertex twice dropped), the triangles turned outward; its volume and
/// triangle count in @a report.
void finishMesh(const Soup& soup, PartMesh& mesh, ExportReport& report);
/// Signed volume of a closed triangle mesh (mm^3; positive when its triangles face outward).
double signedVolume(const std::vector<Vec3d>& pts, const std::vector<std::array<uint32_t, 3>>& tris);

} // namespace vdbpack::detail
