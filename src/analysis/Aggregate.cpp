/// @file analysis/Aggregate.cpp
/// @brief aggregateRuns(): mean and spread of the profiles and bulk figures of several
/// analysed runs (replicates with different seeds; docs/analysis.md).
#include <vdbpack/analysis/AnalysisOutput.h>

#include "analysis/Measure.h"
#include "analysis/Output.h"
#include "analysis/Report.h"

#include <vdbpack/Error.h>
#include <vdbpack/Version.h>
#include <vdbpack/Files.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>

namespace fs = std::filesystem;

namespace vdbpack {

namespace {

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

/// A CSV file of numbers, by column name.
struct Table {
    std::map<std::string, std::vector<double>> columns;
    size_t rows = 0;
    const std::vector<double>& at(const std::string& path, const std::string& name) const
    {
        auto it = columns.find(name);
        if (it == columns.end()) throw IoError(path + ": no column \"" + name + "\"");
        return it->second;
    }
};

/// The table of CSV @a text; @a path names it in messages.
Table parseTable(const std::string& text, const std::string& path)
{
    Table t;
    std::vector<std::string> names;
    forEachLine(text, [&](const std::string& line, size_t lineNo) {
        if (line.empty()) return;
        std::vector<std::string> fields;
        size_t a = 0;
        while (true) {
            const size_t b = line.find(',', a);
            fields.push_back(line.substr(a, b == std::string::npos ? std::string::npos : b - a));
            if (b == std::string::npos) break;
            a = b + 1;
        }
        if (names.empty()) {
            names = fields;
            for (const std::string& n : names) t.columns[n];
            return;
        }
        if (fields.size() != names.size())
            throw IoError(path + ":" + std::to_string(lineNo) + ": expected " + std::to_string(names.size()) +
                          " fields, found " + std::to_string(fields.size()));
        for (size_t n = 0; n < fields.size(); ++n) {
            double v = NaN;
            if (!fields[n].empty()) {
                char* e = nullptr;
                v = std::strtod(fields[n].c_str(), &e);
                if (e == fields[n].c_str() || *e != '\0')
                    throw IoError(path + ":" + std::to_string(lineNo) + ": " + names[n] + " is not a number (\"" +
                                  fields[n] + "\")");
            }
            t.columns[names[n]].push_back(v);
        }
        ++t.rows;
    });
    if (names.empty()) throw IoError(path + ": empty file");
    return t;
}

Table readTable(const std::string& path) { return parseTable(readFile(path), path); }

nlohmann::json readJson(const std::string& path)
{
    try {
        return nlohmann::json::parse(readFile(path));
    } catch (const nlohmann::json::exception& e) {
        throw IoError(path + ": not valid JSON (" + e.what() + ")");
    }
}

double number(const nlohmann::json& j, const std::string& pointer)
{
    const nlohmann::json::json_pointer p(pointer);
    if (!j.contains(p)) return NaN;
    const nlohmann::json& v = j.at(p);
    return v.is_number() ? v.get<double>() : NaN;
}

/// Mean and sample standard deviation of the finite values.
void meanStdev(const std::vector<double>& v, double& mean, double& stdev, int& count)
{
    double s = 0;
    count = 0;
    for (double x : v)
        if (std::isfinite(x)) {
            s += x;
            ++count;
        }
    mean = count ? s / count : NaN;
    double ss = 0;
    for (double x : v)
        if (std::isfinite(x)) ss += (x - mean) * (x - mean);
    stdev = count > 1 ? std::sqrt(ss / (count - 1)) : (count ? 0.0 : NaN);
}

struct Run {
    std::string dir;
    nlohmann::json summary;
    Table radial, axial;
};

/// The aggregate of @a runs (at least one): the figures, the profiles ring by ring and
/// slice by slice, the orientation histograms.
AggregateResult aggregate(const std::vector<Run>& runs)
{
    AggregateResult a;
    for (const Run& r : runs) a.runs.push_back(r.dir);
    const Run& first = runs[0];
    const nlohmann::json& g0 = first.summary.at("geometry");
    a.geometry.voxelSize = number(first.summary, "/geometry/voxel_size_mm");
    a.geometry.innerRadius = number(first.summary, "/geometry/column_inner_radius_mm");
    a.geometry.height = std::isfinite(number(first.summary, "/geometry/column_height_mm"))
                            ? number(first.summary, "/geometry/column_height_mm") : 0.0;
    for (const auto& t : g0.value("tubes", nlohmann::json::array()))
        a.geometry.tubes.push_back(Tube{t.at("x").get<double>(), t.at("y").get<double>(), t.at("diameter").get<double>()});
    const double dpv = number(first.summary, "/geometry/dpv_mm"), dps = number(first.summary, "/geometry/dps_mm");
    a.geometry.dpv = std::isfinite(dpv) ? dpv : 0.0;
    a.geometry.dps = std::isfinite(dps) ? dps : 0.0;
    a.params.rings = int(number(first.summary, "/parameters/rings"));
    a.params.sliceVoxels = int(number(first.summary, "/parameters/slice_voxels"));
    a.params.endExclusion = number(first.summary, "/parameters/end_exclusion_dpv");
    a.params.height = number(first.summary, "/parameters/height");
    if (!std::isfinite(a.params.height)) a.params.height = 0;

    // The runs must be comparable ring by ring and slice by slice.
    const double slice0 = number(first.summary, "/parameters/slice_mm");
    for (const Run& r : runs) {
        const double R = number(r.summary, "/geometry/column_inner_radius_mm");
        if (r.radial.rows != first.radial.rows)
            throw AnalysisError("aggregate: " + r.dir + " has " + std::to_string(r.radial.rows) + " rings but " + first.dir +
                                " has " + std::to_string(first.radial.rows) + "; analyse every run with the same --rings");
        if (!(std::abs(R - a.geometry.innerRadius) <= 1e-6 * a.geometry.innerRadius))
            throw AnalysisError("aggregate: " + r.dir + " has a column of radius " + formatNumber(R) + " mm but " +
                                first.dir + " has " + formatNumber(a.geometry.innerRadius) + " mm");
        const double slice = number(r.summary, "/parameters/slice_mm");
        if (!(std::abs(slice - slice0) <= 1e-6 * slice0))
            throw AnalysisError("aggregate: " + r.dir + " has " + formatNumber(slice) + " mm slices but " + first.dir +
                                " has " + formatNumber(slice0) + " mm; analyse every run with the same slice thickness");
        if (std::abs(number(r.summary, "/geometry/voxel_size_mm") - a.geometry.voxelSize) > 1e-9 * a.geometry.voxelSize)
            a.notes.push_back(r.dir + " has a different voxel size (" +
                              formatNumber(number(r.summary, "/geometry/voxel_size_mm")) + " mm)");
    }

    // Radial profile: ring by ring over all runs.
    const size_t rings = first.radial.rows;
    const std::string rp0 = (fs::path(first.dir) / "radial.csv").string();
    for (size_t n = 0; n < rings; ++n) {
        RadialRing ring;
        ring.rInner = first.radial.at(rp0, "r_inner_mm")[n];
        ring.rOuter = first.radial.at(rp0, "r_outer_mm")[n];
        ring.wallDistance = first.radial.at(rp0, "wall_distance_mm")[n];
        ring.overDpv = first.radial.at(rp0, "wall_distance_dpv")[n];
        ring.overDps = first.radial.at(rp0, "wall_distance_dps")[n];
        ring.tubeFraction = first.radial.at(rp0, "tube_fraction")[n];
        std::vector<double> v;
        for (const Run& r : runs) {
            const std::string rp = (fs::path(r.dir) / "radial.csv").string();
            v.push_back(r.radial.at(rp, "voidage")[n]);
            ring.solid += (long long)r.radial.at(rp, "solid_voxels")[n];
            ring.voxels += (long long)r.radial.at(rp, "ring_voxels")[n];
        }
        double sd;
        int count;
        meanStdev(v, ring.voidage, sd, count);
        a.radial.push_back(ring);
        a.radialStdev.push_back(sd);
    }
    detail::radialExtrema(a.radial, a.geometry.dpv, a.firstMinimum, a.firstPeak);

    // Axial profile: slice by slice over the runs that reach it.
    size_t slices = 0;
    for (const Run& r : runs) slices = std::max(slices, r.axial.rows);
    for (size_t n = 0; n < slices; ++n) {
        AxialSlice s;
        std::vector<double> v;
        int bulk = 0;
        bool geometry = false;
        for (const Run& r : runs) {
            if (n >= r.axial.rows) continue;
            const std::string ap = (fs::path(r.dir) / "axial.csv").string();
            if (!geometry) {
                s.z0 = r.axial.at(ap, "z0_mm")[n];
                s.z1 = r.axial.at(ap, "z1_mm")[n];
                s.z = r.axial.at(ap, "z_mm")[n];
                s.zOverDpv = r.axial.at(ap, "z_dpv")[n];
                geometry = true;
            }
            v.push_back(r.axial.at(ap, "voidage")[n]);
            bulk += r.axial.at(ap, "in_bulk")[n] > 0.5;
            s.solid += (long long)r.axial.at(ap, "solid_voxels")[n];
            s.free += (long long)r.axial.at(ap, "free_voxels")[n];
        }
        double sd;
        int count;
        meanStdev(v, s.voidage, sd, count);
        s.inBulk = 2 * bulk >= count;
        a.axial.push_back(s);
        a.axialStdev.push_back(sd);
        a.axialRuns.push_back(count);
    }

    // Bulk figures across runs.
    for (const auto& [key, label] : detail::runFigureKeys()) {
        RunFigure f;
        f.key = key;
        f.label = label;
        for (const Run& r : runs) f.values.push_back(number(r.summary, key));
        meanStdev(f.values, f.mean, f.stdev, f.count);
        if (f.count > 0) a.figures.push_back(f);
    }

    // Orientation histograms: summed over the runs that have them.
    double sumAll = 0, sumWall = 0;
    for (const Run& r : runs) {
        const nlohmann::json& o = r.summary.value("orientation", nlohmann::json::object());
        if (!o.value("available", false)) continue;
        auto add = [&](AngleHistogram& h, const nlohmann::json& src, double& sum) {
            const auto counts = src.at("counts").get<std::vector<long>>();
            if (h.counts.empty()) h.counts.assign(counts.size(), 0);
            if (counts.size() != h.counts.size())
                throw AnalysisError("aggregate: " + r.dir + " has " + std::to_string(counts.size()) +
                                    " orientation bins, the first run with orientations has " + std::to_string(h.counts.size()));
            for (size_t b = 0; b < counts.size(); ++b) h.counts[b] += counts[b];
            const long total = src.at("total").get<long>();
            h.total += total;
            if (total > 0) sum += src.at("mean_deg").get<double>() * double(total);
        };
        if (!a.orientation.available) {
            a.orientation.available = true;
            a.orientation.all.edgesDeg = a.orientation.wall.edgesDeg = o.at("bin_edges_deg").get<std::vector<double>>();
            a.orientation.randomFraction = o.at("random_fraction").get<std::vector<double>>();
            a.orientation.wallLayer = o.value("wall_layer_mm", 0.0);
        }
        add(a.orientation.all, o.at("all"), sumAll);
        add(a.orientation.wall, o.at("wall"), sumWall);
        a.orientation.all.meanDeg = a.orientation.all.total ? sumAll / double(a.orientation.all.total) : NaN;
        a.orientation.wall.meanDeg = a.orientation.wall.total ? sumWall / double(a.orientation.wall.total) : NaN;
    }

    return a;
}

Run runOf(const VoidageResult& r, const std::string& name)
{
    Run run;
    run.dir = name;
    run.summary = summaryJson(r);
    run.radial = parseTable(detail::radialCsv(r.radial, {}, 1), name + " (radial profile)");
    run.axial = parseTable(detail::axialCsv(r.axial, {}, {}), name + " (axial profile)");
    return run;
}

} // namespace

namespace detail {

const std::vector<std::pair<std::string, std::string>>& runFigureKeys()
{
    static const std::vector<std::pair<std::string, std::string>> FIGURES = {
        {"/bulk_voidage", "bulk voidage"},
        {"/bulk_voidage_stdev", "stdev of the slices within a bed"},
        {"/overall_voidage", "overall voidage below H"},
        {"/packing_height_mm", "packing height H (mm)"},
        {"/bulk_z0_mm", "bulk region bottom (mm)"},
        {"/bulk_z1_mm", "bulk region top (mm)"},
        {"/radial_first_minimum/wall_distance_dpv", "radial first minimum, distance from the wall (d_pv)"},
        {"/radial_first_minimum/voidage", "radial first minimum, voidage"},
        {"/radial_first_peak/wall_distance_dpv", "radial first peak, distance from the wall (d_pv)"},
        {"/radial_first_peak/voidage", "radial first peak, voidage"},
        {"/contacts/pellets", "pellets in the packing"},
        {"/contacts/coordination_number", "coordination number"},
        {"/contacts/coordination_number_interior", "coordination number, interior pellets"},
        {"/orientation/all/mean_deg", "mean tilt of the pellet axes (degrees)"},
        {"/orientation/wall/mean_deg", "mean tilt in the wall layer (degrees)"},
        {"/structure/wall_0_5_dpv_voidage", "voidage within 0.5 d_pv of the wall (bulk)"},
        {"/structure/wall_1_dpv_voidage", "voidage within 1 d_pv of the wall (bulk)"},
        {"/structure/core_voidage", "voidage of the core, beyond 1 d_pv (bulk)"},
        {"/structure/tube_0_5_dpv_voidage", "voidage within 0.5 d_pv of a tube (bulk)"},
        {"/structure/tube_1_dpv_voidage", "voidage within 1 d_pv of a tube (bulk)"},
        {"/structure/envelope_solid_share", "envelope solid share"},
        {"/structure/hole_fill/bulk/mean", "hole fill of the bulk pellets, mean (fraction of the hole)"},
        {"/structure/hole_fill/bulk/above_1pct", "bulk pellets with more than 1 % of the hole filled (fraction)"},
        {"/structure/hole_fill/bulk/above_5pct", "bulk pellets with more than 5 % of the hole filled (fraction)"},
        {"/structure/hole_fill/bulk/max", "largest hole fill of a bulk pellet (fraction)"},
        {"/structure/tilt/share_50_70", "bulk pellets tilted 50-70 degrees (fraction)"},
        {"/structure/tilt/fractions/0", "bulk pellets tilted 0-15 degrees (fraction)"},
        {"/structure/tilt/fractions/1", "bulk pellets tilted 15-30 degrees (fraction)"},
        {"/structure/tilt/fractions/2", "bulk pellets tilted 30-45 degrees (fraction)"},
        {"/structure/tilt/fractions/3", "bulk pellets tilted 45-60 degrees (fraction)"},
        {"/structure/tilt/fractions/4", "bulk pellets tilted 60-75 degrees (fraction)"},
        {"/structure/tilt/fractions/5", "bulk pellets tilted 75-90 degrees (fraction)"},
        {"/pose_table/shared_percent", "voxels claimed by two pellets (% of the solid)"},
        {"/pose_table/container_percent", "pellet voxels in the container walls, base or tubes (% of the solid)"},
    };
    return FIGURES;
}

} // namespace detail

AggregateResult aggregateResults(const std::vector<VoidageResult>& results, const std::vector<std::string>& names)
{
    if (results.empty()) throw AnalysisError("aggregate: no analysed beds given");
    if (names.size() != results.size()) throw AnalysisError("aggregate: " + std::to_string(results.size()) + " beds but " +
                                                            std::to_string(names.size()) + " names");
    std::vector<Run> runs;
    for (size_t n = 0; n < results.size(); ++n) runs.push_back(runOf(results[n], names[n]));
    return aggregate(runs);
}

AggregateResult aggregateRuns(const std::vector<std::string>& dirs, const std::string& outDir, const WriteOptions& options)
{
    if (dirs.empty()) throw AnalysisError("aggregate: no run folders given");
    std::vector<Run> runs;
    for (const std::string& d : dirs) {
        Run r;
        r.dir = d;
        const fs::path p(d);
        for (const char* name : {"summary.json", "radial.csv", "axial.csv"})
            if (!fs::exists(p / name))
                throw IoError(d + ": no " + name + " (run `vdbpack analyze` on the bed of this folder first)");
        r.summary = readJson((p / "summary.json").string());
        r.radial = readTable((p / "radial.csv").string());
        r.axial = readTable((p / "axial.csv").string());
        runs.push_back(std::move(r));
    }
    const AggregateResult a = aggregate(runs);
    const Run& first = runs[0];

    // Files.
    checkOutputDirectory(outDir);
    const fs::path dir(outDir);
    writeFileAtomic((dir / "radial.csv").string(), detail::radialCsv(a.radial, a.radialStdev, int(runs.size())));
    writeFileAtomic((dir / "axial.csv").string(), detail::axialCsv(a.axial, a.axialStdev, a.axialRuns));
    nlohmann::json j;
    j["vdbpack_version"] = version();
    j["command_line"] = options.commandLine;
    j["runs"] = dirs;
    j["parameters"] = detail::paramsJson(a.params, a.geometry.voxelSize, int(number(first.summary, "/parameters/orientation_bins")));
    j["geometry"] = detail::geometryJson(a.geometry);
    nlohmann::json figs = nlohmann::json::object();
    for (const RunFigure& f : a.figures)
        figs[f.key.substr(1)] = {{"label", f.label}, {"mean", f.mean}, {"stdev", f.stdev}, {"runs", f.count}, {"values", f.values}};
    j["figures"] = figs;
    for (const RunFigure& f : a.figures)
        if (f.key == "/bulk_voidage") {
            j["bulk_voidage"] = f.mean;
            j["bulk_voidage_stdev_across_runs"] = f.stdev;
        }
    j["radial_first_minimum"] = detail::pointJson(a.firstMinimum);
    j["radial_first_peak"] = detail::pointJson(a.firstPeak);
    j["orientation"] = detail::orientationJson(a.orientation);
    j["notes"] = a.notes;
    writeFileAtomic((dir / "summary.json").string(), j.dump(2) + "\n");
    if (options.report) {
        std::vector<VoidageResult::Image> images;
        for (const char* name : {"section-horizontal.png", "section-vertical.png", "bed-3d.png"}) {
            const fs::path p = fs::path(first.dir) / name;
            if (!fs::exists(p)) continue;
            const std::string bytes = readFile(p.string());
            images.push_back({name, std::string("Run 1 (") + first.dir + ")", std::vector<uint8_t>(bytes.begin(), bytes.end())});
        }
        writeFileAtomic((dir / "report.html").string(), detail::aggregateReportHtml(a, images));
    }
    return a;
}

} // namespace vdbpack
