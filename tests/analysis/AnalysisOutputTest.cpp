/// @file tests/analysis/AnalysisOutputTest.cpp
/// @brief The analysis files (csv, json, report.html with SVG and PNG) and the
/// aggregate of several runs with the spread across them.
#include "analysis/AnalysisTestUtil.h"

#include <vdbpack/Error.h>
#include <vdbpack/analysis/AnalysisOutput.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/Analyze.h>
#include <vdbpack/io/VdbFile.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace vdbpack;
using namespace vdbpack::test;
namespace fs = std::filesystem;

namespace {

/// A shell bed a <= r < b in a 10 mm column, layers [0, layers).
VoidageResult shellBed(double a, double b, int layers, double H)
{
    const BedGeometry g = column(10, 0.25, 20, 2.0);
    const LabelVolume v = labelsFromCentres(g, layers, [a, b](double x, double y, double) {
        const double r = std::hypot(x, y);
        return r >= a && r < b ? 1 : 0;
    });
    return analyzeLabels(v, g, params(10, 4, H, 1.0));
}

size_t count(const std::string& text, const std::string& what)
{
    size_t n = 0;
    for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

size_t lines(const std::string& text) { return size_t(std::count(text.begin(), text.end(), '\n')); }

} // namespace

TEST(AnalysisOutput, WritesCsvJsonAndReport)
{
    AnalysisTempDir dir;
    const VoidageResult res = shellBed(2, 6, 40, 10.0);
    WriteOptions wo;
    wo.commandLine = "vdbpack analyze test";
    const std::vector<std::string> written = writeAnalysis(dir.file("out"), res, wo);
    EXPECT_EQ(written.size(), 4u); // no pictures from analyzeLabels
    const std::string radial = readFile(dir.file("out/radial.csv"));
    const std::string axial = readFile(dir.file("out/axial.csv"));
    EXPECT_EQ(lines(radial), 11u);
    EXPECT_EQ(lines(axial), res.axial.size() + 1);
    EXPECT_EQ(radial.substr(0, radial.find('\n')),
              "ring,r_inner_mm,r_outer_mm,wall_distance_mm,wall_distance_dpv,wall_distance_dps,voidage,voidage_stdev,"
              "runs,tube_fraction,solid_voxels,ring_voxels");
    const nlohmann::json j = nlohmann::json::parse(readFile(dir.file("out/summary.json")));
    EXPECT_NEAR(j.at("bulk_voidage").get<double>(), res.bulkVoidage, 1e-12);
    EXPECT_EQ(j.at("command_line"), "vdbpack analyze test");
    EXPECT_EQ(j.at("parameters").at("rings"), 10);
    EXPECT_EQ(j.at("parameters").at("height"), 10.0);
    EXPECT_EQ(j.at("geometry").at("dps_mm"), nullptr);
    EXPECT_FALSE(j.at("packing_height_auto").get<bool>());
    // The structure figures: bands known (d_pv given), no shapes and no poses.
    const nlohmann::json& st = j.at("structure");
    EXPECT_NEAR(st.at("wall_0_5_dpv_voidage").get<double>(), res.structure.wallHalf.voidage, 1e-12);
    EXPECT_NEAR(st.at("core_voidage").get<double>(), res.structure.core.voidage, 1e-12);
    EXPECT_EQ(st.at("bands").at("core").at("free_voxels").get<long long>(), res.structure.core.free);
    EXPECT_EQ(st.at("tube_0_5_dpv_voidage"), nullptr);
    EXPECT_EQ(st.at("envelope_solid_share"), nullptr);
    EXPECT_FALSE(st.at("envelope_note").get<std::string>().empty());
    EXPECT_FALSE(st.at("hole_fill").at("available").get<bool>());
    EXPECT_FALSE(st.at("tilt").at("available").get<bool>());
    EXPECT_EQ(j.at("pose_table"), nullptr);
    const std::string text = bulkFiguresText(res);
    EXPECT_NE(text.find("wall band voidage"), std::string::npos) << text;
    EXPECT_NE(text.find("envelope solid share: not available"), std::string::npos) << text;
    const std::string html = readFile(dir.file("out/report.html"));
    EXPECT_NE(html.find("Structure of the bulk"), std::string::npos);
    EXPECT_NE(html.find("voidage within 0.5 d_pv of the wall"), std::string::npos);
    EXPECT_EQ(count(html, "<svg"), 2u); // radial and axial (no ids, no poses)
    EXPECT_NE(html.find("bulk voidage"), std::string::npos);
    EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg")); // no network resources
}

TEST(AnalysisOutput, ReportOfAFileBedEmbedsThePictures)
{
    AnalysisTempDir dir;
    // A small bed of two touching pellets in a 10 mm column.
    BedVdb bed;
    bed.voxelSize = 0.25;
    bed.pelletId = openvdb::Int32Grid::create(0);
    bed.pelletId->setTransform(latticeTransform(0.25));
    for (int32_t i = -12; i < 12; ++i)
        for (int32_t j = -6; j < 6; ++j)
            for (int32_t k = 0; k < 16; ++k) bed.pelletId->tree().setValue(openvdb::Coord(i, j, k), i < 0 ? 1 : 2);
    bed.metadata = {{"container_kind", "column"},
                    {"container_inner_radius_mm", "10"},
                    {"container_height_mm", "20"},
                    {"pellet_diameter_dpv_mm", "1"}};
    writeBedVdb(dir.file("bed.vdb"), bed);
    const VoidageResult res = analyzeBed(dir.file("bed.vdb"), params(10, 4, 4.0, 1.0));
    ASSERT_EQ(res.images.size(), 3u);
    for (const auto& img : res.images) {
        ASSERT_GT(img.png.size(), 8u);
        EXPECT_EQ(img.png[1], 'P');
        EXPECT_EQ(img.png[2], 'N');
        EXPECT_EQ(img.png[3], 'G');
    }
    EXPECT_NEAR(res.contacts.coordination, 1.0, 1e-12);
    writeAnalysis(dir.path(), res);
    const std::string html = readFile(dir.file("report.html"));
    EXPECT_EQ(count(html, "data:image/png;base64,"), 3u);
    EXPECT_EQ(count(html, "<svg"), 3u); // radial, axial, contacts
    EXPECT_TRUE(fs::exists(dir.file("bed-3d.png")));
}

TEST(AnalysisOutput, AggregateAveragesRunsWithTheirSpread)
{
    AnalysisTempDir dir;
    const VoidageResult a = shellBed(2, 6, 40, 10.0), b = shellBed(3, 7, 44, 11.0);
    writeAnalysis(dir.file("a"), a);
    writeAnalysis(dir.file("b"), b);
    const AggregateResult agg = aggregateRuns({dir.file("a"), dir.file("b")}, dir.file("mean"));
    ASSERT_FALSE(agg.figures.empty());
    const RunFigure& bulk = agg.figures[0];
    EXPECT_EQ(bulk.key, "/bulk_voidage");
    EXPECT_NEAR(bulk.mean, 0.5 * (a.bulkVoidage + b.bulkVoidage), 1e-7);
    EXPECT_NEAR(bulk.stdev, std::abs(a.bulkVoidage - b.bulkVoidage) / std::sqrt(2.0), 1e-7);
    bool core = false;
    for (const RunFigure& f : agg.figures)
        if (f.key == "/structure/core_voidage") {
            core = true;
            EXPECT_NEAR(f.mean, 0.5 * (a.structure.core.voidage + b.structure.core.voidage), 1e-12);
            EXPECT_EQ(f.count, 2);
        }
    EXPECT_TRUE(core) << "the core voidage is averaged across the runs";
    ASSERT_EQ(agg.radial.size(), 10u);
    for (size_t n = 0; n < 10; ++n) {
        EXPECT_NEAR(agg.radial[n].voidage, 0.5 * (a.radial[n].voidage + b.radial[n].voidage), 1e-7);
        EXPECT_NEAR(agg.radialStdev[n], std::abs(a.radial[n].voidage - b.radial[n].voidage) / std::sqrt(2.0), 1e-7);
    }
    // b reaches one slice higher: that slice is the mean of one run.
    ASSERT_EQ(agg.axial.size(), b.axial.size());
    EXPECT_EQ(agg.axialRuns.front(), 2);
    EXPECT_EQ(agg.axialRuns.back(), 1);
    EXPECT_EQ(agg.axialStdev.back(), 0.0);
    const nlohmann::json j = nlohmann::json::parse(readFile(dir.file("mean/summary.json")));
    EXPECT_NEAR(j.at("bulk_voidage").get<double>(), bulk.mean, 1e-12);
    EXPECT_EQ(j.at("runs").size(), 2u);
    const std::string html = readFile(dir.file("mean/report.html"));
    EXPECT_NE(html.find("<polygon"), std::string::npos); // the spread band
    EXPECT_EQ(lines(readFile(dir.file("mean/radial.csv"))), 11u);

    // Runs with different ring counts cannot be averaged.
    const BedGeometry g = column(10, 0.25, 20, 2.0);
    const LabelVolume v = labelsFromCentres(g, 40, [](double, double, double) { return 0; });
    writeAnalysis(dir.file("c"), analyzeLabels(v, g, params(20, 4, 10.0, 1.0)));
    EXPECT_THROW(aggregateRuns({dir.file("a"), dir.file("c")}, dir.file("bad")), AnalysisError);
    EXPECT_THROW(aggregateRuns({dir.file("a"), dir.file("nothing")}, dir.file("bad")), IoError);
}
