/// @file packing/Probe.h
/// @brief Overlap probes of voxel sets against the occupancy grid.
#pragma once

#include "packing/Occupancy.h"

#include <vdbpack/grid/VoxelSet.h>

#include <algorithm>
#include <cstdint>

namespace vdbpack::detail {

inline Ijk offsetIjk(const Ijk& a, int axis, int sign)
{
    Ijk b = a;
    (axis == 0 ? b.i : axis == 1 ? b.j : b.k) += sign;
    return b;
}

/// Runs of column (i, j) (absolute) of set @a s placed at anchor @a at; empty when outside.
inline void columnRuns(const VoxelSet& s, const Ijk& at, int32_t i, int32_t j, const Span*& b, const Span*& e)
{
    const int32_t a = i - at.i - s.i0(), c = j - at.j - s.j0();
    if (a < 0 || c < 0 || a >= s.ni() || c >= s.nj()) {
        b = e = nullptr;
        return;
    }
    b = s.columnBegin(a, c);
    e = s.columnEnd(a, c);
}

/// @return true when voxel k of column (i, j) belongs to @a s placed at @a at
inline bool setContains(const VoxelSet& s, const Ijk& at, int32_t i, int32_t j, int32_t k)
{
    const Span *b, *e;
    columnRuns(s, at, i, j, b, e);
    for (; b != e; ++b) {
        if (k < b->z0 + at.k) return false;
        if (k <= b->z1 + at.k) return true;
    }
    return false;
}

/// @return the voxels of column (i, j) of @a s placed at @a at that lie in the 64 voxels
///         from @a base, as the bits of one occupancy word (bit n: voxel base + n)
inline uint64_t setBitsInWord(const VoxelSet& s, const Ijk& at, int32_t i, int32_t j, int32_t base)
{
    const Span *b, *e;
    columnRuns(s, at, i, j, b, e);
    uint64_t bits = 0;
    for (; b != e; ++b) {
        const int32_t lo = std::max(b->z0 + at.k - base, 0), hi = std::min(b->z1 + at.k - base, 63);
        if (lo <= hi) bits |= bitRange(lo, hi);
    }
    return bits;
}

/// Call f(z0, z1) for every maximal piece of the runs [ra, raEnd) (shifted by ak) that
/// is not covered by the runs [rb, rbEnd) (shifted by bk). Both lists are sorted.
/// f returns false to stop. @return false when f stopped it
template <typename F>
bool forEachRunDifference(const Span* ra, const Span* raEnd, int32_t ak, const Span* rb, const Span* rbEnd,
                          int32_t bk, F&& f)
{
    for (; ra != raEnd; ++ra) {
        const int32_t x0 = ra->z0 + ak, x1 = ra->z1 + ak;
        while (rb != rbEnd && rb->z1 + bk < x0) ++rb;
        int32_t cur = x0;
        for (const Span* q = rb; q != rbEnd && q->z0 + bk <= x1 && cur <= x1; ++q) {
            const int32_t q0 = q->z0 + bk, q1 = q->z1 + bk;
            if (q0 > cur && !f(cur, q0 - 1)) return false;
            cur = std::max(cur, q1 + 1);
        }
        if (cur <= x1 && !f(cur, x1)) return false;
    }
    return true;
}

/// Probe one column (wi, wj): visit every occupied voxel of the runs [ra, raEnd) (shifted
/// by ak) that is not in [rb, rbEnd) (shifted by bk), except voxels of @a self placed at
/// @a s. f(i, j, k) returns false to stop. @return false when f stopped the probe
template <typename F>
bool probeColumn(const Occupancy& occ, int32_t wi, int32_t wj, const Span* ra, const Span* raEnd, int32_t ak,
                 const Span* rb, const Span* rbEnd, int32_t bk, const VoxelSet* self, const Ijk& s, F&& f)
{
    return forEachRunDifference(ra, raEnd, ak, rb, rbEnd, bk, [&](int32_t p0, int32_t p1) {
        uint64_t bits;
        int32_t base;
        if (occ.wordOf(wi, wj, p0, p1, bits, base)) {
            // The common case, one word: the own voxels masked out at once.
            if (bits && self) bits &= ~setBitsInWord(*self, s, wi, wj, base);
            for (; bits; bits &= bits - 1)
                if (!f(wi, wj, base + __builtin_ctzll(bits))) return false;
            return true;
        }
        if (!occ.any(wi, wj, p0, p1)) return true;
        return occ.forEachSet(wi, wj, p0, p1, [&](int32_t k) {
            if (self && setContains(*self, s, wi, wj, k)) return true;
            return f(wi, wj, k);
        });
    });
}

/// Visit every occupied voxel of (A placed at a) minus (B placed at b), except voxels
/// of (self placed at s). @a B and @a self may be null. f(i, j, k) returns false to
/// stop. @return false when f stopped the probe.
template <typename F>
bool probeDifference(const Occupancy& occ, const VoxelSet& A, const Ijk& a, const VoxelSet* B,
                     const Ijk& b, const VoxelSet* self, const Ijk& s, F&& f)
{
    for (int32_t ca = 0; ca < A.ni(); ++ca) {
        const int32_t wi = A.i0() + ca + a.i;
        for (int32_t cb = 0; cb < A.nj(); ++cb) {
            const Span* ra = A.columnBegin(ca, cb);
            const Span* raEnd = A.columnEnd(ca, cb);
            if (ra == raEnd) continue;
            const int32_t wj = A.j0() + cb + a.j;
            const Span *rb = nullptr, *rbEnd = nullptr;
            if (B) columnRuns(*B, b, wi, wj, rb, rbEnd);
            if (!probeColumn(occ, wi, wj, ra, raEnd, a.k, rb, rbEnd, b.k, self, s, f)) return false;
        }
    }
    return true;
}

/// @return true when the voxel beyond run @a r of a column [r0, rEnd) in direction
///         @a sign along z (below it for -1) is the set's own: the next run touches it
inline bool runTouchesNext(const Span* r, const Span* r0, const Span* rEnd, int sign)
{
    return sign < 0 ? (r != r0 && (r - 1)->z1 == r->z0 - 1) : (r + 1 != rEnd && (r + 1)->z0 == r->z1 + 1);
}

/// probeDifference() of a unit move along z: (A placed at a + sign z) minus (A placed at
/// a) is one voxel per run, below each run (sign -1) or above it (+1), unless a
/// neighbouring run of the column holds it, so it is visited without computing
/// differences, in the same order and with the same calls of f.
template <typename F>
bool probeVerticalMove(const Occupancy& occ, const VoxelSet& A, const Ijk& a, int sign, const VoxelSet* self,
                       const Ijk& s, F&& f)
{
    for (int32_t ca = 0; ca < A.ni(); ++ca) {
        const int32_t wi = A.i0() + ca + a.i;
        for (int32_t cb = 0; cb < A.nj(); ++cb) {
            const Span* r = A.columnBegin(ca, cb);
            const Span* rEnd = A.columnEnd(ca, cb);
            if (r == rEnd) continue;
            const int32_t wj = A.j0() + cb + a.j;
            for (const Span* r0 = r; r != rEnd; ++r) {
                if (runTouchesNext(r, r0, rEnd, sign)) continue;
                const int32_t k = (sign < 0 ? r->z0 - 1 : r->z1 + 1) + a.k;
                if (!occ.any(wi, wj, k, k)) continue;
                if (self && setContains(*self, s, wi, wj, k)) continue;
                if (!f(wi, wj, k)) return false;
            }
        }
    }
    return true;
}

/// How moveSet() writes: alone (chunks allocated as needed), or at the same time as other
/// moveSet() calls that write other columns (Occupancy::writeAllocated(): every chunk
/// written must be allocated).
enum class WriteMode { Exclusive, OwnColumns };

/// Move a body in the occupancy from (A placed at a) to (B placed at b), writing only
/// the voxels that change, in the columns i = @a iLo .. @a iHi (world indices) only.
/// With WriteMode::OwnColumns calls for disjoint ranges of i may run in parallel.
inline void moveSet(Occupancy& occ, const VoxelSet& A, const Ijk& a, const VoxelSet& B, const Ijk& b,
                    WriteMode mode = WriteMode::Exclusive, int32_t iLo = INT32_MIN, int32_t iHi = INT32_MAX)
{
    auto update = [&occ, mode, iLo, iHi](const VoxelSet& X, const Ijk& x, const VoxelSet& Y, const Ijk& y, bool value) {
        const int32_t first = X.i0() + x.i;
        const int64_t c0 = std::max<int64_t>(0, int64_t(iLo) - first);
        const int64_t c1 = std::min<int64_t>(X.ni(), int64_t(iHi) - first + 1);
        for (int32_t ca = int32_t(c0); ca < c1; ++ca) {
            const int32_t wi = first + ca;
            for (int32_t cb = 0; cb < X.nj(); ++cb) {
                const Span* rx = X.columnBegin(ca, cb);
                const Span* rxEnd = X.columnEnd(ca, cb);
                if (rx == rxEnd) continue;
                const int32_t wj = X.j0() + cb + x.j;
                const Span *ry, *ryEnd;
                columnRuns(Y, y, wi, wj, ry, ryEnd);
                forEachRunDifference(rx, rxEnd, x.k, ry, ryEnd, y.k, [&](int32_t z0, int32_t z1) {
                    if (mode == WriteMode::OwnColumns) occ.writeAllocated(wi, wj, z0, z1, value);
                    else occ.write(wi, wj, z0, z1, value);
                    return true;
                });
            }
        }
    };
    update(A, a, B, b, false); // A \ B leaves
    update(B, b, A, a, true);  // B \ A arrives
}

/// Set (value true) or clear the voxels of @a A placed at @a a.
inline void writeSet(Occupancy& occ, const VoxelSet& A, const Ijk& a, bool value)
{
    A.forEachRun([&](int32_t i, int32_t j, int32_t z0, int32_t z1) {
        if (value) occ.set(i + a.i, j + a.j, z0 + a.k, z1 + a.k);
        else occ.clear(i + a.i, j + a.j, z0 + a.k, z1 + a.k);
    });
}

} // namespace vdbpack::detail
