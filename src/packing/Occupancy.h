/// @file packing/Occupancy.h
/// @brief The engine's occupancy: one bit per voxel, stored along z in 64-voxel words per
/// (i, j) column, in z-chunks allocated only when something is written there.
///
/// Why not an OpenVDB tree here: a unit-move trial probes one short z-range per column of
/// the pellet (about 3,300 columns for a 64-voxel ring), and a word-per-column layout
/// answers each probe with one or two word reads, several times faster than a tree
/// accessor that changes leaf every eight columns (docs/engine.md has the measurements).
/// Empty space above the bed costs nothing (chunks are allocated lazily), like a sparse
/// grid; the container and the output stay OpenVDB grids.
///
/// Everything outside the domain box counts as occupied (an impenetrable lid and walls),
/// and so does everything above the ready top (readyTop()): the engine writes the
/// container into the grid only up to a height no pellet can reach in the next step and
/// raises it as the bed grows, so the empty part of a tall column costs nothing.
/// Reads are thread-safe. Writes must not run concurrently with anything, except
/// writeAllocated() calls for different columns (the commits' stripes).
#pragma once

#include <vdbpack/Types.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace vdbpack::detail {

/// Bit mask of bits [a, b] of a word (0 <= a <= b <= 63).
inline uint64_t bitRange(int a, int b)
{
    const uint64_t hi = (b >= 63) ? ~uint64_t(0) : ((uint64_t(1) << (b + 1)) - 1);
    return hi & ~((uint64_t(1) << a) - 1);
}

class Occupancy {
public:
    /// Domain: columns [i0, i0 + ni) x [j0, j0 + nj), z in [k0, k1].
    Occupancy(int32_t i0, int32_t j0, int32_t ni, int32_t nj, int32_t k0, int32_t k1);

    int32_t i0() const { return mI0; }
    int32_t j0() const { return mJ0; }
    int32_t ni() const { return mNi; }
    int32_t nj() const { return mNj; }
    int32_t k0() const { return mK0; }
    int32_t k1() const { return mK1; }
    /// @return the highest voxel index below which the grid holds everything (k1() unless
    ///         lowered); reads above it answer "occupied", like the lid
    int32_t readyTop() const { return mReadyK1; }
    /// Set the ready top (clamped to [k0() - 1, k1()]).
    void setReadyTop(int32_t k) { mReadyK1 = std::clamp(k, mK0 - 1, mK1); }
    /// @return true when a read since clearReadAboveReady() reached above a ready top
    ///         that lies below k1(): its answer "occupied" may differ from the full grid's
    bool readAboveReady() const { return mReadAboveReady.load(std::memory_order_relaxed); }
    void clearReadAboveReady() { mReadAboveReady.store(false, std::memory_order_relaxed); }

    /// @return true when column (i, j) lies in the domain
    bool inColumns(int32_t i, int32_t j) const
    {
        return i >= mI0 && j >= mJ0 && i < mI0 + mNi && j < mJ0 + mNj;
    }

    /// @return true when any voxel of [z0, z1] in column (i, j) is occupied (or outside)
    bool any(int32_t i, int32_t j, int32_t z0, int32_t z1) const;

    /// Call f(k) for every occupied (or outside-the-domain) voxel k in [z0, z1] of column
    /// (i, j), in increasing k, until f returns false. @return false when f stopped it
    template <typename F>
    bool forEachSet(int32_t i, int32_t j, int32_t z0, int32_t z1, F&& f) const;

    /// forEachSet() in decreasing k when @a down, else increasing, that does not note reads
    /// above the ready top: for a probe that reads ahead of the trials it stands for, and
    /// notes (with any()) only the read its trials would have made. forEachSet() is this
    /// scan upwards with the note.
    template <typename F>
    bool scanSet(int32_t i, int32_t j, int32_t z0, int32_t z1, bool down, F&& f) const;

    /// The bits of voxels [z0, z1] of column (i, j) when they lie in one allocated word
    /// below the ready top (bit n of @a bits is voxel @a base + n): the common case of
    /// scanSet(), answered with one read. @return false when it is not that case
    bool wordOf(int32_t i, int32_t j, int32_t z0, int32_t z1, uint64_t& bits, int32_t& base) const
    {
        if (!inColumns(i, j) || z0 < mK0 || z1 > mReadyK1 || z0 > z1) return false;
        const int32_t a = z0 - mK0, b = z1 - mK0;
        if ((a >> 6) != (b >> 6)) return false;
        const uint64_t* w = mChunks[size_t(a >> 6)].get();
        if (!w) return false;
        bits = w[columnIndex(i, j)] & bitRange(a & 63, b & 63);
        base = mK0 + ((a >> 6) << 6);
        return true;
    }

    void set(int32_t i, int32_t j, int32_t z0, int32_t z1) { write(i, j, z0, z1, true); }
    void clear(int32_t i, int32_t j, int32_t z0, int32_t z1) { write(i, j, z0, z1, false); }
    /// Set (@a value true) or clear voxels [z0, z1] of column (i, j), allocating chunks as
    /// needed. The common case of a unit move, one allocated word, is inline.
    void write(int32_t i, int32_t j, int32_t z0, int32_t z1, bool value)
    {
        if (!writeInOneWord(i, j, z0, z1, value)) writeSlow(i, j, z0, z1, value);
    }

    /// write() that allocates nothing, so that calls for different columns may run at the
    /// same time (a column's words are written by the thread that owns the column; the
    /// commits split the columns into stripes, packing/Commit.cpp). Every chunk the range
    /// touches must be allocated (allocateThrough()); outside the domain nothing is
    /// written, as with write().
    /// @throws Error when a chunk is not allocated
    void writeAllocated(int32_t i, int32_t j, int32_t z0, int32_t z1, bool value)
    {
        if (!writeInOneWord(i, j, z0, z1, value)) writeAllocatedSlow(i, j, z0, z1, value);
    }

    /// Allocate the chunks holding voxels up to @a k (so that writeAllocated() can write there).
    void allocateThrough(int32_t k);

    /// @return bytes allocated for chunks
    size_t memoryBytes() const;

private:
    /// The common case of both writes: a range inside the domain and inside one allocated
    /// word. @return false when it is not that case (nothing written)
    bool writeInOneWord(int32_t i, int32_t j, int32_t z0, int32_t z1, bool value)
    {
        if (!inColumns(i, j) || z0 < mK0 || z1 > mK1 || z0 > z1) return false;
        const int32_t a = z0 - mK0, b = z1 - mK0;
        if ((a >> 6) != (b >> 6)) return false;
        uint64_t* w = mChunks[size_t(a >> 6)].get();
        if (!w) return false;
        const uint64_t m = bitRange(a & 63, b & 63);
        uint64_t& word = w[columnIndex(i, j)];
        word = value ? (word | m) : (word & ~m);
        return true;
    }
    void writeSlow(int32_t i, int32_t j, int32_t z0, int32_t z1, bool value);
    void writeAllocatedSlow(int32_t i, int32_t j, int32_t z0, int32_t z1, bool value);
    const uint64_t* chunk(int32_t c) const
    {
        return c >= 0 && c < int32_t(mChunks.size()) ? mChunks[size_t(c)].get() : nullptr;
    }
    size_t columnIndex(int32_t i, int32_t j) const { return size_t(i - mI0) * size_t(mNj) + size_t(j - mJ0); }

    int32_t mI0, mJ0, mNi, mNj, mK0, mK1;
    int32_t mReadyK1; ///< reads above it are occupied (readyTop())
    mutable std::atomic<bool> mReadAboveReady{false};

    /// A read reached above the ready top: remember it when the domain goes higher.
    void noteAboveReady() const
    {
        if (mReadyK1 < mK1) mReadAboveReady.store(true, std::memory_order_relaxed);
    }
    std::vector<std::unique_ptr<uint64_t[]>> mChunks; ///< chunk c: bits k0 + 64 c .. + 63 of every column
};

inline bool Occupancy::any(int32_t i, int32_t j, int32_t z0, int32_t z1) const
{
    if (z0 > z1) return false;
    if (!inColumns(i, j) || z0 < mK0) return true;
    if (z1 > mReadyK1) {
        noteAboveReady();
        return true;
    }
    const size_t col = columnIndex(i, j);
    const int32_t a = z0 - mK0, b = z1 - mK0;
    for (int32_t c = a >> 6; c <= (b >> 6); ++c) {
        const uint64_t* w = chunk(c);
        if (!w) continue;
        const int lo = (c == (a >> 6)) ? (a & 63) : 0;
        const int hi = (c == (b >> 6)) ? (b & 63) : 63;
        if (w[col] & bitRange(lo, hi)) return true;
    }
    return false;
}

template <typename F>
bool Occupancy::forEachSet(int32_t i, int32_t j, int32_t z0, int32_t z1, F&& f) const
{
    // scanSet() upwards, noting the read above the ready top as any() does (in the
    // columns only) when the scan gets there.
    const bool inside = inColumns(i, j);
    bool noted = false;
    return scanSet(i, j, z0, z1, false, [&](int32_t k) {
        if (inside && !noted && k > mReadyK1) {
            noteAboveReady();
            noted = true;
        }
        return f(k);
    });
}

template <typename F>
bool Occupancy::scanSet(int32_t i, int32_t j, int32_t z0, int32_t z1, bool down, F&& f) const
{
    // Voxels [lo, hi] that all count as occupied, in the scan's order.
    auto all = [&](int32_t lo, int32_t hi) {
        if (down) {
            for (int32_t k = hi; k >= lo; --k)
                if (!f(k)) return false;
        } else {
            for (int32_t k = lo; k <= hi; ++k)
                if (!f(k)) return false;
        }
        return true;
    };
    if (z0 > z1) return true;
    if (!inColumns(i, j)) return all(z0, z1);
    const size_t col = columnIndex(i, j);
    const int32_t a = std::max(z0, mK0) - mK0, b = std::min(z1, mReadyK1) - mK0;
    auto bits = [&]() {
        if (a > b) return true;
        for (int32_t n = 0, c0 = a >> 6, c1 = b >> 6; n <= c1 - c0; ++n) {
            const int32_t c = down ? c1 - n : c0 + n;
            const uint64_t* w = chunk(c);
            if (!w) continue;
            uint64_t word = w[col] & bitRange(c == c0 ? (a & 63) : 0, c == c1 ? (b & 63) : 63);
            while (word) {
                const int bit = down ? 63 - __builtin_clzll(word) : __builtin_ctzll(word);
                if (!f(mK0 + (c << 6) + bit)) return false;
                word &= ~(uint64_t(1) << bit);
            }
        }
        return true;
    };
    const int32_t belowHi = std::min(z1, mK0 - 1), aboveLo = std::max(z0, mReadyK1 + 1);
    if (down) return all(aboveLo, z1) && bits() && all(z0, belowHi);
    return all(z0, belowHi) && bits() && all(aboveLo, z1);
}

} // namespace vdbpack::detail
