/// @file shape/MeshShape.h
/// @brief A pellet given by a closed triangle mesh (STL ascii/binary, OBJ, PLY, anything
/// assimp reads).
///
/// Volume, surface and centre of mass come from the mesh itself (divergence theorem).
/// The body frame has its origin at the COM and, by default (MeshAxes::Principal), its
/// axes along the principal axes of inertia, body z along the one whose moment differs
/// most from the other two (principalAxes(): a cylinder's or a ring's axis, so that the
/// tilt figures mean what they mean for the analytic shapes); MeshAxes::File keeps the
/// file's axes. fileCentroid() and bodyAxes() give the frame in the file's coordinates.
/// A file that holds separate bodies is refused (checkOneBody()); one whose closed
/// surfaces cross each other (shells merged without a boolean union) is their union: the
/// mesh becomes a level set at 1/400 of its bounding-box diagonal (at most h/6 of a
/// lattice h) and that a mesh again, which then stands for the file's mesh everywhere
/// (volume, contains(), the poses), said in describe().
/// The solid is the mesh's own polyhedron, by crossing parity: a point is inside when the
/// line through it along z (body z for contains() and insideRuns(), world z for the
/// voxeliser) crosses the mesh an odd number of times at or below it. The crossings are
/// decided exactly (x and y in a fixed point as fine as a double, 128-bit edge tests,
/// shape/MeshCrossings.h); a line through an edge or a vertex is decided as a line moved
/// by an infinitesimal amount, so that it always crosses a closed mesh an even number of
/// times, and a point on a face is inside on one side of the face only (e.g. the lattice
/// points of an axis-aligned box [lo, hi] are those in [lo, hi) along x and y).
/// contains() and insideRuns() agree sample by sample, and always use the file's mesh.
/// The voxeliser (latticeColumns()) decides each pose in its own frame from the pose
/// mesh: the file's mesh, where it agrees with contains() except for points within
/// rounding (about 1e-15 of the pellet's size) of the surface; or, when the shape was
/// made for a lattice and the file's mesh has more triangles than that lattice resolves,
/// a resampled mesh whose size depends on the voxel size and not on the file's triangle
/// count (see Resampling below), so that a pose costs the same for 2 thousand or a
/// million triangles.
///
/// Resampling (MeshShape(path, unitScale, voxelSize) with voxelSize h > 0): the file's
/// mesh, in the body frame, becomes a level set at h / RESAMPLE_FINENESS
/// (openvdb::tools::meshToLevelSet), and that an adaptive closed mesh again
/// (tools::volumeToMesh, adaptivity RESAMPLE_ADAPTIVITY: flat and gently curved parts
/// merge up to a leaf node, 8 fine voxels). The adaptive polygons are chords, a little
/// inside the surface: the iso-surface is moved out once by the volume the first mesh
/// lacks over its area. The poses use the resampled mesh only when
/// - the file's mesh has more than twice the fewest triangles the resampling can give
///   (2 per leaf node of the surface: 2 area / (8 h / RESAMPLE_FINENESS)^2), and the
///   fine grid is not too large (area / fine^2 <= 5e7);
/// - the resampled mesh is closed and has at most half the file's triangles;
/// - its volume is within RESAMPLE_MAX_VOLUME_ERROR of the file's mesh (relative).
/// Otherwise the poses use the file's mesh, and describe() says why. The resampling is
/// decided once, at construction, the same on any number of threads.
/// Precondition: the mesh is closed (every edge shared by exactly two triangles) and
/// consistently oriented; open meshes are refused with a MeshError.
/// Thread safety: immutable after construction; every method may be called from any
/// thread at the same time (latticeColumns() keeps the last pose per thread).
#pragma once

#include <vdbpack/shape/Shape.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <memory>
#include <string>

namespace vdbpack {

/// The axes of a mesh pellet's body frame.
enum class MeshAxes {
    Principal,  ///< the principal axes of inertia (principalAxes())
    File,       ///< the file's own axes
};

class MeshShape final : public Shape {
public:
    /// Read and check a mesh file.
    /// @param path       mesh file (anything assimp reads)
    /// @param unitScale  multiplies the file's coordinates to give mm (e.g. 1000 for m)
    /// @throws MeshError naming the file when it is missing, unreadable, empty, not
    ///         closed, inconsistently oriented or has (near) zero volume
    explicit MeshShape(const std::string& path, double unitScale = 1.0);
    /// As MeshShape(path, unitScale), for a lattice of @a voxelSize mm per voxel: the
    /// poses use a resampled mesh when the file's mesh has more triangles than that
    /// lattice resolves (see Resampling above). @a voxelSize <= 0: the file's mesh.
    /// @a closeHoles > 0: holes up to that size (mm across) are closed (loadMesh()).
    /// @a axes: the body frame's axes (the one-argument form uses the principal axes too).
    MeshShape(const std::string& path, double unitScale, double voxelSize, double closeHoles = 0.0,
              MeshAxes axes = MeshAxes::Principal);
    ~MeshShape() override;

    std::string kind() const override { return "mesh"; }
    std::string describe() const override;
    double volume() const override;
    double surfaceArea() const override;
    /// @return the largest distance (mm) of a mesh vertex from the COM
    double boundingRadius() const override;
    /// @return the smallest of six widths (mm) of the vertex set: its extents along the
    ///         body x, y, z axes and along the three principal axes of inertia (an upper
    ///         bound on the true minimal width; min(d, h) for a cylinder mesh)
    double minWidth() const override;
    bool contains(const Vec3d& p) const override;
    void insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt, int n,
                    std::vector<Span>& runs) const override;
    /// The mesh at a pose (shape/PosedMesh.h): the first few columns asked for decided
    /// alone, from the triangles near their lines, then every column at once, each
    /// triangle stepped over the column centres of its box. The last pose of each thread
    /// is kept for the next call with the same lattice.
    std::unique_ptr<LatticeColumns> latticeColumns(const PosedLattice& lattice) const override;

    /// @return the file the mesh came from
    const std::string& path() const;
    /// @return the COM of the mesh in the file's own frame, after unit scaling (mm)
    Vec3d fileCentroid() const;
    /// @return the body frame's x, y and z axes (columns) in the file's frame: a file
    ///         point f is the body point bodyAxes()^T (f - fileCentroid())
    Eigen::Matrix3d bodyAxes() const;
    /// @return the axes the body frame was asked to follow
    MeshAxes axes() const;
    /// @return the moments of inertia per unit mass about the body x, y and z axes
    ///         through the COM (mm^2)
    Vec3d inertiaPerMass() const;
    /// @return number of triangles read (after welding)
    size_t triangleCount() const;
    /// @return vertices of the file welded to a neighbour within WELD_TOLERANCE of the
    ///         mesh's size although not exactly equal (a seam a rounding error apart)
    size_t weldedNearCount() const;
    /// @return surfaces of the file that crossed another one (their union was remeshed);
    ///         0 for a file of one body's surfaces
    size_t crossingSurfaces() const;
    /// @return a hint when the mesh's size suggests that its file is in another unit than
    ///         the unit scale makes of it (largest extent under 1 mm: metres, centimetres
    ///         or inches; over 1000 mm: micrometres), naming the unit_scale to set; else ""
    std::string unitHint() const;
    /// @return holes of the file closed with a patch (close_holes), and the patches' area (mm^2)
    size_t holesClosed() const;
    double holePatchArea() const;
    /// @return number of triangles of the mesh the poses use (triangleCount() unless
    ///         resampled())
    size_t poseTriangleCount() const;
    /// @return true when the poses use the resampled mesh
    bool resampled() const;
    /// @return the mesh the poses use (the file's or the resampled one), in the body
    ///         frame: COM at the origin, mm (the report's 3-D view draws it)
    TriangleMesh poseMesh() const;
    /// @return (V_resampled - V_file) / V_file of the resampled mesh (0 when none was
    ///         made; also set when it was made but refused for its volume)
    double resampleVolumeError() const;
    /// @return why the poses use the file's mesh although a voxel size was given
    ///         (empty when resampled() or no voxel size was given)
    const std::string& resampleNote() const;

    /// The level set of the resampling is at voxelSize / RESAMPLE_FINENESS.
    static constexpr double RESAMPLE_FINENESS = 3.0;
    /// volumeToMesh's adaptivity for the resampled mesh.
    static constexpr double RESAMPLE_ADAPTIVITY = 0.1;
    /// The largest relative volume error of a resampled mesh the poses use.
    static constexpr double RESAMPLE_MAX_VOLUME_ERROR = 0.005;

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

} // namespace vdbpack
