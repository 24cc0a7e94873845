/// @file io/SurfaceExport.h
/// @brief Surface meshes of a packed bed for CFD meshers and renderers (docs/cli.md,
/// *export*): the pellets' surface from their true shapes at their poses, or the fluid
/// region around them, with the contacts treated so that a mesher never meets a
/// zero-width gap.
///
/// Every pellet is rebuilt as an OpenVDB level set at an export voxel size of its own
/// (not the packing lattice's staircase): its shape is sampled with 4 x 4 x 4 points per
/// voxel in its body frame, meshed at half coverage, posed and turned into a level set;
/// the level sets are united and meshed with OpenVDB's volumeToMesh. This header does not
/// include OpenVDB.
#pragma once

#include <vdbpack/Types.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vdbpack {

struct Bed;
struct PelletRecord;

/// What `vdbpack export` writes.
enum class ExportWhat {
    Pellets, ///< the surface of the pellets (united), with the bridges when asked for
    Fluid,   ///< the fluid region: the container's inside between z0 and z1 minus the solid
};

/// How the contacts are treated.
enum class ContactTreatment {
    None,    ///< the surfaces as they are (touching pellets are united at their contact)
    Bridges, ///< a cylinder of bridgeRatio x d_pv across each contact, united with the solid
    Gaps,    ///< each pellet flattened near each of its contacts so that the surfaces are gap apart
    Shrink,  ///< every pellet shrunk by shrink (mm) normal to its surface
};

/// @return "none", "bridges", "gaps", "shrink"
const char* toString(ContactTreatment t);

struct ExportOptions {
    ExportWhat what = ExportWhat::Pellets;
    ContactTreatment contacts = ContactTreatment::None;
    double voxelSize = 0;       ///< export voxel (mm); 0 = the smallest pellet width / 40
    double adaptivity = 0;      ///< volumeToMesh adaptivity in [0, 1] (0: uniform quads)
    double bridgeRatio = 0.1;   ///< bridge diameter over the smaller d_pv of the pair
    double gap = 0;             ///< mm: surfaces apart at a contact with Gaps; 0 = 2 export voxels
    double shrink = 0;          ///< mm: the shrink of Shrink; 0 = one export voxel
    double tolerance = 0;       ///< mm: surfaces within this are in contact; 0 = the bed's packing voxel
    double z0 = 0;              ///< fluid: the inlet plane (mm); below 0 an empty section replaces the base
    double z1 = 0;              ///< fluid: the outlet plane (mm); 0 = the top of the highest pellet
};

/// A contact found between two pellets (ids of pellets.csv) or a pellet and the container.
struct ExportContact {
    int a = 0;                         ///< pellet id
    int b = 0;                         ///< pellet id, or 0 for the container (wall, base, tube)
    Vec3d point = Vec3d::Zero();       ///< mm: where the two surfaces come closest
    Vec3d normal = Vec3d::UnitZ();     ///< unit, from a towards b
};

/// A triangle mesh with named parts (one surface, its triangles grouped by part).
struct PartMesh {
    struct Part {
        std::string name;
        std::vector<std::array<uint32_t, 3>> triangles; ///< indices into points, outward
    };
    std::vector<Vec3d> points; ///< mm
    std::vector<Part> parts;

    size_t triangleCount() const;
};

/// What an export did, for the user and for the tests.
struct ExportReport {
    double voxelSize = 0;               ///< export voxel used (mm)
    std::vector<ExportContact> contacts;
    long pelletPelletContacts = 0;
    long pelletWallContacts = 0;
    long bridges = 0;                   ///< bridges added (Bridges), = contacts
    double pelletVolume = 0;            ///< mm^3: the pellets' analytic volumes, summed
    double solidVolumeUntreated = 0;    ///< mm^3: the united pellets' level set (overlaps once)
    double solidVolumeTreated = 0;      ///< mm^3: the same after the treatment (bridges united, shrink)
    double regionVolume = 0;            ///< mm^3, fluid only: the region between z0 and z1 (container inside)
    double fluidVolume = 0;             ///< mm^3, fluid only: the fluid region as meshed
    double z0 = 0, z1 = 0;              ///< fluid only: the planes used (mm)
    double meshVolume = 0;              ///< mm^3: the signed volume of the mesh written
    size_t triangles = 0;
    size_t weldedTriangles = 0;         ///< triangles dropped because two of their vertices had one position
    std::vector<std::string> notes;     ///< warnings worth a line each
    std::vector<std::pair<std::string, double>> stageSeconds; ///< wall time of each stage, in order
};

/// The surface of the bed @a bed (shapes, container) with the pellets @a pellets at their
/// poses (pellet kinds by name).
/// @throws ExportError naming the option or the pellet: an unknown kind, an export voxel
///         too coarse for the smallest pellet (under 8 voxels across) or a bridge under
///         2 voxels across, a fluid export of a container that is not a column or a box,
///         z1 not above z0, no pellets
PartMesh exportSurface(const Bed& bed, const std::vector<PelletRecord>& pellets, const ExportOptions& options,
                       ExportReport& report);

/// The edges of a mesh: closed when every edge has exactly two triangles, which use it
/// in opposite directions.
struct MeshCheck {
    size_t boundaryEdges = 0;    ///< edges of one triangle only
    size_t nonManifoldEdges = 0; ///< edges of three or more triangles
    size_t misorientedEdges = 0; ///< edges whose two triangles use it in the same direction
    double volume = 0;           ///< signed volume (mm^3), > 0 for outward triangles
    bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0 && misorientedEdges == 0; }
};
MeshCheck checkMesh(const PartMesh& mesh);

/// Write @a mesh to @a path by its extension: .stl (binary STL through assimp; a mesh of
/// several parts as ASCII STL with one `solid NAME` per part, the form snappyHexMesh and
/// cfMesh read), .obj (one group per part, through assimp), .ply (binary, through assimp;
/// one part only). Atomic: an existing file is replaced only once the new one is complete.
/// @throws ExportError for an unknown extension or a .ply of several parts; IoError naming
///         the file when it cannot be written
void writePartMesh(const std::string& path, const PartMesh& mesh);

/// The check writePartMesh() makes of @a path before it writes: call it before the work.
/// @param severalParts  the mesh will have named parts (a fluid region)
/// @throws ExportError for an unknown extension or a .ply of several parts
void checkMeshPath(const std::string& path, bool severalParts);

} // namespace vdbpack
