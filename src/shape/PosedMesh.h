/// @file shape/PosedMesh.h
/// @brief Private: a mesh pellet at one pose on the lattice, decided column by column
/// with the exact crossings of shape/MeshCrossings.h (MeshShape::latticeColumns()).
///
/// The pose's frame has the world axes and the COM at the origin; x and y are in fixed
/// point of the lattice, 2^k units per voxel, column a at a 2^k - fx. Nothing is worked
/// out before it is needed, because the engine's rotation trials mostly end after a few
/// columns, or at one remembered voxel: a vertex or a triangle is turned into the pose's
/// frame when a column first needs it; the first few columns asked for are decided
/// alone, each from the triangles near its line (TriangleTree); after them, or at the
/// second column of a strip (one a, every b), clusters of nearby triangles are binned by
/// the first strip their bounding spheres reach, and a strip is decided when first
/// needed: each triangle of the clusters binned at that strip or before it, not yet done,
/// is stepped over the columns of its box, its edge values changing by exact integers
/// from one column to the next, and its crossings kept by strip. Both ways decide a column with the same integers and the
/// same heights, bit for bit.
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
    std::vector<Vec3d> points;   ///< vertices (mm)
    Triangles triangles;         ///< a closed mesh on the points
    double radius;               ///< largest distance of a vertex from the origin (mm)
    TriangleTree tree;           ///< the triangles' boxes
    /// Groups of nearby triangles (about as many as fit a strip or two), binned by strip
    /// as wholes.
    std::vector<TriangleTree::Cluster> clusters;

    /// Triangles per cluster at most.
    static constexpr uint32_t CLUSTER = 8;

    BodyMesh(std::vector<Vec3d> p, Triangles t, double r)
        : points(std::move(p)), triangles(std::move(t)), radius(r), tree(points, triangles),
          clusters(tree.clusters(CLUSTER))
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
    /// The same heights, always from the column's strip (for the tests).
    void stripCrossings(int32_t a, int32_t b, const double*& first, const double*& last);

private:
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
    /// Columns decided alone at most, before the strips are binned.
    static constexpr int MAX_ALONE = 4;
    /// A triangle in the pose's frame and the columns of its box.
    struct Posed {
        FlatTriangle f;
        int32_t a0, a1, b0, b1;
    };
    /// @return triangle @a t in the pose's frame, or null when no column can cross it
    ///         (seen edge-on, or no column centre in its box)
    const Posed* triangle(uint32_t t)
    {
        if (mPosedState[t] == 0) turn(t);
        return mPosedState[t] == 1 ? &mPosed[t] : nullptr;
    }
    /// Turn triangle @a t (and its vertices, before bin() has turned them all) into the
    /// pose's frame.
    void turn(uint32_t t);
    /// Turn every vertex, and bin every cluster of triangles by a strip at or before the
    /// first whose column centres its triangles' boxes reach.
    void bin();
    /// Write the crossings of triangle @a q with every column of its box into the strips.
    void sweep(const Posed& q);
    /// Find the crossings of strip @a a: sweep the triangles of every cluster binned at
    /// @a a or before it, if not done yet. @return its first entry in mColumnStart
    int32_t raster(int32_t a);

    uint64_t mId = 0;
    bool mBuilt = false;
    PosedLattice mLattice;
    const BodyMesh* mMesh = nullptr;
    Eigen::Matrix3d mWorldFromBody = Eigen::Matrix3d::Identity();
    double mScale = 1;  // units per mm
    int mShift = 0;
    int64_t mFx = 0, mFy = 0;
    double mMargin = 0;  // of the tree's queries (mm): far beyond every rounding
    std::vector<int64_t> mX, mY;      // vertices in the pose's frame (units; mm for z)
    std::vector<double> mZ;
    std::vector<uint8_t> mVertexDone;
    std::vector<Posed> mPosed;        // triangles, mPosedState 1 (crossable) or 2 (not);
    std::vector<uint8_t> mPosedState;  // 0: not turned yet
    bool mBinned = false;
    std::vector<int32_t> mFirstStrip;       // per cluster, or -1 when it reaches none
    std::vector<uint32_t> mBinStart, mBin;  // clusters binned at strip s: mBin[mBinStart[s] ..]
    size_t mSwept = 0;                      // strips whose triangles have been swept
    std::vector<std::vector<std::pair<int32_t, double>>> mStripHits;  // per strip (b, height),
    std::vector<size_t> mStripHitCount;     // unsorted: the first count (the sizes only grow)
    std::vector<int32_t> mStripAt;     // per strip: its first entry in mColumnStart, or -1
    std::vector<uint8_t> mStripAsked;  // per strip: a column was asked for alone
    int mAlone = 0;                    // columns decided alone
    std::vector<uint32_t> mColumnStart;  // per decided strip, nb + 1 offsets into mHeights
    std::vector<double> mHeights;
    std::vector<double> mLine;  // the heights of a column decided alone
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
    mMargin = 1e-6 * lattice.h;
    mWorldFromBody = lattice.bodyFromWorld.transpose();

    const size_t strips = size_t(std::max(lattice.a1 - lattice.a0 + 1, 0));
    mX.resize(mesh.points.size());
    mY.resize(mesh.points.size());
    mZ.resize(mesh.points.size());
    mVertexDone.assign(mesh.points.size(), 0);
    mPosed.resize(mesh.triangles.size());
    mPosedState.assign(mesh.triangles.size(), 0);
    mBinned = false;
    mStripHitCount.assign(strips, 0);
    mStripAt.assign(strips, -1);
    mStripAsked.assign(strips, 0);
    mAlone = 0;
    mColumnStart.clear();
    mHeights.clear();
    mBuilt = true;
}

inline void PosedMesh::turn(uint32_t t)
{
    const auto& v = mMesh->triangles[t];
    int64_t x[3], y[3];
    double z[3];
    for (int i = 0; i < 3; ++i) {
        const uint32_t p = v[size_t(i)];
        if (!mBinned && !mVertexDone[p]) {
            const Vec3d w = mWorldFromBody * mMesh->points[p];
            mX[p] = toFixed(w.x() * mScale);
            mY[p] = toFixed(w.y() * mScale);
            mZ[p] = w.z();
            mVertexDone[p] = 1;
        }
        x[i] = mX[p], y[i] = mY[p], z[i] = mZ[p];
    }
    // The columns whose centres lie in the box: X_a = a 2^k - fx in [xMin, xMax].
    const PosedLattice& l = mLattice;
    Posed& q = mPosed[t];
    q.a0 = int32_t(std::max<int64_t>(ceilShift(min3(x[0], x[1], x[2]) + mFx, mShift), l.a0));
    q.a1 = int32_t(std::min<int64_t>(floorShift(max3(x[0], x[1], x[2]) + mFx, mShift), l.a1));
    q.b0 = int32_t(std::max<int64_t>(ceilShift(min3(y[0], y[1], y[2]) + mFy, mShift), l.b0));
    q.b1 = int32_t(std::min<int64_t>(floorShift(max3(y[0], y[1], y[2]) + mFy, mShift), l.b1));
    const bool reaches = q.a0 <= q.a1 && q.b0 <= q.b1;
    mPosedState[t] = reaches && q.f.set(x, y, z) ? 1 : 2;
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

inline void PosedMesh::bin()
{
    // Every vertex (a tight loop: cheaper than turning them one by one as the triangles
    // need them), then every cluster by a strip at or before the first one its triangles
    // reach: that of the lowest x of its bounding sphere (counting sort).
    const PosedLattice& l = mLattice;
    const BodyMesh& m = *mMesh;
    for (size_t p = 0; p < m.points.size(); ++p) {
        if (mVertexDone[p]) continue;
        const Vec3d w = mWorldFromBody * m.points[p];
        mX[p] = toFixed(w.x() * mScale);
        mY[p] = toFixed(w.y() * mScale);
        mZ[p] = w.z();
        mVertexDone[p] = 1;
    }
    const size_t strips = mStripAt.size(), count = m.clusters.size();
    const Vec3d n = mWorldFromBody.row(0).transpose();  // the pose's x in the body frame
    const double shift = l.frac.x() - mMargin, inv = 1.0 / l.h;
    mFirstStrip.resize(count);
    mBinStart.assign(strips + 1, 0);
    for (size_t c = 0; c < count; ++c) {
        // x_a = a h - frac.x >= x - radius for every a from this one on (truncated, less
        // one: at or below the floor).
        const TriangleTree::Cluster& cluster = m.clusters[c];
        const double a = double(int64_t((n.dot(cluster.centre) - cluster.radius + shift) * inv)) - 1.0;
        const double s = std::max(a - double(l.a0), 0.0);
        mFirstStrip[c] = s < double(strips) ? int32_t(s) : -1;
        if (mFirstStrip[c] >= 0) ++mBinStart[size_t(mFirstStrip[c]) + 1];
    }
    for (size_t s = 1; s <= strips; ++s) mBinStart[s] += mBinStart[s - 1];
    mBin.resize(mBinStart.back());
    for (size_t c = 0; c < count; ++c)
        if (mFirstStrip[c] >= 0) mBin[mBinStart[size_t(mFirstStrip[c])]++] = uint32_t(c);
    for (size_t s = strips; s > 0; --s) mBinStart[s] = mBinStart[s - 1];
    mBinStart[0] = 0;
    if (mStripHits.size() < strips) mStripHits.resize(strips);
    mSwept = 0;
    mBinned = true;
}

inline void PosedMesh::sweep(const Posed& q)
{
    // Step the triangle over the column centres of its box. Edge value e_i grows by
    // dx_i S from b to b + 1 and by -dy_i S from a to a + 1; g_i = e_i + tieLeft_i - 1 is
    // >= 0 exactly when the column passes left of edge i (as FlatTriangle::covers()
    // decides), so the column crosses the triangle when no g_i has its sign bit (that of
    // its high word) set. Without branches: every step writes a crossing into its strip,
    // and the strip's count moves on past the ones that cross.
    const PosedLattice& l = mLattice;
    const FlatTriangle& f = q.f;
    const int64_t S = int64_t(1) << mShift;
    const int64_t X0 = int64_t(q.a0) * S - mFx, Y0 = int64_t(q.b0) * S - mFy;
    Wide row[3], stepA[3], stepB[3];
    for (int i = 0; i < 3; ++i) {
        const int j = i == 2 ? 0 : i + 1;
        row[i] = edgeValue(f.x[i], f.y[i], f.x[j], f.y[j], X0, Y0) + Wide(f.tieLeft[i]) - 1;
        stepA[i] = Wide(f.y[i] - f.y[j]) * S;
        stepB[i] = Wide(f.x[j] - f.x[i]) * S;
    }
    const double zStep = f.gy * double(S);
    const size_t columns = size_t(q.b1 - q.b0 + 1);
    int64_t X = X0;
    for (int32_t a = q.a0; a <= q.a1; ++a, X += S) {
        const size_t s = size_t(a - l.a0);
        std::vector<std::pair<int32_t, double>>& hits = mStripHits[s];
        size_t& n = mStripHitCount[s];
        if (n + columns > hits.size()) hits.resize(2 * (n + columns));
        Wide g[3] = {row[0], row[1], row[2]};
        double z = f.plane(X, Y0);  // stepped as rowHeight() steps it
        for (int32_t b = q.b0; b <= q.b1; ++b, z += zStep) {
            const int64_t signs = int64_t(g[0] >> 64) | int64_t(g[1] >> 64) | int64_t(g[2] >> 64);
            hits[n] = {b, std::min(std::max(z, f.zMin), f.zMax)};
            n += signs >= 0;
            for (int i = 0; i < 3; ++i) g[i] += stepB[i];
        }
        for (int i = 0; i < 3; ++i) row[i] += stepA[i];
    }
}

inline int32_t PosedMesh::raster(int32_t a)
{
    if (!mBinned) bin();
    const PosedLattice& l = mLattice;
    const size_t s = size_t(a - l.a0);
    // Every cluster binned at this strip or one before: all of this strip's triangles.
    const std::vector<uint32_t>& order = mMesh->tree.order();
    for (; mSwept <= s; ++mSwept)
        for (size_t n = mBinStart[mSwept]; n < mBinStart[mSwept + 1]; ++n) {
            const TriangleTree::Cluster& cluster = mMesh->clusters[mBin[n]];
            for (uint32_t k = cluster.first; k < cluster.first + cluster.count; ++k)
                if (const Posed* q = triangle(order[k])) sweep(*q);
        }

    // The heights by column b (counting sort), each column's in increasing order.
    const std::vector<std::pair<int32_t, double>>& hits = mStripHits[s];
    const size_t count = mStripHitCount[s];
    const size_t nb = size_t(std::max(l.b1 - l.b0 + 1, 0));
    const size_t at = mColumnStart.size(), base = mHeights.size();
    mColumnStart.resize(at + nb + 1);
    uint32_t* start = mColumnStart.data() + at;
    std::fill(start, start + nb + 1, 0u);
    for (size_t h = 0; h < count; ++h) ++start[size_t(hits[h].first - l.b0) + 1];
    start[0] = uint32_t(base);
    for (size_t c = 1; c <= nb; ++c) start[c] += start[c - 1];
    mHeights.resize(base + count);
    for (size_t h = 0; h < count; ++h) mHeights[start[size_t(hits[h].first - l.b0)]++] = hits[h].second;
    for (size_t c = nb; c > 0; --c) start[c] = start[c - 1];
    start[0] = uint32_t(base);
    for (size_t c = 0; c < nb; ++c) {
        double* first = mHeights.data() + start[c];
        double* last = mHeights.data() + start[c + 1];
        for (double* p = first + 1; p < last; ++p)  // insertion sort: a few heights each
            for (double* q = p; q > first && q[-1] > q[0]; --q) std::swap(q[-1], q[0]);
    }
    mStripAt[s] = int32_t(at);
    return int32_t(at);
}

inline void PosedMesh::stripCrossings(int32_t a, int32_t b, const double*& first, const double*& last)
{
    int32_t at = mStripAt[size_t(a - mLattice.a0)];
    if (at < 0) at = raster(a);
    const size_t c = size_t(at) + size_t(b - mLattice.b0);
    first = mHeights.data() + mColumnStart[c];
    last = mHeights.data() + mColumnStart[c + 1];
}

inline void PosedMesh::crossings(int32_t a, int32_t b, const double*& first, const double*& last)
{
    // A few columns alone (remembered blockers), then by strips (a trial's scan): the
    // second column of a strip, or the fifth column in all, bins the strips.
    const size_t s = size_t(a - mLattice.a0);
    if (!mBinned && !mStripAsked[s] && mAlone < MAX_ALONE) {
        mStripAsked[s] = 1;
        ++mAlone;
        lineCrossings(a, b, mLine);
        first = mLine.data();
        last = first + mLine.size();
        return;
    }
    stripCrossings(a, b, first, last);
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
    // Inside from each odd crossing (inclusive) to the next (exclusive).
    const size_t first = runs.size();
    for (; c + 1 < end; c += 2) {
        const int32_t k0 = firstAtOrAbove(c[0]), k1 = firstAtOrAbove(c[1]) - 1;
        if (k0 > k1) continue;
        if (runs.size() > first && runs.back().z1 >= k0 - 1) runs.back().z1 = std::max(runs.back().z1, k1);
        else runs.push_back({k0, k1});
    }
}

} // namespace vdbpack::detail
