/// @file Types.h
/// @brief Basic value types shared by every module: world positions, poses and voxel runs.
///
/// Conventions (docs/bed-file.md, "Units and frames"):
/// - World units are millimetres; z points up; the container axis is x = y = 0 and
///   the inside of the container base is at z = 0.
/// - Index space: voxel (i, j, k) of a lattice with edge h covers
///   [i h, (i+1) h] x [j h, (j+1) h] x [k h, (k+1) h]; its centre is ((i+0.5) h, ...).
///   A voxel belongs to a body when its centre lies inside the body.
/// - A pellet's body frame has its origin at the centre of mass; cylinders, rings and
///   extrudates have their axis along body z. A pose's quaternion rotates body to world.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>

namespace vdbpack {

using Vec3d = Eigen::Vector3d;
using Quatd = Eigen::Quaterniond;

/// Position and orientation of a rigid body.
struct Pose {
    Vec3d com = Vec3d::Zero();         ///< centre of mass in world space (mm)
    Quatd rotation = Quatd::Identity(); ///< unit quaternion, rotates body to world

    /// @return the world position (mm) of a point given in the body frame (mm)
    Vec3d worldFromBody(const Vec3d& pBody) const { return com + rotation * pBody; }
    /// @return the body-frame position (mm) of a world point (mm)
    Vec3d bodyFromWorld(const Vec3d& pWorld) const { return rotation.conjugate() * (pWorld - com); }
};

/// An inclusive run [z0, z1] of consecutive indices along one lattice line.
struct Span {
    int32_t z0 = 0;
    int32_t z1 = -1;
    int32_t length() const { return z1 - z0 + 1; }
    bool operator==(const Span& o) const { return z0 == o.z0 && z1 == o.z1; }
};

/// Integer lattice coordinate (index space), kept free of OpenVDB headers.
struct Ijk {
    int32_t i = 0, j = 0, k = 0;
    bool operator==(const Ijk& o) const { return i == o.i && j == o.j && k == o.k; }
};

/// Axis-aligned box in world space (mm).
struct Bounds {
    Vec3d min = Vec3d::Zero();
    Vec3d max = Vec3d::Zero();
};

/// World coordinate (mm) of the centre of voxel index n on a lattice of edge h (mm).
inline double voxelCentre(int32_t n, double h) { return (double(n) + 0.5) * h; }

/// @return the voxel index that holds world coordinate @a x (mm): floor(x / h). A voxel n
///         holds [n h, (n + 1) h), so indexOf(voxelCentre(n, h), h) == n.
inline int32_t indexOf(double x, double h) { return int32_t(std::floor(x / h)); }

/// @return the world position (mm) of the centre of voxel @a v
inline Vec3d worldFromIndex(const Ijk& v, double h) { return Vec3d(voxelCentre(v.i, h), voxelCentre(v.j, h), voxelCentre(v.k, h)); }

/// @return the voxel that holds world point @a p (mm), indexOf() on each axis
inline Ijk indexFromWorld(const Vec3d& p, double h) { return Ijk{indexOf(p.x(), h), indexOf(p.y(), h), indexOf(p.z(), h)}; }

} // namespace vdbpack
