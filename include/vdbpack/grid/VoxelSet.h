/// @file grid/VoxelSet.h
/// @brief A voxelised body stored as runs along z in each (i, j) column of a dense xy box.
///
/// This is the engine's working representation of a pellet solid: compact (a 64-voxel
/// ring is about 3,300 columns of one or two runs), cheap to translate (an index offset)
/// and to test against other bodies column by column. The .vdb output converts it into
/// OpenVDB grids (grid/GridBuild.h).
#pragma once

#include <vdbpack/Types.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace vdbpack {

class Shape;
class LatticeColumns;

class VoxelSet {
public:
    VoxelSet() = default;

    /// Start a set with columns over [i0, i0 + ni) x [j0, j0 + nj). Fill it column by
    /// column in (i, j) order, j fastest, with addColumn().
    void reset(int32_t i0, int32_t j0, int32_t ni, int32_t nj);
    /// Append the runs of the next column (sorted, disjoint, inclusive z ranges).
    void addColumn(const Span* first, const Span* last);
    /// Close the set after the last column has been added.
    void finish();

    int32_t i0() const { return mI0; }
    int32_t j0() const { return mJ0; }
    int32_t ni() const { return mNi; }
    int32_t nj() const { return mNj; }
    /// z range of the set (inclusive); empty sets have kMin > kMax
    int32_t kMin() const { return mKMin; }
    int32_t kMax() const { return mKMax; }
    bool empty() const { return mCount == 0; }
    /// @return number of voxels in the set
    size_t voxelCount() const { return mCount; }
    /// @return number of runs in the set
    size_t runCount() const { return mRuns.size(); }

    /// Runs of column (i0 + a, j0 + b), 0 <= a < ni, 0 <= b < nj.
    const Span* columnBegin(int32_t a, int32_t b) const { return mRuns.data() + mStart[size_t(a) * mNj + b]; }
    const Span* columnEnd(int32_t a, int32_t b) const { return mRuns.data() + mStart[size_t(a) * mNj + b + 1]; }

    /// @return true when voxel (i, j, k) (absolute index) belongs to the set
    bool contains(int32_t i, int32_t j, int32_t k) const;

    /// Call f(i, j, z0, z1) for every run, with absolute indices.
    template <typename F>
    void forEachRun(F&& f) const
    {
        for (int32_t a = 0; a < mNi; ++a)
            for (int32_t b = 0; b < mNj; ++b)
                for (const Span* s = columnBegin(a, b); s != columnEnd(a, b); ++s)
                    f(mI0 + a, mJ0 + b, s->z0, s->z1);
    }

    /// @return the voxel count of the intersection of this set shifted by (di, dj, dk)
    ///         with @a other (both in absolute index space)
    size_t overlapCount(const VoxelSet& other, int32_t di = 0, int32_t dj = 0, int32_t dk = 0) const;

    /// Translate the set by whole voxels.
    void shift(int32_t di, int32_t dj, int32_t dk);

    bool operator==(const VoxelSet& o) const;

private:
    int32_t mI0 = 0, mJ0 = 0, mNi = 0, mNj = 0;
    int32_t mKMin = 1, mKMax = 0;
    size_t mCount = 0;
    std::vector<uint32_t> mStart{0};
    std::vector<Span> mRuns;
};

/// The columns of @a shape at @a pose on the lattice of edge @a voxelSize, computed one
/// at a time exactly as voxelize() computes them (voxelize() uses this class), so that a
/// single voxel of a posed body can be tested without voxelising the rest.
/// The shape's Shape::latticeColumns() for the pose is made at the first column asked
/// for and kept: a PosedColumns is a per-call object, for the thread that made it.
class PosedColumns {
public:
    PosedColumns(const Shape& shape, const Pose& pose, double voxelSize);
    ~PosedColumns();
    PosedColumns(const PosedColumns&) = delete;
    PosedColumns& operator=(const PosedColumns&) = delete;

    /// Index box of the columns that the bounding sphere reaches (about the voxel holding
    /// the COM, so the same for every rotation of a pose; the engine's lock test uses it).
    int32_t i0() const { return mI0; }
    int32_t i1() const { return mI1; }
    int32_t j0() const { return mJ0; }
    int32_t j1() const { return mJ1; }

    /// Index box of the columns that the body's world box (Shape::worldHalfExtents())
    /// reaches: every column outside it is empty. It lies inside the index box, and may
    /// be empty (i1 < i0) where the body holds no voxel centre. A voxelised set spans
    /// these columns (VoxelSet::i0() .. are bodyI0() ..).
    int32_t bodyI0() const { return mBI0; }
    int32_t bodyI1() const { return mBI1; }
    int32_t bodyJ0() const { return mBJ0; }
    int32_t bodyJ1() const { return mBJ1; }

    /// The runs (absolute k) of column (i, j), which must lie in the index box, into
    /// @a runs (cleared first).
    void column(int32_t i, int32_t j, std::vector<Span>& runs) const;
    /// @return true when voxel (i, j, k) belongs to the voxelised body
    bool contains(int32_t i, int32_t j, int32_t k) const;

private:
    const Shape& mShape;
    double mH;
    int32_t mCi, mCj, mCk, mI0, mI1, mJ0, mJ1, mK0, mK1;
    int32_t mBI0, mBI1, mBJ0, mBJ1;
    Vec3d mFrac;
    Eigen::Matrix3d mBodyFromWorld;
    double mR2;
    mutable std::unique_ptr<LatticeColumns> mColumns;  // made at the first column()
};

/// Voxelise @a shape at @a pose on the lattice of edge @a voxelSize (mm): the set of
/// voxels whose centres lie inside the posed body. The shape is re-sampled at the pose
/// (never rotated voxel by voxel), so no cracks or pinholes appear.
/// The result is exactly invariant under whole-voxel translations of the pose.
VoxelSet voxelize(const Shape& shape, const Pose& pose, double voxelSize);

/// As voxelize(), reusing the storage of @a set (no allocation once it has grown).
void voxelizeInto(VoxelSet& set, const Shape& shape, const Pose& pose, double voxelSize);

/// Callback of the checked voxeliser: (i, j, runs of column (i, j)); return false to stop.
using ColumnCheck = std::function<bool(int32_t i, int32_t j, const Span* first, const Span* last)>;

/// As voxelizeInto(), calling @a check on every non-empty column as soon as it is
/// computed; stops early when check returns false.
/// @return false when stopped (the set is then incomplete and must not be used)
bool voxelizeInto(VoxelSet& set, const Shape& shape, const Pose& pose, double voxelSize, const ColumnCheck& check);

} // namespace vdbpack
