/// @file analysis/Measure.h
/// @brief The measuring engine behind measureSolidGrid() and analyzeLabels(): a source that
/// reports solid voxels chunk by chunk (from TBB worker threads) and the per-thread
/// tally that bins them by axial layer and radial ring. Private to the library.
#pragma once

#include <vdbpack/Format.h>
#include <vdbpack/analysis/Voidage.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <unordered_set>
#include <vector>

namespace vdbpack::detail {

/// The column's cross-section on the lattice: for every (i, j) column of voxels, the
/// radial ring that holds its centre, whether the centre is inside a tube, and (with
/// d_pv known) its structure band.
struct CrossSection {
    /// Structure bands: wall class x 3 + tube class, where a class is 0 within 0.5 d_pv
    /// (of the wall, of the nearest tube surface), 1 within 1 d_pv, 2 beyond.
    static constexpr int BANDS = 9;

    int32_t i0 = 0, j0 = 0; ///< first column index
    int32_t ni = 0, nj = 0; ///< columns along i and j
    int rings = 0;
    double ringWidth = 0;   ///< mm
    /// 0: centre outside the column (r >= R); n + 1: free, in ring n; -(n + 1): in a tube, ring n
    std::vector<int16_t> cell;
    /// band of each free column (-1 elsewhere); empty when d_pv is unknown
    std::vector<int8_t> band;
    std::vector<long long> ringCells;     ///< voxel columns per ring (tubes included)
    std::vector<long long> ringTubeCells; ///< of those, inside tubes
    long long freeCells = 0;              ///< columns inside R and outside every tube
    long long bandCells[BANDS] = {};      ///< free columns per band

    /// @return the index of column (i, j) into cell and band, or -1 outside the table
    ptrdiff_t index(int32_t i, int32_t j) const
    {
        const uint32_t a = uint32_t(i - i0), b = uint32_t(j - j0);
        if (a >= uint32_t(ni) || b >= uint32_t(nj)) return -1;
        return ptrdiff_t(size_t(a) * size_t(nj) + b);
    }
    int code(int32_t i, int32_t j) const
    {
        const ptrdiff_t n = index(i, j);
        return n < 0 ? 0 : cell[size_t(n)];
    }
};

/// The cross-section of @a geometry's column in @a rings rings (and its bands when
/// geometry.dpv > 0).
/// @throws AnalysisError when a ring would be narrower than one voxel
CrossSection makeCrossSection(const BedGeometry& geometry, int rings);

/// Voxel count and index sums of one pellet (its centre of mass in index space).
struct PelletSums {
    long long voxels = 0;
    double si = 0, sj = 0, sk = 0;
};

/// What one thread has seen: solid voxels per (layer, ring), per pellet, and contacts.
class Tally {
public:
    Tally(const CrossSection& cs, int32_t kBase, int layers);

    /// A solid voxel; @a id > 0 is its pellet (0: solid without id).
    void solid(int32_t i, int32_t j, int32_t k, int32_t id)
    {
        if (id > 0) {
            if (size_t(id) >= mPellets.size()) mPellets.resize(size_t(id) + 1);
            PelletSums& p = mPellets[size_t(id)];
            ++p.voxels;
            p.si += i;
            p.sj += j;
            p.sk += k;
        }
        const ptrdiff_t n = mCs->index(i, j);
        if (n < 0) return;
        const int c = mCs->cell[size_t(n)];
        if (c <= 0) return; // outside the column or inside a tube: never solid
        const int32_t t = k - mKBase;
        if (t < 0 || t >= mLayers) return;
        ++mCounts[size_t(t) * size_t(mCs->rings) + size_t(c - 1)];
        if (!mBandCounts.empty()) ++mBandCounts[size_t(t) * CrossSection::BANDS + size_t(mCs->band[size_t(n)])];
    }

    /// Voxels of pellets @a a and @a b (both > 0, a != b) share a face.
    void contact(int32_t a, int32_t b)
    {
        if (a > b) std::swap(a, b);
        mPairs.insert((uint64_t(uint32_t(a)) << 32) | uint64_t(uint32_t(b)));
    }

    void merge(const Tally& other);

    const CrossSection* mCs;
    int32_t mKBase;
    int mLayers;
    std::vector<long long> mCounts; ///< [layer * rings + ring]
    std::vector<long long> mBandCounts; ///< [layer * BANDS + band]; empty without bands
    std::vector<PelletSums> mPellets;
    std::unordered_set<uint64_t> mPairs;
};

/// A solid that can be visited in independent chunks (leaves, layers) from TBB threads.
class SolidSource {
public:
    virtual ~SolidSource() = default;
    /// @return true when the solid carries pellet ids (contacts are reported)
    virtual bool hasIds() const = 0;
    /// Inclusive k range of the solid voxels; kMin > kMax when there are none.
    virtual void kRange(int32_t& kMin, int32_t& kMax) const = 0;
    virtual size_t chunkCount() const = 0;
    /// Report every solid voxel of chunk @a c to @a tally, and (with ids) every pair of
    /// different ids across the +x, +y and +z face of each of its voxels.
    virtual void visit(size_t c, Tally& tally) const = 0;
};

/// Measure the solid: everything of VoidageResult except source, solidGrid,
/// geometrySource, pelletsSource, images and the structure figures that need shapes
/// (structureFigures() adds those).
VoidageResult measure(const SolidSource& source, const BedGeometry& geometry, const AnalysisParams& params,
                      const std::vector<PelletRecord>* poses, int orientationBins);

/// The band voidages of the structure figures over the voxel layers [t0, t1) of @a total
/// (t counted from the base), into @a s.
void bandVoidages(const CrossSection& cs, const Tally& total, long t0, long t1, StructureStats& s);

/// Label of voxel (i, j, k): > 0 solid (a pellet id, or 1 without ids). Thread-safe.
using LabelFn = std::function<int32_t(int32_t i, int32_t j, int32_t k)>;

/// Add to @a result the structure figures that need the pellets: the envelope solid
/// share (needs @a kinds; poses with several kinds), the hole occupancy (needs poses,
/// kinds and @a label) and the tilt histogram (needs poses). Missing input leaves a
/// figure unavailable with a note.
void structureFigures(VoidageResult& result, const std::vector<PelletRecord>* poses,
                      const std::vector<PelletKindShape>* kinds, const LabelFn& label);

/// First minimum of a radial profile from the wall and the first peak after it (rules
/// in docs/analysis.md); @a dpv <= 0 uses local extrema of a 3-ring moving average.
void radialExtrema(const std::vector<RadialRing>& rings, double dpv, ProfilePoint& minimum, ProfilePoint& peak);

} // namespace vdbpack::detail
