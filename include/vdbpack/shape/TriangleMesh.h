/// @file shape/TriangleMesh.h
/// @brief Closed triangle meshes: loading through assimp with validation, integral
/// properties by the divergence theorem, binary/ascii STL output and a cylinder generator.
///
/// A mesh vdbpack accepts is closed (watertight: every edge is shared by exactly two
/// triangles) and consistently oriented (the two triangles of an edge traverse it in
/// opposite directions). loadMesh() welds vertices by exact position before checking,
/// because STL stores every triangle with its own three vertices, and turns inside-out
/// meshes (negative signed volume) the right way out. All lengths are in mm.
#pragma once

#include <vdbpack/Types.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vdbpack {

/// An indexed triangle mesh; triangles are counter-clockwise seen from outside.
struct TriangleMesh {
    std::vector<Vec3d> points;                       ///< vertex positions (mm)
    std::vector<std::array<uint32_t, 3>> triangles;  ///< vertex indices into @c points
    /// Vertices that weldVertices() merged into another one within its tolerance although
    /// their positions were not exactly equal (a seam written a rounding error apart).
    size_t weldedNear = 0;
    /// Holes closeHoles() filled, and the area (mm^2) of the patches it put in them.
    size_t holesClosed = 0;
    double holePatchArea = 0;

    /// @return the axis-aligned box (mm) of the vertices; a zero box for an empty mesh
    Bounds bounds() const;
};

/// Integral properties of the solid a closed mesh bounds.
struct MeshProperties {
    double volume = 0;                 ///< signed volume (mm^3), > 0 for outward triangles
    double area = 0;                   ///< surface area (mm^2)
    Vec3d centroid = Vec3d::Zero();    ///< centre of mass of the solid, uniform density (mm)
    /// Second central moment of the solid divided by its volume,
    /// C = (1/V) integral (x - centroid)(x - centroid)^T dV (mm^2); its eigenvectors are
    /// the principal axes of inertia.
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// Read a mesh file with assimp, merge all its meshes (with their node transforms
/// applied), weld vertices that lie within WELD_TOLERANCE of the mesh's size of each other
/// (counted in TriangleMesh::weldedNear when not exactly equal), drop degenerate
/// triangles, validate the surface and orient it outwards.
/// @param path       mesh file (STL ascii/binary, OBJ, PLY, ... anything assimp reads)
/// @param unitScale  multiplies the file's coordinates to give mm (e.g. 1000 for metres), > 0
/// @return a closed, consistently and outward oriented mesh (mm)
/// @throws MeshError naming the file when it is missing, unreadable, empty, not closed,
///         not manifold, inconsistently oriented or of (near) zero volume
/// @param closeHoles holes up to this size (mm, the largest distance between two of a
///                   hole's boundary vertices) are closed (closeHoles()); 0: none
TriangleMesh loadMesh(const std::string& path, double unitScale = 1.0, double closeHoles = 0.0);

/// Close the holes of a welded mesh: every loop of edges that belong to one triangle only
/// becomes a patch (a triangle for a loop of three edges, else a fan about the loop's
/// centroid), oriented as its neighbours. Counts them in @c mesh.holesClosed and their
/// area in @c mesh.holePatchArea. A mesh without such edges is left as it is.
/// @param maxSize the largest hole closed (mm across, > 0)
/// @param name    the file name used in error messages
/// @throws MeshError naming @a name, the hole's size and place when a hole is larger
///         than @a maxSize (nothing is closed then)
void closeHoles(TriangleMesh& mesh, double maxSize, const std::string& name);

/// Relative tolerance of loadMesh()'s weld: vertices closer than this times the diagonal
/// of the mesh's bounding box are one vertex (1e-6: 17 nm on a 10 mm pellet; a seam
/// written with sin(2 pi) for 0 is 1e-15 apart, float rounding of an STL 1e-7).
constexpr double WELD_TOLERANCE = 1e-6;

/// Merge vertices with exactly equal positions and, with @a relativeTolerance > 0, those
/// within that fraction of the bounding-box diagonal of another one (each vertex, in
/// lexicographic order of position, joins the first kept vertex within reach, so the
/// result does not depend on the file's vertex order beyond exact ties); drop triangles
/// that then use one vertex twice. Unreferenced points are removed.
/// @return the vertices merged within the tolerance that were not exactly equal (also
///         added to @c mesh.weldedNear)
size_t weldVertices(TriangleMesh& mesh, double relativeTolerance = 0.0);

/// Check that @a mesh is non-empty, closed, manifold, consistently oriented and has a
/// volume that is not (near) zero, and flip every triangle when the mesh is inside-out.
/// Call it on a welded mesh (see weldVertices()).
/// @param mesh  the mesh to check; reoriented in place when its signed volume is negative
/// @param name  the file name used in error messages
/// @throws MeshError with a message naming @a name and what is wrong
void validateMesh(TriangleMesh& mesh, const std::string& name);

/// Volume, area, centroid and second moments by the divergence theorem (sum of the
/// signed tetrahedra spanned by each triangle and a reference point). Exact for the
/// polyhedron; meaningful for closed meshes only.
MeshProperties meshProperties(const TriangleMesh& mesh);

/// The body axes of a solid from its central second moment @a covariance
/// (MeshProperties::covariance): a rotation whose columns are the body x, y and z axes in
/// the mesh's frame, along its principal axes of inertia.
/// - Body z is the principal axis whose second moment differs most from the other two:
///   the axis of a cylinder, a ring or an extrudate, long or flat.
/// - Body x is the other principal axis nearest the mesh's axis after the one nearest
///   body z (in x, y, z order, cyclically). Each axis points to the positive side of its
///   nearest mesh axis, and y = z x x.
/// - Moments equal within PRINCIPAL_TOLERANCE of the largest are one: in such a plane
///   body x is that mesh axis projected on it, and when all three are equal (a sphere, a
///   cube) the mesh's own axes are kept.
/// - A frame within 1e-6 of a signed permutation of the mesh's axes is that permutation
///   exactly, so that a mesh already along its axes keeps its coordinates bit for bit
///   (a float STL's rounding alone tilts a true axis by about 1e-7).
Eigen::Matrix3d principalAxes(const Eigen::Matrix3d& covariance);

/// Relative tolerance of principalAxes() for equal moments.
constexpr double PRINCIPAL_TOLERANCE = 1e-6;

/// Check that a closed mesh bounds one body: its triangles form one connected surface,
/// or several of which every one but the outermost lies inside another (a pellet with an
/// inner void, or a body within such a void), or surfaces that cross each other (shells
/// merged without a boolean union: one body only as their union, see MeshShape).
/// @param name  the file name used in error messages
/// @return the number of surfaces that cross another one (0 when none do)
/// @throws MeshError naming @a name when it holds separate bodies (their count, triangles,
///         sizes and places)
size_t checkOneBody(const TriangleMesh& mesh, const std::string& name);

/// Write @a mesh as STL (units as stored, i.e. mm).
/// @param path    output file
/// @param binary  true for binary STL (50 bytes per triangle), false for ascii
/// @throws IoError when the file cannot be written
void writeStl(const std::string& path, const TriangleMesh& mesh, bool binary);

/// A closed, outward oriented prism approximating a solid cylinder: axis along z,
/// centred on the origin, regular polygon cross-section with a vertex on +x, fan caps
/// around a centre vertex.
/// @param diameter  circumscribed diameter of the polygon (mm), > 0
/// @param height    height along z (mm), > 0
/// @param segments  number of polygon sides, >= 3
/// @throws GeometryError for invalid parameters
TriangleMesh makeCylinderMesh(double diameter, double height, int segments);

/// A closed, outward oriented trilobe extrudate: axis along z, centred on the origin,
/// cross-section three touching circles of diameter @a lobeDiameter (centres on a circle
/// of radius lobeDiameter / sqrt(3), the first on +x) united with the triangle through
/// their centres; each lobe arc is a polyline of @a arcSegments pieces. This is the
/// outline of vdbpack::LobedExtrudate(3, lobeDiameter, length).
/// @param lobeDiameter  diameter of one lobe (mm), > 0
/// @param length        length along z (mm), > 0
/// @param arcSegments   pieces per 300-degree lobe arc, >= 3
/// @throws GeometryError for invalid parameters
TriangleMesh makeTrilobeMesh(double lobeDiameter, double length, int arcSegments);

} // namespace vdbpack
