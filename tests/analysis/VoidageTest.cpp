/// @file tests/analysis/VoidageTest.cpp
/// @brief The measuring engine on synthetic beds with known answers: rings of an
/// annulus, slices of a stack of slabs, the bulk of a hollow cylinder, empty and full
/// columns (with tubes), the ring-count limit, the automatic packing height and the
/// coordination number of a chain of boxes.
#include "analysis/AnalysisTestUtil.h"

#include <vdbpack/Error.h>
#include <vdbpack/analysis/Voidage.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace vdbpack;
using namespace vdbpack::test;

namespace {

constexpr double PI = 3.14159265358979323846;

/// Voidage tolerance for a digital circle of radius r (mm) bounding a solid in a region of
/// area A (mm^2): the circle is reproduced within a quarter of a voxel h of radius.
double circleTolerance(double r, double h, double area) { return 2 * PI * r * 0.25 * h / area; }

} // namespace

TEST(Voidage, AnnulusGivesKnownRingVoidages)
{
    // Column R = 20 mm at 0.2 mm, 10 rings of 2 mm; solid annulus 7.3 <= r < 13.1 mm.
    const double R = 20, h = 0.2, r1 = 7.3, r2 = 13.1;
    const BedGeometry g = column(R, h);
    const LabelVolume v = labelsFromCentres(g, 20, [&](double x, double y, double) {
        const double r = std::hypot(x, y);
        return r >= r1 && r < r2 ? 1 : 0;
    });
    const VoidageResult res = analyzeLabels(v, g, params(10, 5, 4.0));
    ASSERT_EQ(res.radial.size(), 10u);
    for (int n = 0; n < 10; ++n) {
        const RadialRing& ring = res.radial[size_t(n)];
        EXPECT_NEAR(ring.rOuter, R - 2 * n, 1e-12);
        EXPECT_NEAR(ring.wallDistance, 2 * n + 1, 1e-12);
        const double ro = ring.rOuter, ri = ring.rInner, area = PI * (ro * ro - ri * ri);
        const double a = std::clamp(r1, ri, ro), b = std::clamp(r2, ri, ro);
        const double expected = 1 - (b * b - a * a) / (ro * ro - ri * ri);
        if (expected == 0 || expected == 1) {
            EXPECT_EQ(ring.voidage, expected) << "ring " << n; // whole rings are exact
        } else {
            const double rb = (r1 > ri && r1 < ro) ? r1 : r2;
            EXPECT_NEAR(ring.voidage, expected, circleTolerance(rb, h, area)) << "ring " << n;
        }
        EXPECT_EQ(ring.tubeFraction, 0.0);
    }
    EXPECT_NEAR(res.radial[3].voidage, 1 - (13.1 * 13.1 - 144) / 52.0, circleTolerance(13.1, h, PI * 52));
    EXPECT_NEAR(res.radial[6].voidage, 1 - (64 - 7.3 * 7.3) / 28.0, circleTolerance(7.3, h, PI * 28));
    // First minimum (no d_pv: local minimum of the smoothed profile) is in the solid.
    ASSERT_TRUE(res.firstMinimum.found);
    EXPECT_GE(res.firstMinimum.ring, 3);
    EXPECT_LE(res.firstMinimum.ring, 6);
}

TEST(Voidage, StackOfSlabsGivesKnownAxialProfile)
{
    // R = 10 mm at 0.5 mm; 5-voxel (2.5 mm) slices; H = 20 mm (40 layers).
    const BedGeometry g = column(10, 0.5);
    const LabelVolume v = labelsFromCentres(g, 40, [&](double x, double y, double z) {
        if (std::hypot(x, y) >= 10) return 0;
        const int k = int(std::floor(z / 0.5));
        return (k < 10 || (k >= 20 && k < 25) || k == 27 || k == 28) ? 1 : 0;
    });
    const VoidageResult res = analyzeLabels(v, g, params(5, 5, 20.0));
    const double expected[8] = {0, 0, 1, 1, 0, 0.6, 1, 1};
    ASSERT_EQ(res.axial.size(), 8u);
    for (size_t s = 0; s < 8; ++s) {
        EXPECT_NEAR(res.axial[s].voidage, expected[s], 1e-12) << "slice " << s;
        EXPECT_NEAR(res.axial[s].z0, 2.5 * double(s), 1e-12);
        EXPECT_NEAR(res.axial[s].z1, 2.5 * double(s + 1), 1e-12);
        EXPECT_EQ(res.axial[s].layers, 5);
    }
    EXPECT_FALSE(res.heightAuto);
    EXPECT_NEAR(res.packingHeight, 20.0, 1e-12);
    // No end exclusion: the bulk is the plain mean of the 8 slices.
    EXPECT_NEAR(res.bulkVoidage, 4.6 / 8, 1e-12);
    EXPECT_EQ(res.bulkSlices, 8);
}

TEST(Voidage, PartialTopSliceAndGivenHeight)
{
    // H = 3.5 mm at 0.2 mm: the 17 layers with centres 0.1 .. 3.3 mm are below H.
    const BedGeometry g = column(5, 0.2);
    const LabelVolume v = labelsFromCentres(g, 30, [](double, double, double) { return 1; });
    const VoidageResult res = analyzeLabels(v, g, params(5, 5, 3.5));
    ASSERT_EQ(res.axial.size(), 4u); // 5 + 5 + 5 + 2 layers
    EXPECT_EQ(res.axial.back().layers, 2);
    EXPECT_NEAR(res.axial.back().z1, 3.4, 1e-12);
    EXPECT_FALSE(res.axial.back().inBulk); // partial slices are not in the bulk
    EXPECT_EQ(res.bulkSlices, 3);
    EXPECT_EQ(res.bulkVoidage, 0.0);
}

TEST(Voidage, HollowCylinderGivesKnownBulk)
{
    // Shell 6 <= r < 15 mm in R = 20 mm, full height; H = 10 mm; 1 mm slices; d_pv = 2 mm
    // and one d_pv cut at both ends leave the slices centred at 2.5 .. 7.5 mm.
    const double R = 20, h = 0.2;
    const BedGeometry g = column(R, h, 0, 2.0);
    const LabelVolume v = labelsFromCentres(g, 60, [](double x, double y, double) {
        const double r = std::hypot(x, y);
        return r >= 6 && r < 15 ? 1 : 0;
    });
    const VoidageResult res = analyzeLabels(v, g, params(20, 5, 10.0, 1.0));
    const double expected = 1 - (15.0 * 15 - 6 * 6) / (R * R);
    const double tol = circleTolerance(6 + 15 + R, h, PI * R * R);
    EXPECT_NEAR(res.bulkVoidage, expected, tol);
    EXPECT_EQ(res.bulkSlices, 6);
    EXPECT_NEAR(res.bulkZ0, 2.0, 1e-12);
    EXPECT_NEAR(res.bulkZ1, 8.0, 1e-12);
    EXPECT_NEAR(res.bulkStdev, 0.0, 1e-12); // identical slices
    EXPECT_NEAR(res.overallVoidage, res.bulkVoidage, 1e-12);
    for (const AxialSlice& s : res.axial) EXPECT_EQ(s.inBulk, s.z > 2 && s.z < 8);
    // Digital volume: the solid voxels times h^3 against the shell volume.
    EXPECT_NEAR(double(res.solidVoxels) * h * h * h, PI * (15.0 * 15 - 36) * 10, 2 * PI * 21 * 0.25 * h * 10);
}

TEST(Voidage, EmptyColumnIsVoidEverywhere)
{
    const BedGeometry g = column(10, 0.25, 12.0, 2.0);
    const LabelVolume v = labelsFromCentres(g, 40, [](double, double, double) { return 0; });
    const VoidageResult res = analyzeLabels(v, g, params(10, 4, 8.0, 1.0));
    for (const AxialSlice& s : res.axial) EXPECT_EQ(s.voidage, 1.0);
    for (const RadialRing& r : res.radial) EXPECT_EQ(r.voidage, 1.0);
    EXPECT_EQ(res.bulkVoidage, 1.0);
    EXPECT_EQ(res.bulkStdev, 0.0);
    EXPECT_FALSE(res.firstMinimum.found);
    EXPECT_FALSE(res.firstPeak.found);

    // Automatic height: no solid, so H is the column height; unknown column height: error.
    const VoidageResult autoRes = analyzeLabels(v, g, params(10, 4, 0, 1.0));
    EXPECT_TRUE(autoRes.heightAuto);
    EXPECT_NEAR(autoRes.packingHeight, 12.0, 1e-12);
    BedGeometry noHeight = g;
    noHeight.height = 0;
    EXPECT_THROW(analyzeLabels(v, noHeight, params(10, 4, 0, 1.0)), AnalysisError);
}

TEST(Voidage, FullColumnReportsTubeFractionInTubeRings)
{
    // Everything solid, tubes included (as a CT scan would see them): the tube voxels
    // are never solid, so each ring's voidage is its tube fraction.
    BedGeometry g = column(20, 0.2);
    g.tubes = {Tube{5, 0, 4}, Tube{-8, -8, 3}};
    const LabelVolume v = labelsFromCentres(g, 10, [](double, double, double) { return 1; });
    const VoidageResult res = analyzeLabels(v, g, params(20, 5, 2.0));
    int tubeRings = 0;
    for (const RadialRing& r : res.radial) {
        EXPECT_NEAR(r.voidage, r.tubeFraction, 1e-12);
        tubeRings += r.tubeFraction > 0;
    }
    EXPECT_GE(tubeRings, 5);
    for (const AxialSlice& s : res.axial) EXPECT_EQ(s.voidage, 0.0); // the free section excludes tubes
    EXPECT_NEAR(res.dte, equivalentTubeDiameter(20, g.tubes), 1e-12);

    // A central tube: the rings inside it read 1.0.
    g.tubes = {Tube{0, 0, 8}};
    const VoidageResult central = analyzeLabels(v, g, params(20, 5, 2.0));
    for (const RadialRing& r : central.radial) {
        if (r.rOuter <= 4) {
            EXPECT_EQ(r.voidage, 1.0);
            EXPECT_EQ(r.tubeFraction, 1.0);
        }
        if (r.rInner >= 4) {
            EXPECT_EQ(r.voidage, 0.0);
        }
    }
}

TEST(Voidage, EquivalentTubeDiameter)
{
    // Spec: a 103 mm column with one 32 mm tube has d_te = 71.0 mm; no tubes: D.
    EXPECT_NEAR(equivalentTubeDiameter(51.5, {Tube{0, 0, 32}}), 71.0, 0.05);
    EXPECT_NEAR(equivalentTubeDiameter(51.5, {}), 103.0, 1e-12);
}

TEST(Voidage, RefusesRingsNarrowerThanAVoxel)
{
    const BedGeometry g = column(20, 0.2); // R / h = 100
    const LabelVolume v = labelsFromCentres(g, 5, [](double, double, double) { return 0; });
    EXPECT_NO_THROW(analyzeLabels(v, g, params(100, 5, 1.0)));
    try {
        analyzeLabels(v, g, params(101, 5, 1.0));
        FAIL() << "101 rings of 0.198 mm in 0.2 mm voxels must be refused";
    } catch (const AnalysisError& e) {
        EXPECT_NE(std::string(e.what()).find("finest allowed is 100 rings"), std::string::npos) << e.what();
    }
}

TEST(Voidage, RefusesBadParameters)
{
    BedGeometry g = column(10, 0.5, 20);
    const LabelVolume v = labelsFromCentres(g, 10, [](double, double, double) { return 1; });
    EXPECT_THROW(analyzeLabels(v, g, params(5, 5, 25.0)), AnalysisError); // H above the column
    EXPECT_THROW(analyzeLabels(v, g, params(5, 0, 2.0)), AnalysisError);  // slice of 0 voxels
    EXPECT_THROW(analyzeLabels(v, g, params(5, 5, 2.0, 1.0)), AnalysisError); // end exclusion, no d_pv
    g.dpv = 2;
    g.tubes = {Tube{9, 0, 4}};
    EXPECT_THROW(analyzeLabels(v, g, params(5, 5, 2.0)), AnalysisError); // tube through the wall
}

TEST(Voidage, ShortBedUsesItsMiddleThirdForTheBulk)
{
    // H = 7.5 mm is shorter than two end cuts of 5 mm: the bulk is the middle third.
    const BedGeometry g = column(10, 0.5, 20, 5.0);
    const LabelVolume v = labelsFromCentres(g, 15, [](double, double, double z) { return z < 1.5 ? 1 : 0; });
    const VoidageResult res = analyzeLabels(v, g, params(5, 2, 7.5, 1.0)); // 1 mm slices
    EXPECT_NEAR(res.bulkZ0, 2.5, 1e-12);
    EXPECT_NEAR(res.bulkZ1, 5.0, 1e-12);
    EXPECT_EQ(res.bulkSlices, 3); // centres 2.5, 3.5 and 4.5 mm
    EXPECT_EQ(res.bulkVoidage, 1.0);
    EXPECT_NE(res.bulkRule.find("middle third"), std::string::npos);
    ASSERT_FALSE(res.notes.empty());
}

TEST(Voidage, AutomaticHeightFindsTheTopOfTheDenseBed)
{
    // Solid fraction 0.6 up to z = 30 mm, then one loose pellet-sized blob at 40 mm.
    const BedGeometry g = column(10, 0.5, 60.0);
    const LabelVolume v = labelsFromCentres(g, 100, [](double x, double y, double z) {
        if (z < 30) {
            const int i = int(std::floor(x / 0.5)), j = int(std::floor(y / 0.5));
            return ((i + 100) * 7 + (j + 100) * 3) % 5 < 3 ? 1 : 0;
        }
        return (z > 40 && z < 42 && std::hypot(x - 3, y) < 1.5) ? 1 : 0;
    });
    const VoidageResult res = analyzeLabels(v, g, params(5, 2, 0));
    EXPECT_TRUE(res.heightAuto);
    EXPECT_NEAR(res.packingHeight, 30.0, 1e-12);
    EXPECT_NE(res.heightRule.find("median"), std::string::npos);
    EXPECT_NEAR(res.bulkVoidage, res.axial[3].voidage, 1e-12);
}

TEST(Voidage, ChainOfThreeTouchingBoxesHasCoordinationFourThirds)
{
    // Boxes of 4^3 voxels along x: 1 touches 2, 2 touches 3. A fourth box touching box 1
    // along an edge only is not a contact (faces only).
    const BedGeometry g = column(10, 0.5);
    LabelVolume v;
    v.min = Ijk{-8, -8, 0};
    v.max = Ijk{8, 8, 9};
    v.hasIds = true;
    v.label = [](int32_t i, int32_t j, int32_t k) -> int32_t {
        if (i >= -6 && i < 6 && j >= 0 && j < 4 && k >= 0 && k < 4) return (i + 6) / 4 + 1;
        return 0;
    };
    VoidageResult res = analyzeLabels(v, g, params(5, 5, 5.0));
    ASSERT_TRUE(res.contacts.available);
    EXPECT_EQ(res.contacts.pellets, 3);
    EXPECT_EQ(res.contacts.pairs, 2);
    EXPECT_NEAR(res.contacts.coordination, 4.0 / 3.0, 1e-12);
    ASSERT_EQ(res.contacts.distribution.size(), 3u);
    EXPECT_EQ(res.contacts.distribution[1], 2);
    EXPECT_EQ(res.contacts.distribution[2], 1);

    v.label = [](int32_t i, int32_t j, int32_t k) -> int32_t {
        if (i >= -6 && i < 6 && j >= 0 && j < 4 && k >= 0 && k < 4) return (i + 6) / 4 + 1;
        if (i >= -6 && i < -2 && j >= 4 && j < 8 && k >= 4 && k < 8) return 4; // edge contact with box 1
        return 0;
    };
    res = analyzeLabels(v, g, params(5, 5, 5.0));
    EXPECT_EQ(res.contacts.pellets, 4);
    EXPECT_EQ(res.contacts.pairs, 2);
    EXPECT_NEAR(res.contacts.coordination, 1.0, 1e-12);

    // Without ids there is no coordination number.
    v.hasIds = false;
    res = analyzeLabels(v, g, params(5, 5, 5.0));
    EXPECT_FALSE(res.contacts.available);
}

TEST(Voidage, ParsesTubes)
{
    const std::vector<Tube> t = parseTubes("0,0,32; 9.24,0,8");
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[1].x, 9.24);
    EXPECT_EQ(t[1].diameter, 8);
    EXPECT_TRUE(parseTubes("none").empty());
    EXPECT_THROW(parseTubes("0,0"), AnalysisError);
    EXPECT_THROW(parseTubes("0,0,-1"), AnalysisError);
    EXPECT_THROW(parseTubes("a,0,1"), AnalysisError);
}
