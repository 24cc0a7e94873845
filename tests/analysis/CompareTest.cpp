/// @file tests/analysis/CompareTest.cpp
/// @brief compareBeds() and writeComparison() on synthetic beds with known answers: a bed
/// against itself, two solid cores of known radii (the radial difference is 1 in the rings
/// between them and 0 elsewhere), replicates as one bed with its spread, beds of different
/// columns refused.
#include "analysis/AnalysisTestUtil.h"

#include <vdbpack/Error.h>
#include <vdbpack/Files.h>
#include <vdbpack/analysis/Compare.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace vdbpack;
using namespace vdbpack::test;

namespace {

constexpr double R = 10.0, H_VOXEL = 0.5, DPV = 2.0, HEIGHT = 10.0;
constexpr int RINGS = 10; // 1 mm rings: ring n holds the voxel columns whose centre is at R - n - 1 <= r < R - n

/// A solid core r < @a core (mm) from the base to z = HEIGHT, in a column of radius @a radius.
VoidageResult core(double core, double radius = R, const std::vector<Tube>& tubes = {})
{
    BedGeometry g = column(radius, H_VOXEL, 40.0, DPV);
    g.tubes = tubes;
    const LabelVolume v = labelsFromCentres(g, int32_t(HEIGHT / H_VOXEL), [core](double x, double y, double) {
        return int32_t(std::hypot(x, y) < core ? 1 : 0);
    });
    return analyzeLabels(v, g, params(RINGS, 2, HEIGHT, 0.0));
}

ComparedBed bed(const std::string& label, const std::vector<VoidageResult>& runs)
{
    ComparedBed b;
    b.label = label;
    b.input = "synthetic-" + label;
    b.kind = runs.size() > 1 ? "replicates" : "vdb";
    std::vector<std::string> names;
    for (size_t n = 0; n < runs.size(); ++n) names.push_back(b.input + "/run-" + std::to_string(n));
    b.measured = names;
    b.result = aggregateResults(runs, names);
    return b;
}

const FigureComparison& figure(const Comparison& c, const std::string& key)
{
    for (const FigureComparison& f : c.figures)
        if (f.key == key) return f;
    throw std::runtime_error("no figure " + key);
}

std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const AnalysisError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(Compare, ABedAgainstItselfHasNoDifferences)
{
    const VoidageResult r = core(6.0);
    const Comparison c = compareBeds({bed("A", {r}), bed("B", {r})}, H_VOXEL, "test", 9);
    ASSERT_FALSE(c.figures.empty());
    for (const FigureComparison& f : c.figures) {
        EXPECT_EQ(f.difference[0], 0.0) << f.key;
        EXPECT_EQ(f.difference[1], 0.0) << f.key;
        EXPECT_EQ(f.mean[0], f.mean[1]) << f.key;
    }
    EXPECT_EQ(c.radialRms[1], 0.0);
    EXPECT_EQ(c.radialMaxDifference[1], 0.0);
}

TEST(Compare, TwoCoresDifferByTheirRingsAndTheirFigures)
{
    // Cores of 6 and 4 mm: rings 5 and 6 from the wall (4 <= r < 6) are solid in A, void in
    // B; every other ring is the same in both. So the difference is 1 in 2 of the 10 rings.
    const VoidageResult a = core(6.0), b = core(4.0);
    const Comparison c = compareBeds({bed("A", {a}), bed("B", {b})}, H_VOXEL, "test", 9);
    EXPECT_NEAR(c.radialRms[1], std::sqrt(2.0 / RINGS), 1e-7);
    EXPECT_NEAR(c.radialMaxDifference[1], 1.0, 1e-7);
    ASSERT_EQ(c.beds[1].result.radial.size(), size_t(RINGS));
    for (int n = 0; n < RINGS; ++n) {
        const double d = c.beds[1].result.radial[size_t(n)].voidage - c.beds[0].result.radial[size_t(n)].voidage;
        EXPECT_NEAR(d, n == 4 || n == 5 ? 1.0 : 0.0, 1e-7) << "ring " << n;
    }
    // The bed figures: the difference is that of the two analyses, which is about the
    // area between the cores over the column's, (36 - 16) / 100.
    const FigureComparison& bulk = figure(c, "/bulk_voidage");
    EXPECT_DOUBLE_EQ(bulk.mean[0], a.bulkVoidage);
    EXPECT_DOUBLE_EQ(bulk.difference[1], b.bulkVoidage - a.bulkVoidage);
    EXPECT_NEAR(bulk.difference[1], 0.2, 0.02);
    const FigureComparison& overall = figure(c, "/overall_voidage");
    EXPECT_DOUBLE_EQ(overall.difference[1], b.overallVoidage - a.overallVoidage);
    const FigureComparison& core = figure(c, "/structure/core_voidage");
    EXPECT_DOUBLE_EQ(core.difference[1], b.structure.core.voidage - a.structure.core.voidage);
}

TEST(Compare, ReplicatesAreOneBedWithTheirSpread)
{
    const VoidageResult a = core(6.0), b = core(4.0);
    const Comparison c = compareBeds({bed("A", {a, b}), bed("B", {a})}, H_VOXEL, "test", 9);
    const FigureComparison& bulk = figure(c, "/bulk_voidage");
    EXPECT_EQ(bulk.runs[0], 2);
    EXPECT_EQ(bulk.runs[1], 1);
    EXPECT_NEAR(bulk.mean[0], 0.5 * (a.bulkVoidage + b.bulkVoidage), 1e-12);
    EXPECT_NEAR(bulk.stdev[0], std::abs(a.bulkVoidage - b.bulkVoidage) / std::sqrt(2.0), 1e-12);
    EXPECT_EQ(bulk.stdev[1], 0.0);
    EXPECT_NEAR(bulk.difference[1], a.bulkVoidage - bulk.mean[0], 1e-12);
    // The mean radial profile is half-way in the two rings where the replicates differ.
    EXPECT_NEAR(c.radialRms[1], std::sqrt(2 * 0.25 / RINGS), 1e-7);
}

TEST(Compare, BedsOfDifferentColumnsAreRefused)
{
    const VoidageResult a = core(6.0);
    std::string msg = errorOf([&] { compareBeds({bed("A", {a}), bed("B", {core(6.0, 12.0)})}, H_VOXEL, "test", 9); });
    EXPECT_NE(msg.find("B (synthetic-B)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("24 mm"), std::string::npos) << msg;
    EXPECT_NE(msg.find("20 mm"), std::string::npos) << msg;
    msg = errorOf([&] { compareBeds({bed("A", {a}), bed("B", {core(6.0, R, {Tube{0, 0, 2.0}})})}, H_VOXEL, "test", 9); });
    EXPECT_NE(msg.find("tubes"), std::string::npos) << msg;
    msg = errorOf([&] { compareBeds({bed("A", {a}), bed("B", {a})}, 0.25, "test", 9); });
    EXPECT_NE(msg.find("0.5 mm voxels"), std::string::npos) << msg;
}

TEST(Compare, WritesSummaryAndPage)
{
    AnalysisTempDir dir;
    const VoidageResult a = core(6.0), b = core(4.0);
    const Comparison c = compareBeds({bed("A", {a}), bed("B", {b}), bed("C", {a, b})}, H_VOXEL, "test", 9);
    const std::vector<std::string> written = writeComparison(dir.file("cmp"), c);
    ASSERT_EQ(written.size(), 2u);
    const nlohmann::json j = nlohmann::json::parse(readFile(dir.file("cmp/summary.json")));
    EXPECT_EQ(j["beds"].size(), 3u);
    EXPECT_EQ(j["beds"][2]["runs"], 2);
    EXPECT_DOUBLE_EQ(j["figures"]["bulk_voidage"]["difference"][1].get<double>(), b.bulkVoidage - a.bulkVoidage);
    EXPECT_NEAR(j["radial"]["rms_difference"][1].get<double>(), std::sqrt(2.0 / RINGS), 1e-7);
    EXPECT_EQ(j["radial"]["voidage"].size(), 3u);
    EXPECT_EQ(j["radial"]["voidage"][0].size(), size_t(RINGS));
    EXPECT_DOUBLE_EQ(j["parameters"]["voxel_size_mm"].get<double>(), H_VOXEL);
    const std::string html = readFile(dir.file("cmp/compare.html"));
    for (const char* part : {"compare-radial", "compare-radial-difference", "compare-axial", "synthetic-C", "B &minus; A"})
        EXPECT_NE(html.find(part), std::string::npos) << part;
    EXPECT_EQ(html.find("<script"), std::string::npos) << "the page must render without scripts";
    EXPECT_EQ(html.find("http"), html.find("http://www.w3.org/2000/svg")) << "the page must load nothing";
}
