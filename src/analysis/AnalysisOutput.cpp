/// @file analysis/AnalysisOutput.cpp
/// @brief radial.csv, axial.csv, summary.json, report.html and the pictures of one
/// analysis (columns and keys: docs/analysis.md).
#include <vdbpack/analysis/AnalysisOutput.h>

#include "analysis/Output.h"
#include "analysis/Report.h"

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/Version.h>
#include <vdbpack/Files.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace vdbpack {

namespace detail {

std::string csvNumber(double v)
{
    return std::isfinite(v) ? formatNumber(v, 8) : "";
}

std::string radialCsv(const std::vector<RadialRing>& rings, const std::vector<double>& stdev, int runs)
{
    std::string s = "ring,r_inner_mm,r_outer_mm,wall_distance_mm,wall_distance_dpv,wall_distance_dps,voidage,"
                    "voidage_stdev,runs,tube_fraction,solid_voxels,ring_voxels\n";
    for (size_t n = 0; n < rings.size(); ++n) {
        const RadialRing& r = rings[n];
        s += std::to_string(n + 1) + ',' + csvNumber(r.rInner) + ',' + csvNumber(r.rOuter) + ',' +
             csvNumber(r.wallDistance) + ',' + csvNumber(r.overDpv) + ',' + csvNumber(r.overDps) + ',' +
             csvNumber(r.voidage) + ',' + csvNumber(stdev.empty() ? 0.0 : stdev[n]) + ',' + std::to_string(runs) + ',' +
             csvNumber(r.tubeFraction) + ',' + std::to_string(r.solid) + ',' + std::to_string(r.voxels) + '\n';
    }
    return s;
}

std::string axialCsv(const std::vector<AxialSlice>& slices, const std::vector<double>& stdev, const std::vector<int>& runs)
{
    std::string s = "slice,z0_mm,z1_mm,z_mm,z_dpv,voidage,voidage_stdev,runs,in_bulk,solid_voxels,free_voxels\n";
    for (size_t n = 0; n < slices.size(); ++n) {
        const AxialSlice& a = slices[n];
        s += std::to_string(n + 1) + ',' + csvNumber(a.z0) + ',' + csvNumber(a.z1) + ',' + csvNumber(a.z) + ',' +
             csvNumber(a.zOverDpv) + ',' + csvNumber(a.voidage) + ',' + csvNumber(stdev.empty() ? 0.0 : stdev[n]) + ',' +
             std::to_string(runs.empty() ? 1 : runs[n]) + ',' + (a.inBulk ? "1" : "0") + ',' + std::to_string(a.solid) +
             ',' + std::to_string(a.free) + '\n';
    }
    return s;
}

nlohmann::json geometryJson(const BedGeometry& g)
{
    nlohmann::json tubes = nlohmann::json::array();
    for (const Tube& t : g.tubes) tubes.push_back({{"x", t.x}, {"y", t.y}, {"diameter", t.diameter}});
    auto opt = [](double v) { return v > 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
    return {{"voxel_size_mm", g.voxelSize},
            {"column_inner_diameter_mm", 2 * g.innerRadius},
            {"column_inner_radius_mm", g.innerRadius},
            {"column_height_mm", opt(g.height)},
            {"tubes", tubes},
            {"dpv_mm", opt(g.dpv)},
            {"dps_mm", opt(g.dps)},
            {"centre_offset_voxels", {g.centreOffset.x(), g.centreOffset.y(), g.centreOffset.z()}}};
}

nlohmann::json paramsJson(const AnalysisParams& p, double voxelSize, int bins)
{
    return {{"rings", p.rings},
            {"slice_voxels", p.sliceVoxels},
            {"slice_mm", p.sliceVoxels * voxelSize},
            {"height", p.height > 0 ? nlohmann::json(p.height) : nlohmann::json("auto")},
            {"end_exclusion_dpv", p.endExclusion},
            {"orientation_bins", bins}};
}

nlohmann::json pointJson(const ProfilePoint& p)
{
    if (!p.found) return nullptr;
    return {{"ring", p.ring + 1}, {"wall_distance_mm", p.wallDistance}, {"wall_distance_dpv", p.overDpv}, {"voidage", p.voidage}};
}

nlohmann::json orientationJson(const OrientationStats& o)
{
    if (!o.available) return {{"available", false}};
    auto hist = [](const AngleHistogram& h) {
        return nlohmann::json{{"counts", h.counts}, {"total", h.total}, {"mean_deg", h.meanDeg}};
    };
    return {{"available", true},
            {"bin_edges_deg", o.all.edgesDeg},
            {"all", hist(o.all)},
            {"wall", hist(o.wall)},
            {"wall_layer_mm", o.wallLayer},
            {"random_fraction", o.randomFraction}};
}

void writePictures(const fs::path& dir, const std::vector<VoidageResult::Image>& images, std::vector<std::string>& written)
{
    for (const auto& img : images) {
        const std::string path = (dir / img.name).string();
        writeFileAtomic(path, std::string(img.png.begin(), img.png.end()));
        written.push_back(path);
    }
}

} // namespace detail

nlohmann::json summaryJson(const VoidageResult& r, const WriteOptions& options)
{
    using namespace detail;
    nlohmann::json j;
    j["vdbpack_version"] = version();
    j["openvdb_version"] = openvdbVersion();
    j["command_line"] = options.commandLine;
    j["source"] = r.source;
    j["solid_grid"] = r.solidGrid;
    j["geometry_source"] = r.geometrySource;
    j["pellets_csv"] = r.pelletsSource;
    j["parameters"] = paramsJson(r.params, r.geometry.voxelSize, r.orientationBins);
    j["geometry"] = geometryJson(r.geometry);
    j["packing_height_mm"] = r.packingHeight;
    j["packing_height_dpv"] = r.geometry.dpv > 0 ? r.packingHeight / r.geometry.dpv : NAN;
    j["packing_height_auto"] = r.heightAuto;
    j["packing_height_rule"] = r.heightRule;
    j["bulk_voidage"] = r.bulkVoidage;
    j["bulk_voidage_stdev"] = r.bulkStdev;
    j["bulk_slices"] = r.bulkSlices;
    j["bulk_z0_mm"] = r.bulkZ0;
    j["bulk_z1_mm"] = r.bulkZ1;
    j["bulk_rule"] = r.bulkRule;
    j["overall_voidage"] = r.overallVoidage;
    j["solid_voxels"] = r.solidVoxels;
    j["ring_width_mm"] = r.radial.empty() ? 0.0 : r.radial[0].rOuter - r.radial[0].rInner;
    j["column_to_pellet_diameter"] = r.columnOverDpv;
    j["dte_mm"] = r.geometry.tubes.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.dte);
    j["dte_over_dpv"] = r.geometry.tubes.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.dteOverDpv);
    j["radial_first_minimum"] = pointJson(r.firstMinimum);
    j["radial_first_peak"] = pointJson(r.firstPeak);
    const ContactStats& c = r.contacts;
    j["contacts"] = c.available ? nlohmann::json{{"available", true},
                                                 {"pellets", c.pellets},
                                                 {"pellets_above_h", c.pelletsAbove},
                                                 {"pairs", c.pairs},
                                                 {"coordination_number", c.coordination},
                                                 {"interior_pellets", c.interiorPellets},
                                                 {"coordination_number_interior", c.coordinationInterior},
                                                 {"distribution", c.distribution}}
                                : nlohmann::json{{"available", false}};
    j["orientation"] = orientationJson(r.orientation);
    j["structure"] = structureJson(r.structure);
    j["pose_table"] = poseBedJson(r.poseBed, r.geometry.voxelSize);
    j["notes"] = r.notes;
    j["analysis_seconds"] = r.seconds;
    j["image_seconds"] = r.imageSeconds;
    return j;
}

std::string bulkFiguresText(const VoidageResult& r)
{
    const BedGeometry& g = r.geometry;
    char buf[512];
    std::string s;
    auto line = [&] { s += buf; };
    std::snprintf(buf, sizeof buf, "bulk voidage %.4f +/- %.4f (%d slices, %.4g <= z <= %.4g mm)\n", r.bulkVoidage,
                  r.bulkStdev, r.bulkSlices, r.bulkZ0, r.bulkZ1);
    line();
    std::snprintf(buf, sizeof buf, "packing height H %.4g mm (%s)\n", r.packingHeight,
                  r.heightAuto ? "automatic" : "given");
    line();
    std::snprintf(buf, sizeof buf, "overall voidage below H %.4f\n", r.overallVoidage);
    line();
    auto point = [&](const char* name, const ProfilePoint& p) {
        if (!p.found) {
            std::snprintf(buf, sizeof buf, "radial %s: not found\n", name);
        } else if (g.dpv > 0) {
            std::snprintf(buf, sizeof buf, "radial %s %.4f at %.4g mm = %.3f d_pv from the wall\n", name, p.voidage,
                          p.wallDistance, p.overDpv);
        } else {
            std::snprintf(buf, sizeof buf, "radial %s %.4f at %.4g mm from the wall\n", name, p.voidage, p.wallDistance);
        }
        line();
    };
    point("first minimum", r.firstMinimum);
    point("first peak", r.firstPeak);
    if (!g.tubes.empty()) {
        std::snprintf(buf, sizeof buf, "equivalent tube diameter d_te %.4g mm = %.3f d_pv\n", r.dte, r.dteOverDpv);
        line();
    }
    if (r.contacts.available) {
        std::snprintf(buf, sizeof buf, "coordination number %.3f (%ld pellets, %ld touching pairs)\n", r.contacts.coordination,
                      r.contacts.pellets, r.contacts.pairs);
        line();
        if (r.contacts.interiorPellets > 0) {
            std::snprintf(buf, sizeof buf, "coordination number of the %ld interior pellets %.3f\n", r.contacts.interiorPellets,
                          r.contacts.coordinationInterior);
            line();
        }
    }
    if (r.orientation.available) {
        std::snprintf(buf, sizeof buf, "mean tilt of the pellet axes %.1f deg (wall layer %.1f deg; random 57.3 deg)\n",
                      r.orientation.all.meanDeg, r.orientation.wall.meanDeg);
        line();
    }
    s += detail::structureText(r);
    std::snprintf(buf, sizeof buf, "analysis %.2f s, pictures %.2f s\n", r.seconds, r.imageSeconds);
    line();
    return s;
}

std::vector<std::string> writeAnalysis(const std::string& outDir, const VoidageResult& r, const WriteOptions& options)
{
    checkOutputDirectory(outDir);
    const fs::path dir(outDir);
    std::vector<std::string> written;
    auto write = [&](const char* name, const std::string& text) {
        const std::string path = (dir / name).string();
        writeFileAtomic(path, text);
        written.push_back(path);
    };
    write("radial.csv", detail::radialCsv(r.radial, {}, 1));
    write("axial.csv", detail::axialCsv(r.axial, {}, {}));
    write("summary.json", summaryJson(r, options).dump(2) + "\n");
    if (options.report) {
        detail::writePictures(dir, r.images, written);
        // Surface meshes that `vdbpack export` wrote into the folder, in name order.
        std::vector<std::string> meshes;
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir, ec)) {
            std::string ext = e.path().extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
            if (e.is_regular_file(ec) && (ext == ".stl" || ext == ".obj" || ext == ".ply"))
                meshes.push_back(e.path().filename().string());
        }
        std::sort(meshes.begin(), meshes.end());
        write("report.html", detail::analysisReportHtml(r, meshes));
    }
    return written;
}

} // namespace vdbpack
