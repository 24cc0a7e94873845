/// @file shape/PosedMesh.h
/// @brief Private: a mesh pellet at one pose on the lattice, decided column by column
/// with the exact crossings of shape/MeshCrossings.h (MeshShape::latticeColumns()).
///
/// The pose's frame has the world axes and the COM at the origin; x and y are in fixed
/// point of the lattice, 2^k units per voxel, column a at a 2^k - fx. Two ways to decide
/// a column, which give the same integers and the same heights, bit for bit:
/// - alone, from the triangles near its line (TriangleTree), each turned into the pose's
///   frame with its vertices when first needed: for the few voxels the engine asks about
///   first (remembered blockers), which often end a rotation trial;
/// - with the whole pose, once: every vertex turned, then every triangle stepped over the
///   column centres of its box, its edge values changing by exact integers from one
///   column to the next, and the heights sorted by column. A trial that voxelises the
///   pose mostly runs to its end (the free rotations) or far into it.
/// The first columns asked for are decided alone, up to a few, as long as no two of them
/// share a strip (one a, every b); any other column decides the whole pose.
/// A PosedMesh fills itself in as it is asked: use it on one thread. The BodyMesh it was
/// built from must outlive it.
#pragma once

#include "shape/MeshCrossings.h"
#include "shape/TriangleTree.h"

#include <vdbpack/Error.h>
#include <vdbpack/shape/Shape.h>

#include <memory>
#include <utility>
#include <vector>

namespace vdbpack::detail {

/// A mesh pellet in its body frame (COM at the origin): what its poses are made from.
struct BodyMesh {
    std::vector<Vec3d> points;  ///< vertices (mm)
    Triangles triangles;        ///< a closed mesh on the points
    double radius;              ///< largest distance of a vertex from the origin (mm)
    TriangleTree tree;          ///< the triangles' boxes

    BodyMesh(std::vector<Vec3d> p, Triangles t, double r)
        : points(std::move(p)), triangles(std::move(t)), radius(r), tree(points, triangles)
    {
    }
};

class PosedMesh {
public:
    /// Start on @a lattice (the storage is reused): nothing is decided yet.
    /// @param id  a number that names the mesh, for matches()
    /// @throws GeometryError when the lattice is too fine for the fixed point
    void build(const BodyMesh& mesh, const PosedLattice& lattice, uint64_t id);

    /// @return true when built for the mesh @a id and exactly this lattice
    bool matches(uint64_t id, const PosedLattice& l) const;

    const PosedLattice& lattice() const { return mLattice; }

    /// The heights (mm, increasing, an even number) where column (a, b) of the lattice
    /// crosses the mesh, as [first, last), valid until the next call.
    void crossings(int32_t a, int32_t b, const double*& first, const double*& last);
    /// The same heights, always from the column's own line (for the tests).
    void lineCrossings(int32_t a, int32_t b, std::vector<double>& out);
    /// The same heights, always from the whole pose (for the tests).
    void poseCrossings(int32_t a, int32_t b, const double*& first, const double*& last);

private:
    /// Columns decided alone at most.
    static constexpr int MAX_ALONE = 4;
    /// A triangle in the pose's frame and the columns of its box.
    struct Posed {
        FlatTriangle f;
        int32_t a0, a1, b0, b1;
    };
    /// Set @a q from the triangle's vertices in the pose's frame.
    /// @return false when no column can cross it (seen edge-on, or no column centre in
    ///         its box)
    bool place(const int64_t* x, const int64_t* y, const double* z, Posed& q) const;
    /// The height of triangle @a f's plane at column b = b0 + @a steps of the row at
    /// @a X, found as sweep() finds it: from the row's first column (at @a Y0), one step
    /// of gy 2^k per column; kept within the triangle's z range.
    double rowHeight(const FlatTriangle& f, int64_t X, int64_t Y0, int32_t steps) const
    {
        const double zStep = f.gy * double(int64_t(1) << mShift);
        double z = f.plane(X, Y0);
        for (int32_t s = 0; s < steps; ++s) z += zStep;
        return std::min(std::max(z, f.zMin), f.zMax);
    }
    /// Turn vertex @a p into the pose's frame.
    void turnVertex(uint32_t p)
    {
        const Vec3d w = mWorldFromBody * mMesh->points[p];
        mX[p] = toFixed(w.x() * mScale);
        mY[p] = toFixed(w.y() * mScale);
        mZ[p] = w.z();
    }
    /// @return triangle @a t in the pose's frame (turned with its vertices when first
    ///         asked for), or null when no column can cross it
    const Posed* triangle(uint32_t t);
    /// Write the crossings of triangle @a q with every column of its box into mHits.
    void sweep(const Posed& q);
    /// Decide every column: every vertex, every triangle swept, the heights by column.
    void sweepAll();

    uint64_t mId = 0;
    bool mBuilt = false;
    PosedLattice mLattice;
    const BodyMesh* mMesh = nullptr;
    Eigen::Matrix3d mWorldFromBody = Eigen::Matrix3d::Identity();
    double mScale = 1;  // units per mm
    int mShift = 0;
    int64_t mFx = 0, mFy = 0;
    size_t mNb = 0;      // columns along b
    double mMargin = 0;  // of the tree's queries (mm): far beyond every rounding
    std::vector<int64_t> mX, mY;  // vertices in the pose's frame (units; mm for z)
    std::vector<double> mZ;
    // Columns decided alone.
    std::vector<uint8_t> mVertexDone;
    std::vector<Posed> mPosed;         // triangles, mPosedState 1 (crossable) or 2 (not);
    std::vector<uint8_t> mPosedState;  // 0: not turned yet
    std::vector<uint8_t> mStripAsked;  // per strip: a column was decided alone
    int mAlone = 0;                    // columns decided alone
    std::vector<double> mLine;         // the heights of the last of them
    // The whole pose.
    bool mSwept = false;
    std::vector<std::pair<uint32_t, double>> mHits;  // (column, height), unsorted: the first
    size_t mHitCount = 0;                             // mHitCount (the size only grows)
    std::vector<uint32_t> mStart;  // heights of column c: mHeights[mStart[c] .. mStart[c + 1])
    std::vector<double> mHeights;
};

/// The LatticeColumns of a PosedMesh: each column's crossings turned into runs of samples.
class PosedMeshColumns final : public LatticeColumns {
public:
    explicit PosedMeshColumns(std::shared_ptr<PosedMesh> mesh)
        : mMesh(std::move(mesh)), mInvH(1.0 / mMesh->lattice().h)
    {
    }
    void insideRuns(int32_t a, int32_t b, std::vector<Span>& runs) override;

private:
    /// @return the first sample k in [0, n] with z(c0 + k) >= z (n when none)
    int32_t firstAtOrAbove(double z) const;

    std::shared_ptr<PosedMesh> mMesh;
    double mInvH;  // 1 / h
};

// ---------------------------------------------------------------------------------------
// PosedMesh

inline bool PosedMesh::matches(uint64_t id, const PosedLattice& l) const
{
    const PosedLattice& m = mLattice;
    return mBuilt && id == mId && l.h == m.h && l.frac == m.frac && l.bodyFromWorld == m.bodyFromWorld &&
           l.a0 == m.a0 && l.a1 == m.a1 && l.b0 == m.b0 && l.b1 == m.b1 && l.c0 == m.c0 && l.n == m.n;
}

inline void PosedMesh::build(const BodyMesh& mesh, const PosedLattice& lattice, uint64_t id)
{
    mBuilt = false;
    mId = id;
    mLattice = lattice;
    mMesh = &mesh;
    // Fixed point: 2^k units per voxel, enough for every vertex and column centre.
    const int k = fixedExponent(mesh.radius / lattice.h + 4.0);
    if (k < 8) throw GeometryError("mesh pellet: the voxel size is too fine for the pellet's size");
    mShift = k;
    mScale = std::ldexp(1.0, k) / lattice.h;
    mFx = toFixed(lattice.frac.x() * mScale);
    mFy = toFixed(lattice.frac.y() * mScale);
    mNb = size_t(std::max(lattice.b1 - lattice.b0 + 1, 0));
    mMargin = 1e-6 * lattice.h;
    mWorldFromBody = lattice.bodyFromWorld.transpose();

    mX.resize(mesh.points.size());
    mY.resize(mesh.points.size());
    mZ.resize(mesh.points.size());
    mVertexDone.assign(mesh.points.size(), 0);
    mPosed.resize(mesh.triangles.size());
    mPosedState.assign(mesh.triangles.size(), 0);
    mStripAsked.assign(size_t(std::max(lattice.a1 - lattice.a0 + 1, 0)), 0);
    mAlone = 0;
    mSwept = false;
    mBuilt = true;
}

inline bool PosedMesh::place(const int64_t* x, const int64_t* y, const double* z, Posed& q) const
{
    // The columns whose centres lie in the box: X_a = a 2^k - fx in [xMin, xMax].
    const PosedLattice& l = mLattice;
    q.a0 = int32_t(std::max<int64_t>(ceilShift(min3(x[0], x[1], x[2]) + mFx, mShift), l.a0));
    q.a1 = int32_t(std::min<int64_t>(floorShift(max3(x[0], x[1], x[2]) + mFx, mShift), l.a1));
    q.b0 = int32_t(std::max<int64_t>(ceilShift(min3(y[0], y[1], y[2]) + mFy, mShift), l.b0));
    q.b1 = int32_t(std::min<int64_t>(floorShift(max3(y[0], y[1], y[2]) + mFy, mShift), l.b1));
    return q.a0 <= q.a1 && q.b0 <= q.b1 && q.f.set(x, y, z);
}

inline const PosedMesh::Posed* PosedMesh::triangle(uint32_t t)
{
    if (mPosedState[t] == 0) {
        const auto& v = mMesh->triangles[t];
        int64_t x[3], y[3];
        double z[3];
        for (int i = 0; i < 3; ++i) {
            const uint32_t p = v[size_t(i)];
            if (!mVertexDone[p]) {
                turnVertex(p);
                mVertexDone[p] = 1;
            }
            x[i] = mX[p], y[i] = mY[p], z[i] = mZ[p];
        }
        mPosedState[t] = place(x, y, z, mPosed[t]) ? 1 : 2;
    }
    return mPosedState[t] == 1 ? &mPosed[t] : nullptr;
}

inline void PosedMesh::lineCrossings(int32_t a, int32_t b, std::vector<double>& out)
{
    out.clear();
    const PosedLattice& l = mLattice;
    const int64_t S = int64_t(1) << mShift;
    const int64_t X = int64_t(a) * S - mFx, Y = int64_t(b) * S - mFy;
    // The column's line in the body frame, where the tree is.
    const Vec3d o = l.bodyFromWorld * Vec3d(l.x(a), l.y(b), 0.0);
    const Vec3d u = l.bodyFromWorld.col(2);
    mMesh->tree.nearLine(o, u, -o.dot(u), mMesh->radius + l.h, mMargin, [&](uint32_t t) {
        const Posed* q = triangle(t);
        if (!q || a < q->a0 || a > q->a1 || b < q->b0 || b > q->b1) return;
        if (q->f.covers(X, Y)) out.push_back(rowHeight(q->f, X, int64_t(q->b0) * S - mFy, b - q->b0));
    });
    for (size_t p = 1; p < out.size(); ++p)  // insertion sort: a few heights
        for (size_t q = p; q > 0 && out[q - 1] > out[q]; --q) std::swap(out[q - 1], out[q]);
    assert(out.size() % 2 == 0 && "a line crosses a closed mesh an even number of times");
}

inline void PosedMesh::sweep(const Posed& q)
{
    // Edge value e_i grows by dx_i S from b to b + 1 and by -dy_i S from a to a + 1;
    // g_i = e_i + tieLeft_i - 1 is >= 0 exactly when the column passes left of edge i (as
    // FlatTriangle::covers() decides), so the column crosses the triangle when no g_i has
    // its sign bit (that of its high word) set. Without branches: every step writes a
    // crossing, and the count moves on past the ones that cross. The box is walked as
    // one loop, row by row (a triangle's box holds a few columns: a loop per row would
    // cost more than its steps); the height restarts at each row from the plane, as
    // rowHeight() finds it.
    const PosedLattice& l = mLattice;
    const FlatTriangle& f = q.f;
    const int64_t S = int64_t(1) << mShift;
    const int64_t X0 = int64_t(q.a0) * S - mFx, Y0 = int64_t(q.b0) * S - mFy;
    const int32_t nb = q.b1 - q.b0 + 1, total = (q.a1 - q.a0 + 1) * nb;
    const size_t most = mHitCount + size_t(total);
    if (mHits.size() < most) mHits.resize(2 * most);
    Wide g[3], stepB[3], nextRow[3];
    for (int i = 0; i < 3; ++i) {
        const int j = i == 2 ? 0 : i + 1;
        g[i] = edgeValue(f.x[i], f.y[i], f.x[j], f.y[j], X0, Y0) + Wide(f.tieLeft[i]) - 1;
        stepB[i] = Wide(f.x[j] - f.x[i]) * S;
        nextRow[i] = Wide(f.y[i] - f.y[j]) * S - Wide(nb - 1) * stepB[i];  // last b of a row to b0 of the next
    }
    const double zStep = f.gy * double(S);
    const uint32_t columnStep = uint32_t(mNb) - uint32_t(nb - 1);  // the same, in column numbers
    std::pair<uint32_t, double>* hits = mHits.data();
    size_t count = mHitCount;
    int64_t X = X0;
    double z = f.plane(X0, Y0);
    uint32_t column = uint32_t(size_t(q.a0 - l.a0) * mNb + size_t(q.b0 - l.b0));
    for (int32_t k = 0, b = 0; k < total; ++k) {
        const int64_t signs = int64_t(g[0] >> 64) | int64_t(g[1] >> 64) | int64_t(g[2] >> 64);
        hits[count] = {column, std::min(std::max(z, f.zMin), f.zMax)};
        count += signs >= 0;
        const bool rowEnds = ++b == nb;
        b = rowEnds ? 0 : b;
        for (int i = 0; i < 3; ++i) g[i] += rowEnds ? nextRow[i] : stepB[i];
        X += rowEnds ? S : 0;
        const double zRow = f.plane(X, Y0), zNext = z + zStep;
        z = rowEnds ? zRow : zNext;
        column += rowEnds ? columnStep : 1;
    }
    mHitCount = count;
}

inline void PosedMesh::sweepAll()
{
    // Every vertex in a tight loop, then every triangle placed and swept (the triangles
    // placed for columns decided alone are placed again, to the same values).
    const BodyMesh& m = *mMesh;
    for (uint32_t p = 0; p < uint32_t(m.points.size()); ++p) turnVertex(p);
    std::fill(mVertexDone.begin(), mVertexDone.end(), uint8_t(1));
    mHitCount = 0;
    Posed q;
    for (const auto& v : m.triangles) {
        const int64_t x[3] = {mX[v[0]], mX[v[1]], mX[v[2]]}, y[3] = {mY[v[0]], mY[v[1]], mY[v[2]]};
        const double z[3] = {mZ[v[0]], mZ[v[1]], mZ[v[2]]};
        if (place(x, y, z, q)) sweep(q);
    }

    // The heights by column (counting sort), each column's in increasing order.
    const size_t columns = size_t(std::max(mLattice.a1 - mLattice.a0 + 1, 0)) * mNb;
    mStart.assign(columns + 1, 0);
    for (size_t h = 0; h < mHitCount; ++h) ++mStart[mHits[h].first + 1];
    for (size_t c = 1; c <= columns; ++c) mStart[c] += mStart[c - 1];
    mHeights.resize(mHitCount);
    for (size_t h = 0; h < mHitCount; ++h) mHeights[mStart[mHits[h].first]++] = mHits[h].second;
    for (size_t c = columns; c > 0; --c) mStart[c] = mStart[c - 1];
    mStart[0] = 0;
    for (size_t c = 0; c < columns; ++c) {
        double* first = mHeights.data() + mStart[c];
        double* last = mHeights.data() + mStart[c + 1];
        for (double* p = first + 1; p < last; ++p)  // insertion sort: a few heights each
            for (double* r = p; r > first && r[-1] > r[0]; --r) std::swap(r[-1], r[0]);
    }
    mSwept = true;
}

inline void PosedMesh::poseCrossings(int32_t a, int32_t b, const double*& first, const double*& last)
{
    if (!mSwept) sweepAll();
    const size_t c = size_t(a - mLattice.a0) * mNb + size_t(b - mLattice.b0);
    first = mHeights.data() + mStart[c];
    last = mHeights.data() + mStart[c + 1];
}

inline void PosedMesh::crossings(int32_t a, int32_t b, const double*& first, const double*& last)
{
    const size_t s = size_t(a - mLattice.a0);
    if (!mSwept && !mStripAsked[s] && mAlone < MAX_ALONE) {
        mStripAsked[s] = 1;
        ++mAlone;
        lineCrossings(a, b, mLine);
        first = mLine.data();
        last = first + mLine.size();
        return;
    }
    poseCrossings(a, b, first, last);
}

// ---------------------------------------------------------------------------------------
// PosedMeshColumns

inline int32_t PosedMeshColumns::firstAtOrAbove(double z) const
{
    const PosedLattice& l = mMesh->lattice();
    const double guess = (z + l.frac.z()) * mInvH - double(l.c0);  // within one of the answer
    int32_t k = int32_t(std::clamp(guess, 0.0, double(l.n)));
    while (k > 0 && l.z(l.c0 + k - 1) >= z) --k;
    while (k < l.n && l.z(l.c0 + k) < z) ++k;
    return k;
}

inline void PosedMeshColumns::insideRuns(int32_t a, int32_t b, std::vector<Span>& runs)
{
    const double *c, *end;
    mMesh->crossings(a, b, c, end);
    assert((end - c) % 2 == 0 && "a line crosses a closed mesh an even number of times");
    // Inside from each odd crossing (inclusive) to the next (exclusive). end - c, not
    // c + 1 < end: a line without crossings has c == end == nullptr, and nullptr + 1 is
    // undefined (UBSan's pointer-overflow check, tools/sanitize.sh).
    const size_t first = runs.size();
    for (; end - c >= 2; c += 2) {
        const int32_t k0 = firstAtOrAbove(c[0]), k1 = firstAtOrAbove(c[1]) - 1;
        if (k0 > k1) continue;
        if (runs.size() > first && runs.back().z1 >= k0 - 1) runs.back().z1 = std::max(runs.back().z1, k1);
        else runs.push_back({k0, k1});
    }
}

} // namespace vdbpack::detail
