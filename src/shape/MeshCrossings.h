/// @file shape/MeshCrossings.h
/// @brief Private: where lines parallel to z cross a closed triangle mesh, decided
/// exactly. MeshShape's solid is the set of points with an odd number of crossings
/// below them on such a line (crossing parity).
///
/// The mesh is seen along the z axis of a frame: the body frame for single points
/// (BodyCrossings, here), the world axes of a pose for the voxeliser (shape/PosedMesh.h).
/// x and y of the vertices and of the lines are fixed-point integers, in units so fine
/// that every coordinate stays below 2^52 of them (the resolution of a double), and the
/// side of an edge a line passes on is decided exactly in 128-bit integers. A line
/// through an edge or a vertex is decided as the line through (x + e, y + e^2) for an
/// infinitesimal e > 0 (symbolic perturbation): that line meets no edge and no vertex,
/// so a line always crosses a closed mesh an even number of times, and a triangle seen
/// edge-on is crossed by no line. Heights are interpolated in double on a triangle's
/// plane and kept within its z range.
/// Precondition: the mesh is closed (validateMesh()); the orientation does not matter.
/// Immutable once built.
#pragma once

#include <vdbpack/Types.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vdbpack::detail {

using Triangles = std::vector<std::array<uint32_t, 3>>;

/// Exact products of fixed-point coordinates: |x| <= 2^52 keeps every edge value
/// below 2^107.
using Wide = __int128;

/// @return the binary exponent e of the fixed-point unit 2^-e that keeps |x| <= @a reach
///         below 2^52 units
inline int fixedExponent(double reach)
{
    int e = 0;
    std::frexp(reach, &e);  // reach < 2^e
    return 52 - e;
}

template <typename T>
inline T min3(T a, T b, T c) { return std::min(a, std::min(b, c)); }
template <typename T>
inline T max3(T a, T b, T c) { return std::max(a, std::max(b, c)); }

/// @return v (in fixed-point units, |v| <= 2^52) as an integer, rounded towards zero
inline int64_t toFixed(double v) { return int64_t(v); }

/// @return twice the signed area of (a, b, p): > 0 when p lies left of the edge a -> b
inline Wide edgeValue(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px, int64_t py)
{
    return Wide(bx - ax) * Wide(py - ay) - Wide(by - ay) * Wide(px - ax);
}

/// @return whether the perturbed point p + (e, e^2) lies left of an edge (dx, dy) whose
///         line passes through p itself: the sign of -dy e + dx e^2
inline bool tieLeftOf(int64_t dx, int64_t dy) { return (dy < 0) | ((dy == 0) & (dx > 0)); }

/// A triangle seen along z: x and y in fixed point, vertices counter-clockwise.
struct FlatTriangle {
    int64_t x[3], y[3];
    bool tieLeft[3];     ///< a point on the line of edge i (vertex i to i + 1) is left of it
    double z0, gx, gy;   ///< height (mm) at vertex 0 and its slopes (mm per unit) along x, y
    double zMin, zMax;   ///< the heights of the vertices (mm)

    /// Set from three vertices (x, y fixed point, z mm).
    /// @return false when the triangle is seen edge-on (zero area in xy): no line crosses it
    bool set(const int64_t* px, const int64_t* py, const double* pz)
    {
        // The orientation: the sign of twice the area u x v, in double where its rounding
        // (at most 2^-52 of |ux vy| + |uy vx|) cannot flip it, else exactly.
        const double ux = double(px[1] - px[0]), uy = double(py[1] - py[0]), uz = pz[1] - pz[0];
        const double vx = double(px[2] - px[0]), vy = double(py[2] - py[0]), vz = pz[2] - pz[0];
        const double t1 = ux * vy, t2 = uy * vx;
        double area = t1 - t2;
        if (!(std::abs(area) > 1e-15 * (std::abs(t1) + std::abs(t2)))) {
            const Wide exact = edgeValue(px[0], py[0], px[1], py[1], px[2], py[2]);
            if (exact == 0) return false;
            const Wide a = exact > 0 ? exact : -exact;
            const double magnitude = double(uint64_t(a >> 64)) * 18446744073709551616.0 + double(uint64_t(a));
            area = exact > 0 ? magnitude : -magnitude;
        }
        const bool ccw = area > 0;
        const int i1 = ccw ? 1 : 2, i2 = ccw ? 2 : 1;
        x[0] = px[0], x[1] = px[i1], x[2] = px[i2];
        y[0] = py[0], y[1] = py[i1], y[2] = py[i2];
        for (int i = 0; i < 3; ++i) {
            const int j = i == 2 ? 0 : i + 1;
            tieLeft[i] = tieLeftOf(x[j] - x[i], y[j] - y[i]);
        }
        // Plane through the vertices: n = u x v, whose z is the area.
        const double inv = 1.0 / area;
        gx = -(uy * vz - uz * vy) * inv;
        gy = -(uz * vx - ux * vz) * inv;
        z0 = pz[0];
        zMin = min3(pz[0], pz[1], pz[2]);
        zMax = max3(pz[0], pz[1], pz[2]);
        return true;
    }

    /// @return true when the line along z through (px, py) crosses the triangle
    bool covers(int64_t px, int64_t py) const
    {
        for (int i = 0; i < 3; ++i) {
            const int j = i == 2 ? 0 : i + 1;
            const Wide e = edgeValue(x[i], y[i], x[j], y[j], px, py);
            if (!(e > 0 || (e == 0 && tieLeft[i]))) return false;
        }
        return true;
    }

    /// @return the height (mm) of the triangle's plane above (px, py)
    double plane(int64_t px, int64_t py) const { return z0 + gx * double(px - x[0]) + gy * double(py - y[0]); }
    /// @return the height (mm) where the line through (px, py) crosses the triangle: its
    ///         plane's, kept within its z range
    double height(int64_t px, int64_t py) const { return std::min(std::max(plane(px, py), zMin), zMax); }

    int64_t xMin() const { return min3(x[0], x[1], x[2]); }
    int64_t xMax() const { return max3(x[0], x[1], x[2]); }
    int64_t yMin() const { return min3(y[0], y[1], y[2]); }
    int64_t yMax() const { return max3(y[0], y[1], y[2]); }
};

/// @return floor(v / 2^k) and ceil(v / 2^k)
inline int64_t floorShift(int64_t v, int k) { return v >> k; }
inline int64_t ceilShift(int64_t v, int k) { return -((-v) >> k); }

/// The mesh in its own frame, for single points and lines along body z: the triangles
/// binned by a grid of square cells in xy.
class BodyCrossings {
public:
    /// @param points     vertices (mm), within @a reach of the origin in x and y
    /// @param triangles  a closed mesh on @a points
    /// @param reach      bound on |x| and |y| of every vertex (mm), > 0
    BodyCrossings(const std::vector<Vec3d>& points, const Triangles& triangles, double reach);

    /// @return true when the point has an odd number of crossings at or below it on its
    ///         line along z
    bool inside(const Vec3d& p) const;

    /// The heights (mm) where the line along z through (x, y) crosses the mesh, in
    /// increasing order (an even number), into @a out (cleared first).
    void crossings(double x, double y, std::vector<double>& out) const;

private:
    /// @return the triangles of the cell holding (X, Y) as [first, last), or false
    bool cell(double x, double y, int64_t& X, int64_t& Y, const uint32_t*& first, const uint32_t*& last) const;

    double mReach, mScale;
    int mShift = 0;                 // cells are 2^mShift units wide
    int64_t mX0 = 0, mY0 = 0, mX1 = 0, mY1 = 0;  // the vertices' box (units)
    int32_t mNx = 0, mNy = 0;
    std::vector<FlatTriangle> mTriangles;
    std::vector<uint32_t> mStart, mIndex;  // triangles of cell c: mIndex[mStart[c] .. mStart[c + 1])
};

// ---------------------------------------------------------------------------------------
// BodyCrossings

inline BodyCrossings::BodyCrossings(const std::vector<Vec3d>& points, const Triangles& triangles, double reach)
    : mReach(2.0 * reach), mScale(std::ldexp(1.0, fixedExponent(2.0 * reach)))
{
    // Vertices and triangles in fixed point (queries reach twice as far: no overflow).
    std::vector<int64_t> X(points.size()), Y(points.size());
    for (size_t v = 0; v < points.size(); ++v) {
        X[v] = toFixed(points[v].x() * mScale);
        Y[v] = toFixed(points[v].y() * mScale);
    }
    mTriangles.reserve(triangles.size());
    for (const auto& t : triangles) {
        const int64_t tx[3] = {X[t[0]], X[t[1]], X[t[2]]}, ty[3] = {Y[t[0]], Y[t[1]], Y[t[2]]};
        const double tz[3] = {points[t[0]].z(), points[t[1]].z(), points[t[2]].z()};
        FlatTriangle f;
        if (f.set(tx, ty, tz)) mTriangles.push_back(f);
    }
    if (mTriangles.empty()) return;  // a mesh seen edge-on only has no inside

    // Cells about as wide as the triangles: as many cells as triangles over the box.
    mX0 = mX1 = mTriangles[0].x[0];
    mY0 = mY1 = mTriangles[0].y[0];
    for (const FlatTriangle& f : mTriangles) {
        mX0 = std::min(mX0, f.xMin()), mX1 = std::max(mX1, f.xMax());
        mY0 = std::min(mY0, f.yMin()), mY1 = std::max(mY1, f.yMax());
    }
    const double side = std::sqrt(double(mX1 - mX0) * double(mY1 - mY0) / double(mTriangles.size()));
    mShift = std::max(0, int(std::ceil(std::log2(std::max(side, 1.0)))));
    while (((mX1 - mX0) >> mShift) >= 1024 || ((mY1 - mY0) >> mShift) >= 1024) ++mShift;
    mNx = int32_t(((mX1 - mX0) >> mShift) + 1);
    mNy = int32_t(((mY1 - mY0) >> mShift) + 1);

    // Bin each triangle into every cell its box touches (counting sort).
    mStart.assign(size_t(mNx) * size_t(mNy) + 1, 0);
    auto forCells = [&](const FlatTriangle& f, auto&& g) {
        for (int64_t cx = (f.xMin() - mX0) >> mShift; cx <= (f.xMax() - mX0) >> mShift; ++cx)
            for (int64_t cy = (f.yMin() - mY0) >> mShift; cy <= (f.yMax() - mY0) >> mShift; ++cy)
                g(size_t(cx) * size_t(mNy) + size_t(cy));
    };
    for (const FlatTriangle& f : mTriangles) forCells(f, [&](size_t c) { ++mStart[c + 1]; });
    for (size_t c = 1; c < mStart.size(); ++c) mStart[c] += mStart[c - 1];
    mIndex.resize(mStart.back());
    std::vector<uint32_t> fill(mStart.begin(), mStart.end() - 1);
    for (size_t t = 0; t < mTriangles.size(); ++t)
        forCells(mTriangles[t], [&](size_t c) { mIndex[fill[c]++] = uint32_t(t); });
}

inline bool BodyCrossings::cell(double x, double y, int64_t& X, int64_t& Y, const uint32_t*& first,
                                const uint32_t*& last) const
{
    if (!(std::abs(x) <= mReach && std::abs(y) <= mReach) || mTriangles.empty()) return false;
    X = toFixed(x * mScale);
    Y = toFixed(y * mScale);
    if (X < mX0 || X > mX1 || Y < mY0 || Y > mY1) return false;
    const size_t c = size_t((X - mX0) >> mShift) * size_t(mNy) + size_t((Y - mY0) >> mShift);
    first = mIndex.data() + mStart[c];
    last = mIndex.data() + mStart[c + 1];
    return true;
}

inline bool BodyCrossings::inside(const Vec3d& p) const
{
    int64_t X, Y;
    const uint32_t *t, *end;
    if (!cell(p.x(), p.y(), X, Y, t, end)) return false;
    bool odd = false;
    for (; t != end; ++t) {
        const FlatTriangle& f = mTriangles[*t];
        if (f.covers(X, Y) && f.height(X, Y) <= p.z()) odd = !odd;
    }
    return odd;
}

inline void BodyCrossings::crossings(double x, double y, std::vector<double>& out) const
{
    out.clear();
    int64_t X, Y;
    const uint32_t *t, *end;
    if (!cell(x, y, X, Y, t, end)) return;
    for (; t != end; ++t) {
        const FlatTriangle& f = mTriangles[*t];
        if (f.covers(X, Y)) out.push_back(f.height(X, Y));
    }
    std::sort(out.begin(), out.end());
    assert(out.size() % 2 == 0 && "a line crosses a closed mesh an even number of times");
}

} // namespace vdbpack::detail
