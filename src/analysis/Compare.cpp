/// @file analysis/Compare.cpp
/// @brief compareBeds(), writeComparison(), comparisonText(): beds measured the same way,
/// side by side, each against the first (docs/analysis.md, *Comparing beds*).
#include <vdbpack/analysis/Compare.h>

#include "analysis/CompareReport.h"
#include "analysis/Output.h"

#include <vdbpack/Error.h>
#include <vdbpack/Files.h>
#include <vdbpack/Format.h>
#include <vdbpack/Version.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace fs = std::filesystem;

namespace vdbpack {

namespace {

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

/// Relative tolerance of the column comparison (as aggregateRuns() compares runs).
constexpr double COLUMN_TOLERANCE = 1e-6;

std::string nameOf(const ComparedBed& b) { return b.label + " (" + b.input + ")"; }

bool sameLength(double a, double b, double scale) { return std::abs(a - b) <= COLUMN_TOLERANCE * scale; }

/// @throws AnalysisError when @a b is not in @a a's column or not measured as it is
void checkComparable(const ComparedBed& a, const ComparedBed& b, double voxelSize)
{
    const BedGeometry &ga = a.result.geometry, &gb = b.result.geometry;
    const double R = ga.innerRadius;
    if (!sameLength(ga.innerRadius, gb.innerRadius, R))
        throw AnalysisError("compare: " + nameOf(b) + " is in a column of inner diameter " + formatNumber(2 * gb.innerRadius) +
                            " mm, " + nameOf(a) + " in one of " + formatNumber(2 * ga.innerRadius) +
                            " mm: only beds in the same column can be compared ring by ring");
    bool tubes = ga.tubes.size() == gb.tubes.size();
    for (size_t n = 0; tubes && n < ga.tubes.size(); ++n)
        tubes = sameLength(ga.tubes[n].x, gb.tubes[n].x, R) && sameLength(ga.tubes[n].y, gb.tubes[n].y, R) &&
                sameLength(ga.tubes[n].diameter, gb.tubes[n].diameter, R);
    if (!tubes)
        throw AnalysisError("compare: " + nameOf(b) + " and " + nameOf(a) + " have different internal tubes (" +
                            std::to_string(gb.tubes.size()) + " and " + std::to_string(ga.tubes.size()) +
                            " tubes, or the same number elsewhere): only beds in the same column can be compared");
    if (!sameLength(gb.voxelSize, voxelSize, voxelSize))
        throw AnalysisError("compare: " + nameOf(b) + " was measured on " + formatNumber(gb.voxelSize) + " mm voxels, not the " +
                            formatNumber(voxelSize) + " mm of the comparison");
    if (a.result.radial.size() != b.result.radial.size() || a.result.params.sliceVoxels != b.result.params.sliceVoxels)
        throw AnalysisError("compare: " + nameOf(b) + " was measured with other rings or slices than " + nameOf(a));
}

/// rms and largest |difference| of two radial profiles over the rings where both are finite
void radialDifference(const std::vector<RadialRing>& a, const std::vector<RadialRing>& b, double& rms, double& maxAbs)
{
    double ss = 0;
    int count = 0;
    maxAbs = 0;
    for (size_t n = 0; n < a.size() && n < b.size(); ++n) {
        const double d = b[n].voidage - a[n].voidage;
        if (!std::isfinite(d)) continue;
        ss += d * d;
        maxAbs = std::max(maxAbs, std::abs(d));
        ++count;
    }
    rms = count ? std::sqrt(ss / count) : NaN;
    if (!count) maxAbs = NaN;
}

/// NaN as JSON null
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json nums(const std::vector<double>& v)
{
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(num(x));
    return a;
}

nlohmann::json summaryOf(const Comparison& c, const WriteOptions& options)
{
    nlohmann::json j;
    j["vdbpack_version"] = version();
    j["command_line"] = options.commandLine;
    j["parameters"] = detail::paramsJson(c.params, c.voxelSize, c.orientationBins);
    j["parameters"]["voxel_size_mm"] = c.voxelSize;
    j["parameters"]["voxel_size_from"] = c.voxelSizeRule;
    j["geometry"] = detail::geometryJson(c.beds.front().result.geometry);
    nlohmann::json beds = nlohmann::json::array();
    for (const ComparedBed& b : c.beds) {
        const BedGeometry& g = b.result.geometry;
        beds.push_back({{"label", b.label},
                        {"input", b.input},
                        {"kind", b.kind},
                        {"runs", b.result.runs.size()},
                        {"run_inputs", b.result.runs},
                        {"measured", b.measured},
                        {"dpv_mm", num(g.dpv > 0 ? g.dpv : NaN)},
                        {"dps_mm", num(g.dps > 0 ? g.dps : NaN)},
                        {"column_height_mm", num(g.height > 0 ? g.height : NaN)},
                        {"notes", b.result.notes}});
    }
    j["beds"] = beds;
    nlohmann::json figs = nlohmann::json::object();
    for (const FigureComparison& f : c.figures)
        figs[f.key.substr(1)] = {{"label", f.label},
                                 {"mean", nums(f.mean)},
                                 {"stdev", nums(f.stdev)},
                                 {"runs", f.runs},
                                 {"difference", nums(f.difference)}};
    j["figures"] = figs;

    // Profiles: the rings are the same for every bed, the slices are each bed's own.
    nlohmann::json radial;
    std::vector<double> wall, wallDpv;
    for (const RadialRing& r : c.beds.front().result.radial) {
        wall.push_back(r.wallDistance);
        wallDpv.push_back(r.overDpv);
    }
    radial["wall_distance_mm"] = nums(wall);
    radial["wall_distance_dpv"] = nums(wallDpv);
    nlohmann::json voidage = nlohmann::json::array(), stdev = nlohmann::json::array();
    for (const ComparedBed& b : c.beds) {
        std::vector<double> v;
        for (const RadialRing& r : b.result.radial) v.push_back(r.voidage);
        voidage.push_back(nums(v));
        stdev.push_back(nums(b.result.radialStdev));
    }
    radial["voidage"] = voidage;
    radial["voidage_stdev"] = stdev;
    radial["rms_difference"] = nums(c.radialRms);
    radial["max_abs_difference"] = nums(c.radialMaxDifference);
    j["radial"] = radial;
    nlohmann::json axial = nlohmann::json::array();
    for (const ComparedBed& b : c.beds) {
        std::vector<double> z, v;
        for (const AxialSlice& s : b.result.axial) {
            z.push_back(s.z);
            v.push_back(s.voidage);
        }
        axial.push_back({{"z_mm", nums(z)}, {"voidage", nums(v)}, {"voidage_stdev", nums(b.result.axialStdev)},
                         {"runs", b.result.axialRuns}});
    }
    j["axial"] = axial;
    nlohmann::json orientation = nlohmann::json::array();
    for (const ComparedBed& b : c.beds) orientation.push_back(detail::orientationJson(b.result.orientation));
    j["orientation"] = orientation;
    j["notes"] = c.notes;
    return j;
}

} // namespace

Comparison compareBeds(std::vector<ComparedBed> beds, double voxelSize, const std::string& voxelSizeRule, int orientationBins)
{
    if (beds.empty()) throw AnalysisError("compare: no beds given");
    for (size_t n = 1; n < beds.size(); ++n) checkComparable(beds.front(), beds[n], voxelSize);

    Comparison c;
    c.beds = std::move(beds);
    c.params = c.beds.front().result.params;
    c.voxelSize = voxelSize;
    c.voxelSizeRule = voxelSizeRule;
    c.orientationBins = orientationBins;

    // The bed figures, each against the first bed's.
    for (const auto& [key, label] : detail::runFigureKeys()) {
        FigureComparison f;
        f.key = key;
        f.label = label;
        bool any = false;
        for (const ComparedBed& b : c.beds) {
            const auto it = std::find_if(b.result.figures.begin(), b.result.figures.end(),
                                         [&f](const RunFigure& r) { return r.key == f.key; });
            const bool has = it != b.result.figures.end() && it->count > 0;
            f.mean.push_back(has ? it->mean : NaN);
            f.stdev.push_back(has ? it->stdev : NaN);
            f.runs.push_back(has ? it->count : 0);
            any = any || has;
        }
        if (!any) continue;
        for (double m : f.mean) f.difference.push_back(m - f.mean.front());
        c.figures.push_back(std::move(f));
    }

    // The radial profiles, ring by ring against the first bed's.
    for (const ComparedBed& b : c.beds) {
        double rms, maxAbs;
        radialDifference(c.beds.front().result.radial, b.result.radial, rms, maxAbs);
        c.radialRms.push_back(rms);
        c.radialMaxDifference.push_back(maxAbs);
    }

    // Pellets of another size: the figures in d_pv are each in its own bed's d_pv.
    const double dpv0 = c.beds.front().result.geometry.dpv;
    for (const ComparedBed& b : c.beds)
        if (!sameLength(b.result.geometry.dpv, dpv0, std::max(dpv0, 1.0))) {
            c.notes.push_back("the beds' pellets differ in size (d_pv " + formatNumber(dpv0) + " mm in " + c.beds.front().label +
                              ", " + formatNumber(b.result.geometry.dpv) + " mm in " + b.label +
                              "): the wall bands, the end exclusion and the distances in d_pv are each in its own bed's d_pv; "
                              "the profiles are plotted in mm");
            break;
        }
    return c;
}

std::vector<std::string> writeComparison(const std::string& outDir, const Comparison& c, const WriteOptions& options)
{
    checkOutputDirectory(outDir);
    const fs::path dir(outDir);
    std::vector<std::string> written;
    const std::string summary = (dir / "summary.json").string();
    writeFileAtomic(summary, summaryOf(c, options).dump(2) + "\n");
    written.push_back(summary);
    if (options.report) {
        const std::string html = (dir / "compare.html").string();
        writeFileAtomic(html, detail::compareReportHtml(c));
        written.push_back(html);
    }
    return written;
}

std::string comparisonText(const Comparison& c)
{
    std::string s;
    char line[512];
    for (const ComparedBed& b : c.beds) {
        std::snprintf(line, sizeof line, "%s: %s (%s, %zu run%s)\n", b.label.c_str(), b.input.c_str(), b.kind.c_str(),
                      b.result.runs.size(), b.result.runs.size() == 1 ? "" : "s");
        s += line;
    }
    std::snprintf(line, sizeof line, "measured on %s mm voxels (%s), %d rings, %d-voxel slices\n",
                  formatNumber(c.voxelSize).c_str(), c.voxelSizeRule.c_str(), c.params.rings, c.params.sliceVoxels);
    s += line;
    static const char* const MAIN[] = {"/bulk_voidage", "/structure/wall_0_5_dpv_voidage", "/structure/core_voidage",
                                       "/contacts/coordination_number", "/orientation/all/mean_deg"};
    for (const FigureComparison& f : c.figures) {
        if (std::find(std::begin(MAIN), std::end(MAIN), f.key) == std::end(MAIN)) continue;
        s += f.label + ":";
        for (size_t n = 0; n < c.beds.size(); ++n) {
            std::snprintf(line, sizeof line, " %s %.4g", c.beds[n].label.c_str(), f.mean[n]);
            s += line;
            if (f.runs[n] > 1) {
                std::snprintf(line, sizeof line, " +/- %.2g", f.stdev[n]);
                s += line;
            }
            if (n > 0) {
                std::snprintf(line, sizeof line, " (%+.3g)", f.difference[n]);
                s += line;
            }
        }
        s += "\n";
    }
    for (size_t n = 1; n < c.beds.size(); ++n) {
        std::snprintf(line, sizeof line, "radial voidage %s - %s: rms %.4f, largest %.4f over %zu rings\n",
                      c.beds[n].label.c_str(), c.beds[0].label.c_str(), c.radialRms[n], c.radialMaxDifference[n],
                      c.beds[n].result.radial.size());
        s += line;
    }
    return s;
}

} // namespace vdbpack
