/// @file packing/Occupancy.cpp
#include "packing/Occupancy.h"

#include <vdbpack/Error.h>

#include <algorithm>
#include <string>

namespace vdbpack::detail {

Occupancy::Occupancy(int32_t i0, int32_t j0, int32_t ni, int32_t nj, int32_t k0, int32_t k1)
    : mI0(i0), mJ0(j0), mNi(ni), mNj(nj), mK0(k0), mK1(k1), mReadyK1(k1)
{
    if (ni <= 0 || nj <= 0 || k1 < k0) throw Error("occupancy: empty packing domain");
    mChunks.resize(size_t((k1 - k0) / 64 + 1));
}

void Occupancy::writeSlow(int32_t i, int32_t j, int32_t z0, int32_t z1, bool value)
{
    if (!inColumns(i, j)) return;
    z0 = std::max(z0, mK0);
    z1 = std::min(z1, mK1);
    if (z0 > z1) return;
    const size_t col = columnIndex(i, j);
    const int32_t a = z0 - mK0, b = z1 - mK0;
    for (int32_t c = a >> 6; c <= (b >> 6); ++c) {
        auto& ptr = mChunks[size_t(c)];
        if (!ptr) {
            if (!value) continue;
            ptr.reset(new uint64_t[size_t(mNi) * size_t(mNj)]());
        }
        const int lo = (c == (a >> 6)) ? (a & 63) : 0;
        const int hi = (c == (b >> 6)) ? (b & 63) : 63;
        if (value) ptr[col] |= bitRange(lo, hi);
        else ptr[col] &= ~bitRange(lo, hi);
    }
}

void Occupancy::writeAllocatedSlow(int32_t i, int32_t j, int32_t z0, int32_t z1, bool value)
{
    if (!inColumns(i, j)) return;
    z0 = std::max(z0, mK0);
    z1 = std::min(z1, mK1);
    if (z0 > z1) return;
    const size_t col = columnIndex(i, j);
    const int32_t a = z0 - mK0, b = z1 - mK0;
    // Every chunk first, so that a range reaching above them writes nothing.
    for (int32_t c = a >> 6; c <= (b >> 6); ++c)
        if (!mChunks[size_t(c)])
            throw Error("occupancy: write at voxel height " + std::to_string(mK0 + (c << 6)) +
                        " above the allocated chunks");
    for (int32_t c = a >> 6; c <= (b >> 6); ++c) {
        uint64_t* w = mChunks[size_t(c)].get();
        const int lo = (c == (a >> 6)) ? (a & 63) : 0;
        const int hi = (c == (b >> 6)) ? (b & 63) : 63;
        if (value) w[col] |= bitRange(lo, hi);
        else w[col] &= ~bitRange(lo, hi);
    }
}

void Occupancy::allocateThrough(int32_t k)
{
    const int32_t last = std::min(k, mK1) - mK0;
    for (int32_t c = 0; c <= (last >> 6) && last >= 0; ++c)
        if (!mChunks[size_t(c)]) mChunks[size_t(c)].reset(new uint64_t[size_t(mNi) * size_t(mNj)]());
}

size_t Occupancy::memoryBytes() const
{
    size_t n = 0;
    for (const auto& c : mChunks)
        if (c) n += size_t(mNi) * size_t(mNj) * sizeof(uint64_t);
    return n;
}

} // namespace vdbpack::detail
