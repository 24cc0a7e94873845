/// @file tests/io/AnalyzePosesTest.cpp
/// @brief analyzePoses(): a hand-made pose table of upright cylinders with a known
/// voidage and coordination number, overlaps counted once (and pellet voxels in the
/// wall left out), the voxelised bed written and read back, and the errors.
#include "analysis/AnalysisTestUtil.h"

#include <vdbpack/Error.h>
#include <vdbpack/io/Analyze.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/shape/AnalyticShapes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

using namespace vdbpack;
using namespace vdbpack::test;
namespace fs = std::filesystem;

namespace {

constexpr double PI = 3.14159265358979323846;

/// A 60 mm column, 60 mm tall, of 10 x 10 mm solid cylinders (kind C10) at @a h mm.
Bed cylinderBed(double h, const std::string& extraKind = "")
{
    std::string text = "[grid]\nvoxel_size = " + std::to_string(h) +
                       "\n[container]\ntype = \"column\"\ninner_diameter = 60.0\nheight = 60.0\n"
                       "wall_thickness = 1.0\nbase_thickness = 1.0\n"
                       "[[pellets]]\nname = \"C10\"\nshape = \"cylinder\"\ndiameter = 10.0\nheight = 10.0\n";
    if (!extraKind.empty()) text += "fraction = 0.5\n" + extraKind + "fraction = 0.5\n";
    text += "[feed]\ncount = 100\n";
    Bed bed = parseBed(text, "cylinders.toml");
    bed.sourcePath = "cylinders.toml";
    return bed;
}

/// A pose table: header, then one row per pose (id from 0, upright unless @a q given).
std::string row(int id, double x, double y, double z, const char* q = "1,0,0,0")
{
    char buf[160];
    std::snprintf(buf, sizeof buf, "%d,%.6f,%.6f,%.6f,%s\n", id, x, y, z, q);
    return buf;
}
const std::string HEADER = "id,x_mm,y_mm,z_mm,qw,qx,qy,qz\n";

/// Area (mm^2) shared by circles of radii @a r and @a R whose centres are @a d apart.
double lens(double r, double R, double d)
{
    return r * r * std::acos((d * d + r * r - R * R) / (2 * d * r)) + R * R * std::acos((d * d + R * R - r * r) / (2 * d * R)) -
           0.5 * std::sqrt((-d + r + R) * (d + r - R) * (d - r + R) * (d + r + R));
}

std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

} // namespace

TEST(PoseBed, UprightCylindersOnAGridHaveTheirAnalyticVoidage)
{
    // Four layers of 21 upright 10 x 10 mm cylinders on an 11 mm grid (the 5 x 5 grid
    // without its corners) in a 60 mm column, stacked end to end: in the bulk the solid
    // is 21 x pi 5^2 of the pi 30^2 cross-section; each stack of four touches 3 times.
    AnalysisTempDir dir;
    std::string table = HEADER;
    int id = 0;
    for (int m = 0; m < 4; ++m)
        for (int a = -2; a <= 2; ++a)
            for (int b = -2; b <= 2; ++b)
                if (std::abs(a) < 2 || std::abs(b) < 2) table += row(id++, 11.0 * a, 11.0 * b, 5 + 10.0 * m);
    writeFileAtomic(dir.file("poses.csv"), table);
    const double h = 0.25;
    PoseAnalyzeOptions opt;
    opt.images = false;
    const VoidageResult res = analyzePoses(dir.file("poses.csv"), cylinderBed(h), params(30, 4, 40.0, 1.0), opt);
    const double expected = 1 - 21 * 25.0 / 900;
    EXPECT_NEAR(res.bulkVoidage, expected, 2 * PI * 21 * 5 * 0.25 * h / (PI * 900)); // a quarter voxel per circle
    EXPECT_EQ(res.contacts.pairs, 63);
    EXPECT_NEAR(res.contacts.coordination, 1.5, 1e-12);
    ASSERT_TRUE(res.poseBed.available);
    EXPECT_EQ(res.poseBed.pellets, 84);
    EXPECT_EQ(res.poseBed.sharedVoxels, 0);
    EXPECT_EQ(res.poseBed.containerVoxels, 0);
    // The structure figures: solid cylinders are their own envelope; 42 bulk pellets, upright.
    EXPECT_NEAR(res.structure.envelopeShare, 1 - res.bulkVoidage, 1e-12);
    EXPECT_EQ(res.structure.tilt.counts[0], 42);
    EXPECT_EQ(res.structure.holeFillNote, "the pellets have no holes");
    EXPECT_EQ(res.pelletsSource, dir.file("poses.csv"));
}

TEST(PoseBed, OverlapsAreCountedOnceAndWallVoxelsLeftOut)
{
    // Two cylinders whose axes are 8 mm apart share a lens of 8.175 mm^2 x 10 mm; a third
    // reaches 2 mm beyond the inner wall (R = 30 mm) at x = 27 mm.
    AnalysisTempDir dir;
    writeFileAtomic(dir.file("poses.csv"), HEADER + row(0, -12, 0, 5) + row(1, -4, 0, 5) + row(2, 27, 0, 5));
    const double h = 0.2;
    const Bed bed = cylinderBed(h);
    PoseAnalyzeOptions opt;
    opt.images = false;
    const VoidageResult res = analyzePoses(dir.file("poses.csv"), bed, params(30, 5, 10.0, 0.0), opt);
    const PoseBedStats& s = res.poseBed;
    const double v3 = h * h * h;
    const double tol = 0.25 * h * 10 * (4 * 5 * std::acos(0.8) + 1.0) / v3; // the lens outline, a quarter voxel
    EXPECT_NEAR(double(s.sharedVoxels), lens(5, 5, 8) * 10 / v3, tol);
    const double outside = PI * 25 - lens(5, 30, 27);
    EXPECT_NEAR(double(s.containerVoxels), outside * 10 / v3, 0.25 * h * 10 * 2 * 5 * 2.0 / v3);
    // Exactly: the claimed voxels are the union of the three voxel sets, and the solid
    // measured below H is the claimed voxels minus those in the wall.
    long long own = 0;
    for (double x : {-12.0, -4.0, 27.0}) {
        Pose p;
        p.com = Vec3d(x, 0, 5);
        own += (long long)voxelize(*bed.population.kinds[0].shape, p, h).voxelCount();
    }
    EXPECT_EQ(s.claimedVoxels, own - s.sharedVoxels);
    EXPECT_EQ(res.solidVoxels, s.claimedVoxels - s.containerVoxels);
    EXPECT_GT(s.sharedVoxels, 0);
    bool noted = false;
    for (const std::string& n : res.notes) noted = noted || n.find("the pellets overlap") != std::string::npos;
    EXPECT_TRUE(noted);
}

TEST(PoseBed, WritesTheVoxelisedBedThatAnalyzesTheSame)
{
    AnalysisTempDir dir;
    writeFileAtomic(dir.file("poses.csv"), HEADER + row(0, -6, 0, 5) + row(1, 6, 0, 5, "0.7071068,0.7071068,0,0"));
    PoseAnalyzeOptions opt;
    opt.images = false;
    opt.bedOutDir = dir.file("out");
    const VoidageResult res = analyzePoses(dir.file("poses.csv"), cylinderBed(0.5), params(30, 5, 12.0, 0.0), opt);
    ASSERT_TRUE(fs::exists(dir.file("out/bed.vdb")));
    AnalyzeOptions ao;
    ao.images = false;
    const VoidageResult back = analyzeBed(dir.file("out/bed.vdb"), params(30, 5, 12.0, 0.0), ao);
    EXPECT_EQ(back.solidVoxels, res.solidVoxels);
    EXPECT_EQ(back.bulkVoidage, res.bulkVoidage);
    EXPECT_EQ(back.contacts.pairs, res.contacts.pairs);
    EXPECT_EQ(back.pelletsSource, dir.file("out/pellets.csv"));
    EXPECT_EQ(back.structure.tilt.counts, res.structure.tilt.counts); // kinds and poses came along
    EXPECT_TRUE(back.structure.envelopeAvailable);

    // The table is never overwritten by the bed's pellets.csv.
    writeFileAtomic(dir.file("out/pellets.csv"), HEADER + row(0, -6, 0, 5));
    const std::string msg = errorOf([&] { analyzePoses(dir.file("out/pellets.csv"), cylinderBed(0.5), params(30, 5, 12.0, 0.0), opt); });
    EXPECT_NE(msg.find("would overwrite the pose table"), std::string::npos) << msg;
}

TEST(PoseBed, ErrorsNameTheFileLineAndColumn)
{
    AnalysisTempDir dir;
    const std::string path = dir.file("poses.csv");
    auto errorFor = [&](const std::string& text, const Bed& bed) {
        writeFileAtomic(path, text);
        PoseAnalyzeOptions opt;
        opt.images = false;
        return errorOf([&] { analyzePoses(path, bed, params(30, 5, 10.0, 0.0), opt); });
    };
    const Bed one = cylinderBed(0.5);
    const Bed two = cylinderBed(0.5, "[[pellets]]\nname = \"R10\"\nshape = \"ring\"\ndiameter = 10.0\nheight = 10.0\nhole_diameter = 4.0\n");

    // Several kinds need a kind column, naming known kinds.
    std::string msg = errorFor(HEADER + row(0, 0, 0, 5), two);
    EXPECT_NE(msg.find(path + ": the bed file cylinders.toml has 2 pellet kinds (C10, R10)"), std::string::npos) << msg;
    msg = errorFor("id,kind,x_mm,y_mm,z_mm,qw,qx,qy,qz\n0,C10,0,0,5,1,0,0,0\n1,R12,12,0,5,1,0,0,0\n", two);
    EXPECT_NE(msg.find(path + ":3: column kind (field 2): unknown pellet kind \"R12\""), std::string::npos) << msg;
    EXPECT_NO_THROW(errorFor("id,kind,x_mm,y_mm,z_mm,qw,qx,qy,qz\n0,C10,0,0,5,1,0,0,0\n1,R10,12,0,5,1,0,0,0\n", two));
    msg = errorFor("id,kind,x_mm,y_mm,z_mm,qw,qx,qy,qz\n0,HC1,0,0,5,1,0,0,0\n", one);
    EXPECT_NE(msg.find(":2: column kind (field 2): unknown pellet kind \"HC1\""), std::string::npos) << msg;
    EXPECT_EQ(errorFor("id,kind,x_mm,y_mm,z_mm,qw,qx,qy,qz\n0,,0,0,5,1,0,0,0\n", one), "(no error)");

    // A pellet no part of which can be in the column.
    msg = errorFor(HEADER + row(0, 0, 0, 5) + row(7, 40, 0, 5), one);
    EXPECT_NE(msg.find(path + ":3: columns x_mm,y_mm,z_mm: pellet 7 at (40, 0, 5) mm is outside the container"), std::string::npos)
        << msg;
    msg = errorFor(HEADER + row(0, 0, 0, -20), one);
    EXPECT_NE(msg.find("below the base"), std::string::npos) << msg;

    // Bad table rows come from the reader, with line and column.
    msg = errorFor(HEADER + "0,1,2,x,1,0,0,0\n", one);
    EXPECT_NE(msg.find(path + ":2: column z_mm (field 4) must be a finite number"), std::string::npos) << msg;
    msg = errorFor(HEADER + "0,1,2,5,0,0,0,0\n", one);
    EXPECT_NE(msg.find("zero length"), std::string::npos) << msg;

    // Only columns can be measured.
    const Bed box = parseBed("[grid]\nvoxel_size = 0.5\n[container]\ntype = \"box\"\nsize_x = 40.0\nsize_y = 40.0\nheight = 40.0\n"
                             "wall_thickness = 1.0\nbase_thickness = 1.0\n[[pellets]]\nshape = \"sphere\"\ndiameter = 5.0\n"
                             "[feed]\ncount = 1\n[analysis]\nrings = 10\n",
                             "box.toml");
    msg = errorFor(HEADER + row(0, 0, 0, 5), box);
    EXPECT_NE(msg.find("the container is a box"), std::string::npos) << msg;
}
