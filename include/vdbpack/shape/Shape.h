/// @file shape/Shape.h
/// @brief The pellet shape interface: geometry figures, the line classifier that the
/// voxeliser samples, and the hook through which a shape may decide a whole pose's
/// lattice columns itself (latticeColumns()).
///
/// Body frame: origin at the centre of mass (COM); the axis of cylinders, rings,
/// multi-hole cylinders and extrudates along body z. All lengths in mm.
#pragma once

#include <vdbpack/Types.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace vdbpack {

/// A parameter interval [t0, t1] along a line.
using Interval = std::pair<double, double>;

/// The lattice lines of one pose, in the frame of the pose: world axes, origin at the COM
/// (mm). Column (a, b) is the vertical line through x(a), y(b), sampled at z(c0 + k) for
/// k = 0 .. n-1; indices are relative to the voxel that holds the COM.
struct PosedLattice {
    Eigen::Matrix3d bodyFromWorld = Eigen::Matrix3d::Identity();  ///< the pose's rotation, inverted
    double h = 1;                       ///< lattice edge (mm)
    Vec3d frac = Vec3d::Zero();         ///< COM minus the centre of the voxel holding it (mm)
    int32_t a0 = 0, a1 = -1;            ///< columns a0 .. a1 along x (inclusive) that may be asked for
    int32_t b0 = 0, b1 = -1;            ///< columns b0 .. b1 along y (inclusive)
    int32_t c0 = 0;                     ///< index of the first sample of every column
    int32_t n = 0;                      ///< samples per column

    /// @return the x (mm) of the columns a, the y of the columns b, the z of the samples c
    double x(int32_t a) const { return double(a) * h - frac.x(); }
    double y(int32_t b) const { return double(b) * h - frac.y(); }
    double z(int32_t c) const { return double(c) * h - frac.z(); }
};

/// The inside runs of the columns of one PosedLattice. Made per pose by
/// Shape::latticeColumns(); it may keep scratch between calls, so use it on one thread.
class LatticeColumns {
public:
    virtual ~LatticeColumns() = default;
    /// Append to @a runs the inclusive runs [k0, k1] of the samples k (0 <= k < n) of
    /// column (a, b), a0 <= a <= a1, b0 <= b <= b1, that lie inside the body, in
    /// increasing order, disjoint and not adjacent.
    virtual void insideRuns(int32_t a, int32_t b, std::vector<Span>& runs) = 0;
};

class Shape;
using ShapePtr = std::shared_ptr<const Shape>;

/// A rigid pellet shape. Implementations are immutable and safe to share between threads.
class Shape {
public:
    virtual ~Shape() = default;

    /// @return short kind name: "sphere", "cylinder", "ring", "multihole", "trilobe",
    ///         "quadrilobe" or "mesh"
    virtual std::string kind() const = 0;
    /// @return a one-line human-readable description with dimensions in mm
    virtual std::string describe() const = 0;

    /// @return volume in mm^3 (analytic, or exact for the mesh)
    virtual double volume() const = 0;
    /// @return surface area in mm^2, holes' surfaces included
    virtual double surfaceArea() const = 0;
    /// @return the largest distance (mm) of any point of the body from its COM
    virtual double boundingRadius() const = 0;
    /// @return the smallest outer extent of the body (mm), e.g. min(d, h) for a
    ///         cylinder; used to refuse voxel sizes that resolve a pellet too coarsely
    virtual double minWidth() const = 0;

    /// @return the half-extents (mm) along the world axes of a box about the COM that holds
    ///         the whole body turned by @a worldFromBody. The voxeliser skips the lattice
    ///         columns outside it. The default is the bounding sphere's (boundingRadius()
    ///         on every axis); a shape with a tighter analytic box overrides it.
    virtual Vec3d worldHalfExtents(const Eigen::Matrix3d& worldFromBody) const;

    /// @return true when the body-frame point p (mm) lies inside the solid
    virtual bool contains(const Vec3d& pBody) const = 0;

    /// Classify the sample points p_k = origin + (t0 + k dt) dir, k = 0 .. n-1, of a line
    /// given in the body frame (dir a unit vector, t0 and dt in mm) and append to @a runs
    /// the inclusive runs [k0, k1] of consecutive inside samples, in increasing order.
    /// The voxeliser samples it through latticeColumns() unless a shape overrides that;
    /// it must agree with contains() at every sample.
    virtual void insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt,
                            int n, std::vector<Span>& runs) const = 0;

    /// The columns of one pose, as the voxeliser asks for them (PosedColumns). The default
    /// samples insideRuns() along each column: from bodyFromWorld (x(a), y(b), z(c0)) in
    /// the direction bodyFromWorld e_z, t0 = 0, dt = h. A shape that has a cheaper way to
    /// classify a whole pose (a mesh) overrides it; it must give the samples the same
    /// solid that contains() describes. It may be called from many threads at once; what
    /// it returns is for the calling thread.
    virtual std::unique_ptr<LatticeColumns> latticeColumns(const PosedLattice& lattice) const;

    /// @return the pellet's outer shape with its holes filled (the outer cylinder of a
    ///         ring or multi-hole cylinder) in the same body frame, or null when the
    ///         shape is its own envelope (solid shapes, meshes)
    virtual ShapePtr envelope() const { return nullptr; }
    /// @return volume of the envelope in mm^3: envelope()->volume(), else volume()
    double envelopeVolume() const;

    /// @return volume-equivalent sphere diameter d_pv = (6 V / pi)^(1/3), mm
    double dpv() const;
    /// @return surface-volume (Sauter) diameter d_ps = 6 V / S, mm
    double dps() const;
};

/// Helper for analytic shapes: convert sorted, disjoint parameter intervals (mm) where the
/// line is inside the body into runs of sample indices k with t0 + k dt inside, 0 <= k < n.
void runsFromIntervals(const std::vector<Interval>& intervals, double t0, double dt, int n,
                       std::vector<Span>& runs);

} // namespace vdbpack
