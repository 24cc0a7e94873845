/// @file shape/MeshLevelSet.h
/// @brief The signed-distance level set of a closed triangle mesh, shared by MeshShape
/// (pellets) and MeshVessel (containers, a layer above). This header includes OpenVDB:
/// include it only from .cpp files that need the level set.
///
/// The level set is an OpenVDB FloatGrid built once with meshToSignedDistanceField(): a
/// narrow band of signed distances (mm, negative inside) around the surface, constant
/// tiles of -interior / +exterior band width beyond it, so the sign is right everywhere.
/// Magnitudes away from the surface are then relaxed so that neighbouring values differ
/// by at most one voxel (the band expansion of meshToVolume can overestimate distances),
/// which keeps the slope bound used for skipping along lines close to 1.
/// Values between voxel centres are reconstructed trilinearly. Small grids (pellets) may
/// also be copied into a dense array over the leaves' bounding box, which the sampler
/// then reads instead of the tree (same values, several times faster).
/// The grid is immutable after construction; concurrent sampling is safe with one
/// Sampler per thread or per call. Precondition: the mesh is closed (validateMesh()).
#pragma once

#include <vdbpack/Types.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <openvdb/openvdb.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace vdbpack {
namespace detail {

class MeshLevelSet {
public:
    /// Unregistered accessor: cheap to create, for a tree that no longer changes.
    using Accessor = openvdb::tree::ValueAccessor<const openvdb::FloatTree, false>;

    /// Largest level set (voxels, about 4 bytes each plus tree overhead) vdbpack builds.
    static constexpr double MAX_VOXELS = 64.0 * 1024 * 1024;

    /// Rough voxel count of a level set of a surface of @a area (mm^2) at @a voxelSize
    /// (mm) with the given band widths (voxels, both sides together).
    static double estimateBandVoxels(double area, double voxelSize, double bandWidth)
    {
        return area / (voxelSize * voxelSize) * bandWidth;
    }

    /// @param mesh          closed, outward oriented mesh (mm)
    /// @param voxelSize     level-set voxel edge (mm), > 0
    /// @param exteriorBand  narrow-band half width outside the surface, in voxels
    /// @param interiorBand  narrow-band half width inside the surface, in voxels
    /// @param maxDense      largest number of voxels of the dense copy; 0 for none
    MeshLevelSet(const TriangleMesh& mesh, double voxelSize, double exteriorBand,
                 double interiorBand, size_t maxDense = 0);

    /// @return voxel edge (mm)
    double voxelSize() const { return mVoxelSize; }
    /// @return the grid (world units mm, value = signed distance in mm)
    const openvdb::FloatGrid& grid() const { return *mGrid; }
    /// @return wall-clock seconds the construction took
    double buildSeconds() const { return mBuildSeconds; }
    /// @return true when samples are read from a dense copy of the grid
    bool dense() const { return !mDense.empty(); }

    /// Bounds on the slope of the trilinear reconstruction along each axis
    /// (dimensionless, mm per mm): |f(p + t e_x) - f(p)| <= lipschitz().x() |t| for every
    /// p and t, measured over every pair of neighbouring grid values. Along a unit
    /// direction u the slope is at most lipschitz().dot(u.cwiseAbs()).
    const Vec3d& lipschitz() const { return mLipschitz; }

    /// A thread-private sampler of the trilinear reconstruction.
    class Sampler {
    public:
        explicit Sampler(const MeshLevelSet& ls)
            : mLs(ls), mAcc(ls.mGrid->constTree()), mInv(1.0 / ls.mVoxelSize) {}

        /// @return the trilinearly interpolated signed distance (mm) at world point p (mm)
        double operator()(const Vec3d& p)
        {
            const double x = p.x() * mInv, y = p.y() * mInv, z = p.z() * mInv;
            const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
            const openvdb::Coord ijk{int32_t(fx), int32_t(fy), int32_t(fz)};
            double c[8];  // corner (a, b, c) at index a * 4 + b * 2 + c
            if (mLs.dense()) denseCorners(ijk, c);
            else treeCorners(ijk, c);
            const double u = x - fx, v = y - fy, w = z - fz;
            const double c00 = c[0] + w * (c[1] - c[0]), c01 = c[2] + w * (c[3] - c[2]);
            const double c10 = c[4] + w * (c[5] - c[4]), c11 = c[6] + w * (c[7] - c[6]);
            const double c0 = c00 + v * (c01 - c00), c1 = c10 + v * (c11 - c10);
            return c0 + u * (c1 - c0);
        }

    private:
        void denseCorners(const openvdb::Coord& ijk, double* c) const
        {
            const int64_t i = int64_t(ijk.x()) - mLs.mDenseMin.x();
            const int64_t j = int64_t(ijk.y()) - mLs.mDenseMin.y();
            const int64_t k = int64_t(ijk.z()) - mLs.mDenseMin.z();
            const int64_t ny = mLs.mDenseDim.y(), nz = mLs.mDenseDim.z();
            if (i >= 0 && j >= 0 && k >= 0 && i + 1 < mLs.mDenseDim.x() && j + 1 < ny &&
                k + 1 < nz) {
                const float* d = mLs.mDense.data() + (i * ny + j) * nz + k;
                const int64_t sx = ny * nz;
                c[0] = d[0], c[1] = d[1], c[2] = d[nz], c[3] = d[nz + 1];
                c[4] = d[sx], c[5] = d[sx + 1], c[6] = d[sx + nz], c[7] = d[sx + nz + 1];
                return;
            }
            for (int n = 0; n < 8; ++n) {
                const int64_t a = i + (n >> 2), b = j + ((n >> 1) & 1), e = k + (n & 1);
                const bool in = a >= 0 && b >= 0 && e >= 0 && a < mLs.mDenseDim.x() &&
                                b < ny && e < nz;
                c[n] = in ? double(mLs.mDense[size_t((a * ny + b) * nz + e)]) : mLs.mOutside;
            }
        }

        void treeCorners(const openvdb::Coord& ijk, double* c)
        {
            using LeafT = openvdb::FloatTree::LeafNodeType;
            const LeafT* leaf = nullptr;
            if ((ijk.x() & 7) != 7 && (ijk.y() & 7) != 7 && (ijk.z() & 7) != 7)
                leaf = mAcc.probeConstLeaf(ijk);
            if (leaf) {
                const float* d = leaf->buffer().data() + LeafT::coordToOffset(ijk);
                static constexpr int OFF[8] = {0, 1, 8, 9, 64, 65, 72, 73};
                for (int n = 0; n < 8; ++n) c[n] = double(d[OFF[n]]);
            } else {
                for (int n = 0; n < 8; ++n)
                    c[n] = double(mAcc.getValue(ijk.offsetBy(n >> 2, (n >> 1) & 1, n & 1)));
            }
        }

        const MeshLevelSet& mLs;
        Accessor mAcc;
        double mInv;
    };

    /// @return the signed distance (mm) at p (mm); creates a sampler per call
    double sdf(const Vec3d& p) const { return Sampler(*this)(p); }

    /// Number of the samples that follow a sample of value @a v (mm) on a line that are
    /// guaranteed to be in the same sign class (v < 0 or not) as that sample.
    /// @param v             interpolated value at the sample (mm)
    /// @param slopeTimesDt  slope bound along the line, lipschitz().dot(dir.cwiseAbs()),
    ///                      times the sample spacing (mm), > 0
    /// @param cap           largest count returned
    int sameSignRun(double v, double slopeTimesDt, int cap) const
    {
        const double margin = std::abs(v) - 1e-5 * mVoxelSize;
        if (margin <= 0) return 0;
        const double m = std::ceil(margin / slopeTimesDt) - 1.0;
        return m <= 0 ? 0 : (m >= double(cap) ? cap : int(m));
    }

private:
    /// Sweeps of the distance relaxation at most (distance errors are local).
    static constexpr int MAX_RELAX_SWEEPS = 8;
    void relax(const std::vector<openvdb::FloatTree::LeafNodeType*>& leaves);
    void makeDense(size_t maxDense);

    double mVoxelSize;
    double mBuildSeconds = 0;
    Vec3d mLipschitz = Vec3d::Ones();
    openvdb::FloatGrid::Ptr mGrid;
    // Dense copy over [mDenseMin, mDenseMin + mDenseDim), x slowest; mOutside beyond.
    std::vector<float> mDense;
    openvdb::Coord mDenseMin;
    openvdb::Coord mDenseDim;
    double mOutside = 0;
};

} // namespace detail
} // namespace vdbpack
