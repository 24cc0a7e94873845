/// @file grid/VoxelSet.cpp
#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/shape/Shape.h>

#include <algorithm>
#include <cmath>

namespace vdbpack {

void VoxelSet::reset(int32_t i0, int32_t j0, int32_t ni, int32_t nj)
{
    mI0 = i0;
    mJ0 = j0;
    mNi = std::max(ni, 0);
    mNj = std::max(nj, 0);
    mKMin = 1;
    mKMax = 0;
    mCount = 0;
    mStart.clear();
    mStart.reserve(size_t(mNi) * mNj + 1);
    mStart.push_back(0);
    mRuns.clear();
}

void VoxelSet::addColumn(const Span* first, const Span* last)
{
    for (const Span* s = first; s != last; ++s) {
        if (s->z1 < s->z0) continue;
        mRuns.push_back(*s);
        mCount += size_t(s->length());
        if (mKMin > mKMax) {
            mKMin = s->z0;
            mKMax = s->z1;
        } else {
            mKMin = std::min(mKMin, s->z0);
            mKMax = std::max(mKMax, s->z1);
        }
    }
    mStart.push_back(uint32_t(mRuns.size()));
}

void VoxelSet::finish()
{
    // Columns not added are empty.
    while (mStart.size() < size_t(mNi) * mNj + 1) mStart.push_back(uint32_t(mRuns.size()));
}

bool VoxelSet::contains(int32_t i, int32_t j, int32_t k) const
{
    const int32_t a = i - mI0, b = j - mJ0;
    if (a < 0 || b < 0 || a >= mNi || b >= mNj) return false;
    for (const Span* s = columnBegin(a, b); s != columnEnd(a, b); ++s) {
        if (k < s->z0) return false;
        if (k <= s->z1) return true;
    }
    return false;
}

namespace {

/// Overlap (in voxels) of two sorted run lists, the first shifted by dk.
size_t runOverlap(const Span* a, const Span* aEnd, const Span* b, const Span* bEnd, int32_t dk)
{
    size_t n = 0;
    while (a != aEnd && b != bEnd) {
        const int32_t a0 = a->z0 + dk, a1 = a->z1 + dk;
        const int32_t lo = std::max(a0, b->z0), hi = std::min(a1, b->z1);
        if (lo <= hi) n += size_t(hi - lo + 1);
        if (a1 < b->z1) ++a; else ++b;
    }
    return n;
}

} // namespace

size_t VoxelSet::overlapCount(const VoxelSet& other, int32_t di, int32_t dj, int32_t dk) const
{
    if (empty() || other.empty()) return 0;
    if (mKMax + dk < other.mKMin || mKMin + dk > other.mKMax) return 0;
    const int32_t iLo = std::max(mI0 + di, other.mI0), iHi = std::min(mI0 + di + mNi, other.mI0 + other.mNi);
    const int32_t jLo = std::max(mJ0 + dj, other.mJ0), jHi = std::min(mJ0 + dj + mNj, other.mJ0 + other.mNj);
    size_t n = 0;
    for (int32_t i = iLo; i < iHi; ++i) {
        for (int32_t j = jLo; j < jHi; ++j) {
            const int32_t a = i - di - mI0, b = j - dj - mJ0;
            const int32_t oa = i - other.mI0, ob = j - other.mJ0;
            n += runOverlap(columnBegin(a, b), columnEnd(a, b), other.columnBegin(oa, ob),
                            other.columnEnd(oa, ob), dk);
        }
    }
    return n;
}

void VoxelSet::shift(int32_t di, int32_t dj, int32_t dk)
{
    mI0 += di;
    mJ0 += dj;
    if (mCount == 0) return;
    mKMin += dk;
    mKMax += dk;
    for (Span& s : mRuns) {
        s.z0 += dk;
        s.z1 += dk;
    }
}

bool VoxelSet::operator==(const VoxelSet& o) const
{
    if (mCount != o.mCount) return false;
    if (mCount == 0) return true;
    // Compare run by run over the union of the column boxes (boxes may differ by empty columns).
    const int32_t iLo = std::min(mI0, o.mI0), iHi = std::max(mI0 + mNi, o.mI0 + o.mNi);
    const int32_t jLo = std::min(mJ0, o.mJ0), jHi = std::max(mJ0 + mNj, o.mJ0 + o.mNj);
    auto column = [](const VoxelSet& v, int32_t i, int32_t j, const Span*& b, const Span*& e) {
        const int32_t a = i - v.mI0, c = j - v.mJ0;
        if (a < 0 || c < 0 || a >= v.mNi || c >= v.mNj) { b = e = nullptr; return; }
        b = v.columnBegin(a, c);
        e = v.columnEnd(a, c);
    };
    for (int32_t i = iLo; i < iHi; ++i) {
        for (int32_t j = jLo; j < jHi; ++j) {
            const Span *b1, *e1, *b2, *e2;
            column(*this, i, j, b1, e1);
            column(o, i, j, b2, e2);
            if ((e1 - b1) != (e2 - b2)) return false;
            for (; b1 != e1; ++b1, ++b2)
                if (!(*b1 == *b2)) return false;
        }
    }
    return true;
}

VoxelSet voxelize(const Shape& shape, const Pose& pose, double h)
{
    VoxelSet set;
    voxelizeInto(set, shape, pose, h);
    return set;
}

void voxelizeInto(VoxelSet& set, const Shape& shape, const Pose& pose, double h)
{
    voxelizeInto(set, shape, pose, h, ColumnCheck());
}

PosedColumns::PosedColumns(const Shape& shape, const Pose& pose, double h) : mShape(shape), mH(h)
{
    const double r = shape.boundingRadius();
    // Work relative to the voxel that holds the COM, so that the result is exactly
    // invariant under whole-voxel translations (the engine relies on it): a COM on a
    // voxel centre gives frac == 0 and offsets (i - ci) h computed identically anywhere.
    const Ijk c = indexFromWorld(pose.com, h);
    mCi = c.i;
    mCj = c.j;
    mCk = c.k;
    mFrac = pose.com - worldFromIndex(c, h);
    // Index range of voxel centres that can lie inside the bounding sphere.
    mI0 = mCi + int32_t(std::floor((mFrac.x() - r) / h));
    mI1 = mCi + int32_t(std::ceil((mFrac.x() + r) / h));
    mJ0 = mCj + int32_t(std::floor((mFrac.y() - r) / h));
    mJ1 = mCj + int32_t(std::ceil((mFrac.y() + r) / h));
    mK0 = mCk + int32_t(std::floor((mFrac.z() - r) / h));
    mK1 = mCk + int32_t(std::ceil((mFrac.z() + r) / h));
    mBodyFromWorld = pose.rotation.conjugate().toRotationMatrix();
    mR2 = (r + h) * (r + h);
    // The columns the body's world box reaches. The margin (a millionth of the bounding
    // radius) is far above the rounding of the box and of the shapes' line tests, so a
    // column outside holds no sample inside the body: skipping it changes no voxel.
    const Vec3d e = shape.worldHalfExtents(mBodyFromWorld.transpose()).array() + 1e-6 * (r + h);
    mBI0 = std::max(mI0, mCi + int32_t(std::ceil((mFrac.x() - e.x()) / h)));
    mBI1 = std::min(mI1, mCi + int32_t(std::floor((mFrac.x() + e.x()) / h)));
    mBJ0 = std::max(mJ0, mCj + int32_t(std::ceil((mFrac.y() - e.y()) / h)));
    mBJ1 = std::min(mJ1, mCj + int32_t(std::floor((mFrac.y() + e.y()) / h)));
}

PosedColumns::~PosedColumns() = default;

void PosedColumns::column(int32_t i, int32_t j, std::vector<Span>& runs) const
{
    runs.clear();
    const double x = double(i - mCi) * mH - mFrac.x();
    const double y = double(j - mCj) * mH - mFrac.y();
    if (x * x + y * y > mR2) return;
    if (!mColumns) {
        PosedLattice lattice;
        lattice.bodyFromWorld = mBodyFromWorld;
        lattice.h = mH;
        lattice.frac = mFrac;
        lattice.a0 = mI0 - mCi;
        lattice.a1 = mI1 - mCi;
        lattice.b0 = mJ0 - mCj;
        lattice.b1 = mJ1 - mCj;
        lattice.c0 = mK0 - mCk;
        lattice.n = mK1 - mK0 + 1;
        mColumns = mShape.latticeColumns(lattice);
    }
    mColumns->insideRuns(i - mCi, j - mCj, runs);
    for (Span& s : runs) {
        s.z0 += mK0;
        s.z1 += mK0;
    }
}

bool PosedColumns::contains(int32_t i, int32_t j, int32_t k) const
{
    if (i < mBI0 || i > mBI1 || j < mBJ0 || j > mBJ1 || k < mK0 || k > mK1) return false;
    thread_local std::vector<Span> runs;
    column(i, j, runs);
    for (const Span& s : runs)
        if (k >= s.z0 && k <= s.z1) return true;
    return false;
}

bool voxelizeInto(VoxelSet& set, const Shape& shape, const Pose& pose, double h, const ColumnCheck& check)
{
    const PosedColumns cols(shape, pose, h);
    // Only the columns that the body's box reaches can hold voxels: the set spans them
    // alone, in the same (i, j) order, so a check sees the same columns in the same order
    // as over the whole index box.
    set.reset(cols.bodyI0(), cols.bodyJ0(), cols.bodyI1() - cols.bodyI0() + 1, cols.bodyJ1() - cols.bodyJ0() + 1);
    thread_local std::vector<Span> runs;
    for (int32_t i = cols.bodyI0(); i <= cols.bodyI1(); ++i) {
        for (int32_t j = cols.bodyJ0(); j <= cols.bodyJ1(); ++j) {
            cols.column(i, j, runs);
            if (check && !runs.empty() && !check(i, j, runs.data(), runs.data() + runs.size())) return false;
            set.addColumn(runs.data(), runs.data() + runs.size());
        }
    }
    set.finish();
    return true;
}

} // namespace vdbpack
