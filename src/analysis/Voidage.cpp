/// @file analysis/Voidage.cpp
/// @brief The measuring engine: the parallel tally of solid voxels by layer and ring,
/// packing height, axial and radial profiles, bulk voidage and its bands, profile
/// extrema, contacts and the orientation histograms (definitions: docs/analysis.md).
#include "analysis/Measure.h"

#include <vdbpack/Error.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

namespace vdbpack {

namespace detail {

namespace {

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
constexpr double PI = 3.14159265358979323846;

double ratio(double a, double b) { return b > 0 ? a / b : NaN; }

/// World coordinate (mm) of the centre of voxel index n along an axis with offset c.
double centre(double n, double c, double h) { return (n + c) * h; }

} // namespace

namespace {

void checkGeometry(const BedGeometry& g, const AnalysisParams& p)
{
    auto bad = [](const std::string& what) { throw AnalysisError(what); };
    if (!(g.voxelSize > 0) || !std::isfinite(g.voxelSize))
        bad("the voxel size must be a positive number of mm, got " + formatNumber(g.voxelSize));
    if (!(g.innerRadius > 0) || !std::isfinite(g.innerRadius))
        bad("the column radius must be a positive number of mm, got " + formatNumber(g.innerRadius));
    if (p.rings < 1) bad("rings must be at least 1, got " + std::to_string(p.rings));
    if (p.sliceVoxels < 1) bad("the slice thickness must be at least 1 voxel, got " + std::to_string(p.sliceVoxels));
    if (!(p.endExclusion >= 0)) bad("the end exclusion must be >= 0 pellet diameters, got " + formatNumber(p.endExclusion));
    if (p.endExclusion > 0 && !(g.dpv > 0))
        bad("the end exclusion is given in pellet diameters d_pv, but d_pv is unknown: give the pellet diameter "
            "(--dpv MM) or no end exclusion (--end-exclusion 0)");
    if (g.height > 0 && p.height > g.height * (1 + 1e-9) + 1e-9)
        bad("the packing height " + formatNumber(p.height) + " mm is above the column, whose interior is " +
            formatNumber(g.height) + " mm tall");
    for (const Tube& t : g.tubes) {
        if (!(t.diameter > 0)) bad("a tube diameter must be > 0 mm, got " + formatNumber(t.diameter));
        if (std::hypot(t.x, t.y) + 0.5 * t.diameter > g.innerRadius * (1 + 1e-9))
            bad("the tube at (" + formatNumber(t.x) + ", " + formatNumber(t.y) + ") mm of diameter " +
                formatNumber(t.diameter) + " mm does not fit inside the column of radius " +
                formatNumber(g.innerRadius) + " mm");
    }
}

/// Median of a non-empty list.
double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace

/// First minimum and the peak after it (rules in docs/analysis.md).
void radialExtrema(const std::vector<RadialRing>& rings, double dpv, ProfilePoint& minimum, ProfilePoint& peakPoint)
{
    minimum = ProfilePoint();
    peakPoint = ProfilePoint();
    auto point = [&](size_t n) {
        ProfilePoint p;
        p.found = true;
        p.ring = int(n);
        p.wallDistance = rings[n].wallDistance;
        p.overDpv = rings[n].overDpv;
        p.voidage = rings[n].voidage;
        return p;
    };
    if (rings.size() < 3) return;
    if (dpv > 0) {
        // Lowest ring within 1 d_pv of the wall, then the highest within 1 d_pv after it.
        size_t best = 0;
        bool any = false;
        for (size_t n = 0; n < rings.size() && rings[n].wallDistance <= dpv; ++n) {
            if (!any || rings[n].voidage < rings[best].voidage) best = n;
            any = true;
        }
        if (!any || !(rings[best].voidage < rings[0].voidage)) return;
        minimum = point(best);
        size_t peak = best;
        for (size_t n = best + 1; n < rings.size() && rings[n].wallDistance <= rings[best].wallDistance + dpv; ++n)
            if (rings[n].voidage > rings[peak].voidage) peak = n;
        if (peak != best) peakPoint = point(peak);
        return;
    }
    // Without d_pv: first local minimum and maximum of a 3-ring moving average.
    std::vector<double> s(rings.size());
    for (size_t n = 0; n < rings.size(); ++n) {
        const size_t a = n ? n - 1 : 0, b = std::min(rings.size() - 1, n + 1);
        double sum = 0;
        for (size_t m = a; m <= b; ++m) sum += rings[m].voidage;
        s[n] = sum / double(b - a + 1);
    }
    size_t n = 1;
    for (; n + 1 < s.size(); ++n)
        if (s[n] < s[n - 1] && s[n] <= s[n + 1]) break;
    if (n + 1 >= s.size()) return;
    minimum = point(n);
    for (size_t m = n + 1; m + 1 < s.size(); ++m)
        if (s[m] > s[m - 1] && s[m] >= s[m + 1]) {
            peakPoint = point(m);
            return;
        }
}

VoidageResult measure(const SolidSource& source, const BedGeometry& g, const AnalysisParams& params,
                      const std::vector<PelletRecord>* poses, int orientationBins)
{
    const auto start = std::chrono::steady_clock::now();
    checkGeometry(g, params);
    if (orientationBins < 1) throw AnalysisError("the orientation histograms need at least 1 bin");
    VoidageResult res;
    res.geometry = g;
    res.params = params;
    res.orientationBins = orientationBins;
    const double h = g.voxelSize, R = g.innerRadius, cz = g.centreOffset.z();
    const int n = params.sliceVoxels;

    // Cross-section of the column on the lattice.
    const CrossSection cs = makeCrossSection(g, params.rings);
    if (cs.freeCells == 0) throw AnalysisError("the column has no free cross-section (the tubes fill it)");

    // Layers: t = k - kBase is the t-th voxel layer above the base (centre z >= 0).
    const int32_t kBase = int32_t(std::ceil(-cz - 1e-9));
    auto layerCentre = [&](long t) { return centre(double(kBase + t), cz, h); };
    auto layersBelow = [&](double z) { return std::max(0L, long(std::ceil(z / h - kBase - cz - 1e-9))); };
    int32_t kMin = 0, kMax = -1;
    source.kRange(kMin, kMax);
    const long dataLayers = kMax >= kBase ? long(kMax - kBase + 1) : 0;
    long allocLayers = std::max(dataLayers, params.height > 0 ? layersBelow(params.height) : 0L);
    if (g.height > 0) allocLayers = std::max(allocLayers, std::min(layersBelow(g.height), dataLayers));
    allocLayers = std::max(allocLayers, 1L);
    if (allocLayers > (1L << 22)) throw AnalysisError("the bed is too tall to analyse: " + std::to_string(allocLayers) + " voxel layers");

    // Tally the solid voxels in parallel, one Tally per thread.
    tbb::enumerable_thread_specific<Tally> tallies([&] { return Tally(cs, kBase, int(allocLayers)); });
    tbb::parallel_for(tbb::blocked_range<size_t>(0, source.chunkCount()), [&](const tbb::blocked_range<size_t>& r) {
        Tally& t = tallies.local();
        for (size_t c = r.begin(); c != r.end(); ++c) source.visit(c, t);
    });
    Tally total(cs, kBase, int(allocLayers));
    for (const Tally& t : tallies) total.merge(t);
    std::vector<long long> layerSolid(size_t(allocLayers), 0);
    for (long t = 0; t < allocLayers; ++t)
        for (int r = 0; r < cs.rings; ++r) layerSolid[size_t(t)] += total.mCounts[size_t(t) * size_t(cs.rings) + size_t(r)];
    long lastSolidLayer = -1;
    for (long t = 0; t < allocLayers; ++t)
        if (layerSolid[size_t(t)] > 0) lastSolidLayer = t;

    // Packing height H: given, or the top of the highest dense slice.
    if (params.height > 0) {
        res.packingHeight = params.height;
        res.heightAuto = false;
        res.heightRule = "given: " + formatNumber(params.height) + " mm";
    } else if (lastSolidLayer < 0) {
        if (!(g.height > 0))
            throw AnalysisError("the bed holds no solid voxels and the column height is unknown, so the packing "
                                "height cannot be found: give it (--height MM)");
        res.packingHeight = g.height;
        res.heightAuto = true;
        res.heightRule = "automatic: no solid voxels, so H is the column height (" + formatNumber(g.height) + " mm)";
        res.notes.push_back("the bed holds no solid voxels");
    } else {
        const long slices = lastSolidLayer / n + 1;
        std::vector<double> fraction(static_cast<size_t>(slices));
        for (long s = 0; s < slices; ++s) {
            long long solid = 0;
            const long t1 = std::min(allocLayers, (s + 1) * n);
            for (long t = s * n; t < t1; ++t) solid += layerSolid[size_t(t)];
            fraction[size_t(s)] = double(solid) / double((t1 - s * n) * cs.freeCells);
        }
        const long lower = (slices - 1) / 2 + 1; // slices 0 .. (T / 2) of the T + 1 slices
        double m = median(std::vector<double>(fraction.begin(), fraction.begin() + lower));
        if (!(m > 0)) m = *std::max_element(fraction.begin(), fraction.end());
        const double threshold = 0.5 * m;
        long top = 0;
        for (long s = 0; s < slices; ++s)
            if (fraction[size_t(s)] >= threshold) top = s;
        const long topLayer = std::min(allocLayers, (top + 1) * n) - 1;
        res.packingHeight = layerCentre(topLayer) + 0.5 * h;
        res.heightAuto = true;
        res.heightRule = "automatic: top of the highest " + formatNumber(n * h, 4) +
                         " mm slice whose solid fraction is at least half the median solid fraction of the "
                         "lower half of the bed (median " + formatNumber(m, 4) + " over slices 1.." +
                         std::to_string(lower) + ", threshold " + formatNumber(threshold, 4) + ")";
        if (g.height > 0 && res.packingHeight > g.height) {
            res.packingHeight = g.height;
            res.heightRule += ", limited to the column height";
        }
    }
    const double H = res.packingHeight;
    const long nL = std::min(allocLayers, layersBelow(H));
    if (nL <= 0) throw AnalysisError("the packing height " + formatNumber(H) + " mm holds no voxel layer (voxel size " + formatNumber(h) + " mm)");

    // Axial profile: slices of n layers from the base to H.
    res.bulkZ0 = params.endExclusion * g.dpv;
    res.bulkZ1 = H - params.endExclusion * g.dpv;
    const double eps = 1e-9 * std::max(1.0, H);
    auto inRange = [&](const AxialSlice& sl, double z0, double z1) {
        return sl.layers == n && sl.z >= z0 - eps && sl.z <= z1 + eps;
    };
    for (long s = 0; s * n < nL; ++s) {
        AxialSlice sl;
        const long t0 = s * n, t1 = std::min(nL, (s + 1) * n);
        sl.layers = int(t1 - t0);
        sl.z0 = layerCentre(t0) - 0.5 * h;
        sl.z1 = layerCentre(t1 - 1) + 0.5 * h;
        sl.z = 0.5 * (sl.z0 + sl.z1);
        sl.zOverDpv = ratio(sl.z, g.dpv);
        for (long t = t0; t < t1; ++t) sl.solid += layerSolid[size_t(t)];
        sl.free = (long long)sl.layers * cs.freeCells;
        sl.voidage = 1.0 - double(sl.solid) / double(sl.free);
        sl.inBulk = inRange(sl, res.bulkZ0, res.bulkZ1);
        res.solidVoxels += sl.solid;
        res.axial.push_back(sl);
    }
    res.bulkRule = "whole slices with centres in " + formatNumber(res.bulkZ0, 4) + " <= z <= " + formatNumber(res.bulkZ1, 4) +
                   " mm (" + formatNumber(params.endExclusion) + " d_pv cut at the base and below H)";
    if (std::none_of(res.axial.begin(), res.axial.end(), [](const AxialSlice& sl) { return sl.inBulk; })) {
        // A bed shorter than the two end cuts: the middle third, else the slice nearest H / 2.
        res.bulkZ0 = H / 3;
        res.bulkZ1 = 2 * H / 3;
        for (AxialSlice& sl : res.axial) sl.inBulk = inRange(sl, res.bulkZ0, res.bulkZ1);
        res.bulkRule = "the bed is shorter than the two end cuts (2 x " + formatNumber(params.endExclusion * g.dpv, 4) +
                       " mm): whole slices with centres in the middle third, " + formatNumber(res.bulkZ0, 4) +
                       " <= z <= " + formatNumber(res.bulkZ1, 4) + " mm";
        if (std::none_of(res.axial.begin(), res.axial.end(), [](const AxialSlice& sl) { return sl.inBulk; })) {
            AxialSlice* best = &res.axial[0];
            for (AxialSlice& sl : res.axial)
                if ((sl.layers == n || best->layers != n) && std::abs(sl.z - H / 2) < std::abs(best->z - H / 2)) best = &sl;
            best->inBulk = true;
            res.bulkZ0 = best->z0;
            res.bulkZ1 = best->z1;
            res.bulkRule = "the bed is shorter than the two end cuts (2 x " + formatNumber(params.endExclusion * g.dpv, 4) +
                           " mm): the slice nearest H / 2 only";
        }
        res.notes.push_back("bulk voidage: " + res.bulkRule);
    }
    std::vector<double> bulk;
    for (const AxialSlice& sl : res.axial)
        if (sl.inBulk) bulk.push_back(sl.voidage);
    res.bulkSlices = int(bulk.size());
    res.bulkVoidage = std::accumulate(bulk.begin(), bulk.end(), 0.0) / double(bulk.size());
    double ss = 0;
    for (double v : bulk) ss += (v - res.bulkVoidage) * (v - res.bulkVoidage);
    res.bulkStdev = bulk.size() > 1 ? std::sqrt(ss / double(bulk.size() - 1)) : 0.0;
    res.overallVoidage = 1.0 - double(res.solidVoxels) / double(nL * cs.freeCells);

    // Structure bands over the voxel layers of the bulk slices.
    long sFirst = -1, sLast = -1;
    for (long s = 0; s < long(res.axial.size()); ++s)
        if (res.axial[size_t(s)].inBulk) {
            if (sFirst < 0) sFirst = s;
            sLast = s;
        }
    res.structure.z0 = res.bulkZ0;
    res.structure.z1 = res.bulkZ1;
    bandVoidages(cs, total, sFirst * n, std::min(nL, (sLast + 1) * n), res.structure);
    if (!res.structure.bandsAvailable) res.notes.push_back("pellet diameter d_pv unknown: no wall and core band voidages");

    // Radial profile: rings from the wall to the axis over 0 <= z < H.
    for (int r = 0; r < cs.rings; ++r) {
        RadialRing ring;
        ring.rOuter = R - r * cs.ringWidth;
        ring.rInner = r + 1 == cs.rings ? 0.0 : R - (r + 1) * cs.ringWidth;
        ring.wallDistance = R - 0.5 * (ring.rInner + ring.rOuter);
        ring.overDpv = ratio(ring.wallDistance, g.dpv);
        ring.overDps = ratio(ring.wallDistance, g.dps);
        for (long t = 0; t < nL; ++t) ring.solid += total.mCounts[size_t(t) * size_t(cs.rings) + size_t(r)];
        ring.voxels = nL * cs.ringCells[size_t(r)];
        ring.voidage = ring.voxels > 0 ? 1.0 - double(ring.solid) / double(ring.voxels) : NaN;
        ring.tubeFraction = cs.ringCells[size_t(r)] > 0
                                ? double(cs.ringTubeCells[size_t(r)]) / double(cs.ringCells[size_t(r)])
                                : NaN;
        res.radial.push_back(ring);
    }
    radialExtrema(res.radial, g.dpv, res.firstMinimum, res.firstPeak);
    res.columnOverDpv = ratio(2 * R, g.dpv);
    if (!g.tubes.empty()) {
        res.dte = equivalentTubeDiameter(R, g.tubes);
        res.dteOverDpv = ratio(res.dte, g.dpv);
    }

    // Contacts: distinct touching pairs among the pellets of the packing.
    if (source.hasIds()) {
        ContactStats& c = res.contacts;
        c.available = true;
        const size_t ids = total.mPellets.size();
        std::vector<char> inBed(ids, 0), interior(ids, 0);
        for (size_t id = 1; id < ids; ++id) {
            const PelletSums& p = total.mPellets[id];
            if (p.voxels == 0) continue;
            const double x = centre(p.si / double(p.voxels), g.centreOffset.x(), h);
            const double y = centre(p.sj / double(p.voxels), g.centreOffset.y(), h);
            const double z = centre(p.sk / double(p.voxels), cz, h);
            if (z >= H) {
                ++c.pelletsAbove;
                continue;
            }
            inBed[id] = 1;
            ++c.pellets;
            if (g.dpv > 0) {
                bool in = R - std::hypot(x, y) > g.dpv && z > g.dpv && z < H - g.dpv;
                for (const Tube& t : g.tubes)
                    if (std::hypot(x - t.x, y - t.y) - 0.5 * t.diameter <= g.dpv) in = false;
                interior[id] = in;
                c.interiorPellets += in;
            }
        }
        std::vector<long> degree(ids, 0);
        c.touching.reserve(total.mPairs.size());
        for (uint64_t key : total.mPairs) {
            const size_t a = size_t(key >> 32), b = size_t(key & 0xffffffffu);
            c.touching.emplace_back(int32_t(a), int32_t(b));
            if (a >= ids || b >= ids || !inBed[a] || !inBed[b]) continue;
            ++c.pairs;
            ++degree[a];
            ++degree[b];
        }
        std::sort(c.touching.begin(), c.touching.end());
        long sumInterior = 0;
        for (size_t id = 1; id < ids; ++id) {
            if (!inBed[id]) continue;
            if (size_t(degree[id]) >= c.distribution.size()) c.distribution.resize(size_t(degree[id]) + 1, 0);
            ++c.distribution[size_t(degree[id])];
            if (interior[id]) sumInterior += degree[id];
        }
        c.coordination = c.pellets > 0 ? 2.0 * double(c.pairs) / double(c.pellets) : NaN;
        c.coordinationInterior = c.interiorPellets > 0 ? double(sumInterior) / double(c.interiorPellets) : NaN;
        if (c.pelletsAbove > 0)
            res.notes.push_back(std::to_string(c.pelletsAbove) +
                                " pellets have their centre of mass above H and are left out of the contact figures");
    } else {
        res.notes.push_back("the solid has no pellet ids: no coordination number");
    }

    // Orientation histograms from the poses.
    if (poses) {
        res.orientation = orientationHistograms(*poses, orientationBins, R, H, g.dpv > 0 ? g.dpv : 0.0);
    } else {
        res.notes.push_back(source.hasIds() ? "no pellet poses (pellets.csv): no orientation histograms"
                                            : "plain solid volume without pellet poses: no orientation histograms");
    }
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
}

} // namespace detail

namespace {

/// The LabelVolume as a source: one chunk per z layer of its box.
class LabelSource final : public detail::SolidSource {
public:
    explicit LabelSource(const LabelVolume& v) : mV(v) {}
    bool hasIds() const override { return mV.hasIds; }
    void kRange(int32_t& kMin, int32_t& kMax) const override
    {
        kMin = mV.min.k;
        kMax = mV.max.k;
    }
    size_t chunkCount() const override { return mV.max.k >= mV.min.k ? size_t(mV.max.k - mV.min.k + 1) : 0; }
    void visit(size_t c, detail::Tally& tally) const override
    {
        const int32_t k = mV.min.k + int32_t(c);
        for (int32_t j = mV.min.j; j <= mV.max.j; ++j)
            for (int32_t i = mV.min.i; i <= mV.max.i; ++i) {
                const int32_t a = mV.label(i, j, k);
                if (a <= 0) continue;
                tally.solid(i, j, k, mV.hasIds ? a : 0);
                if (!mV.hasIds) continue;
                const int32_t nb[3] = {i < mV.max.i ? mV.label(i + 1, j, k) : 0,
                                       j < mV.max.j ? mV.label(i, j + 1, k) : 0,
                                       k < mV.max.k ? mV.label(i, j, k + 1) : 0};
                for (int32_t b : nb)
                    if (b > 0 && b != a) tally.contact(a, b);
            }
    }

private:
    const LabelVolume& mV;
};

} // namespace

VoidageResult analyzeLabels(const LabelVolume& solid, const BedGeometry& geometry, const AnalysisParams& params,
                            const std::vector<PelletRecord>* poses, int orientationBins,
                            const std::vector<PelletKindShape>* kinds)
{
    if (!solid.label) throw AnalysisError("the label volume has no label function");
    LabelSource source(solid);
    VoidageResult res = detail::measure(source, geometry, params, poses, orientationBins);
    const LabelVolume* v = &solid;
    detail::structureFigures(res, poses, kinds, [v](int32_t i, int32_t j, int32_t k) {
        const bool inside = i >= v->min.i && i <= v->max.i && j >= v->min.j && j <= v->max.j && k >= v->min.k && k <= v->max.k;
        return inside ? v->label(i, j, k) : 0;
    });
    return res;
}

double equivalentTubeDiameter(double R, const std::vector<Tube>& tubes)
{
    double A = detail::PI * R * R, P = 2 * detail::PI * R;
    for (const Tube& t : tubes) {
        A -= 0.25 * detail::PI * t.diameter * t.diameter;
        P += detail::PI * t.diameter;
    }
    return 4 * A / P;
}

std::vector<Tube> parseTubes(const std::string& text)
{
    std::vector<Tube> tubes;
    if (text.empty() || text == "none") return tubes;
    std::stringstream all(text);
    std::string entry;
    while (std::getline(all, entry, ';')) {
        if (entry.find_first_not_of(" \t") == std::string::npos) continue;
        double v[3];
        int count = 0;
        std::stringstream fields(entry);
        std::string f;
        bool ok = true;
        while (std::getline(fields, f, ',')) {
            char* end = nullptr;
            const double x = std::strtod(f.c_str(), &end);
            if (end == f.c_str() || f.find_first_not_of(" \t", size_t(end - f.c_str())) != std::string::npos ||
                !std::isfinite(x) || count >= 3) {
                ok = false;
                break;
            }
            v[count++] = x;
        }
        if (!ok || count != 3 || !(v[2] > 0))
            throw AnalysisError("tube \"" + entry + "\": expected x,y,diameter in mm with diameter > 0 (tubes are "
                                "written \"x,y,d;x,y,d\", e.g. \"0,0,32\")");
        tubes.push_back(Tube{v[0], v[1], v[2]});
    }
    return tubes;
}

} // namespace vdbpack
