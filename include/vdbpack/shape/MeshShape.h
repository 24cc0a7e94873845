/// @file shape/MeshShape.h
/// @brief A pellet given by a closed triangle mesh (STL ascii/binary, OBJ, PLY, anything
/// assimp reads).
///
/// Volume, surface and centre of mass come from the mesh itself (divergence theorem).
/// The body frame is the mesh's own frame translated so that the COM is at the origin
/// (no rotation is applied).
/// The solid is the mesh's own polyhedron, by crossing parity: a point is inside when the
/// line through it along z (body z for contains() and insideRuns(), world z for the
/// voxeliser) crosses the mesh an odd number of times at or below it. The crossings are
/// decided exactly (x and y in a fixed point as fine as a double, 128-bit edge tests,
/// shape/MeshCrossings.h); a line through an edge or a vertex is decided as a line moved
/// by an infinitesimal amount, so that it always crosses a closed mesh an even number of
/// times, and a point on a face is inside on one side of the face only (e.g. the lattice
/// points of an axis-aligned box [lo, hi] are those in [lo, hi) along x and y).
/// contains() and insideRuns() agree sample by sample; the voxeliser (latticeColumns())
/// decides each pose in its own frame, so it agrees with contains() except for points
/// within rounding (about 1e-15 of the pellet's size) of the surface.
/// Precondition: the mesh is closed (every edge shared by exactly two triangles) and
/// consistently oriented; open meshes are refused with a MeshError.
/// Thread safety: immutable after construction; every method may be called from any
/// thread at the same time (latticeColumns() keeps the last pose per thread).
#pragma once

#include <vdbpack/shape/Shape.h>

#include <memory>
#include <string>

namespace vdbpack {

class MeshShape final : public Shape {
public:
    /// Read and check a mesh file.
    /// @param path       mesh file (anything assimp reads)
    /// @param unitScale  multiplies the file's coordinates to give mm (e.g. 1000 for m)
    /// @throws MeshError naming the file when it is missing, unreadable, empty, not
    ///         closed, inconsistently oriented or has (near) zero volume
    explicit MeshShape(const std::string& path, double unitScale = 1.0);
    /// As MeshShape(path, unitScale). @a sampleSize sized the level set that was the
    /// solid before crossing parity, and has no effect.
    [[deprecated("the sample size has no effect: the solid is the mesh itself; call MeshShape(path, unitScale)")]]
    MeshShape(const std::string& path, double unitScale, double sampleSize);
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
    /// @return number of triangles read
    size_t triangleCount() const;

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

} // namespace vdbpack
