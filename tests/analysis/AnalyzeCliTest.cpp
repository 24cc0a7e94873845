/// @file tests/analysis/AnalyzeCliTest.cpp
/// @brief `vdbpack analyze` and `vdbpack aggregate` end to end on a small synthetic bed:
/// exit codes, output files, and the error message for a file without geometry.
#include "analysis/AnalysisTestUtil.h"

#include <vdbpack/Files.h>
#include <vdbpack/io/VdbFile.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

using namespace vdbpack;
using namespace vdbpack::test;
namespace fs = std::filesystem;

namespace {

/// Run the vdbpack binary with @a args; @return its exit code, stderr in @a err.
int runCli(const std::string& args, const AnalysisTempDir& dir, std::string* err = nullptr)
{
    const std::string errFile = dir.file("stderr.txt");
    const std::string cmd = std::string(VDBPACK_BINARY) + " " + args + " > " + dir.file("stdout.txt") + " 2> " + errFile;
    const int status = std::system(cmd.c_str());
    if (err) *err = readFile(errFile);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Two touching 4 x 4 x 6 mm pellets in a 16 mm column at 0.5 mm.
void writeBed(const std::string& path, bool metadata)
{
    BedVdb bed;
    bed.voxelSize = 0.5;
    bed.pelletId = openvdb::Int32Grid::create(0);
    bed.pelletId->setTransform(latticeTransform(0.5));
    for (int32_t i = -8; i < 8; ++i)
        for (int32_t j = -4; j < 4; ++j)
            for (int32_t k = 0; k < 12; ++k) bed.pelletId->tree().setValue(openvdb::Coord(i, j, k), i < 0 ? 1 : 2);
    if (metadata)
        bed.metadata = {{"container_kind", "column"},
                        {"container_inner_radius_mm", "8"},
                        {"container_height_mm", "20"},
                        {"pellet_diameter_dpv_mm", "2"}};
    writeBedVdb(path, bed);
}

} // namespace

TEST(AnalyzeCli, AnalyzeAndAggregate)
{
    AnalysisTempDir dir;
    fs::create_directories(dir.file("a"));
    fs::create_directories(dir.file("b"));
    writeBed(dir.file("a/bed.vdb"), true);
    writeBed(dir.file("b/bed.vdb"), true);
    std::string err;
    ASSERT_EQ(runCli("analyze " + dir.file("a/bed.vdb") + " --rings 8 --height 6 -q --no-report", dir, &err), 0) << err;
    for (const char* f : {"radial.csv", "axial.csv", "summary.json"}) EXPECT_TRUE(fs::exists(dir.file(std::string("a/") + f)));
    EXPECT_FALSE(fs::exists(dir.file("a/report.html")));
    ASSERT_EQ(runCli("analyze " + dir.file("b/bed.vdb") + " --rings 8 --height auto -o " + dir.file("b-out"), dir, &err), 0) << err;
    EXPECT_TRUE(fs::exists(dir.file("b-out/report.html")));
    EXPECT_TRUE(fs::exists(dir.file("b-out/bed-3d.png")));
    const std::string out = readFile(dir.file("stdout.txt"));
    EXPECT_NE(out.find("bulk voidage"), std::string::npos) << out;
    ASSERT_EQ(runCli("aggregate " + dir.file("a") + " " + dir.file("b-out") + " -o " + dir.file("mean"), dir, &err), 0) << err;
    EXPECT_TRUE(fs::exists(dir.file("mean/summary.json")));
    EXPECT_TRUE(fs::exists(dir.file("mean/report.html")));

    // Bad command lines and bad input.
    EXPECT_EQ(runCli("analyze " + dir.file("a/bed.vdb") + " --rings 0", dir), 2);
    EXPECT_EQ(runCli("analyze " + dir.file("a/bed.vdb") + " --height tall", dir, &err), 1);
    EXPECT_NE(err.find("--height"), std::string::npos) << err;
    writeBed(dir.file("bare.vdb"), false);
    EXPECT_EQ(runCli("analyze " + dir.file("bare.vdb"), dir, &err), 1);
    EXPECT_NE(err.find("--column-diameter"), std::string::npos) << err;
    EXPECT_EQ(runCli("analyze " + dir.file("bare.vdb") + " --column-diameter 16 --rings 16 --end-exclusion 0 --height 6 -q", dir, &err), 0)
        << err;
}

TEST(AnalyzeCli, AnalysisOverridesGoThroughTheBedFileTable)
{
    AnalysisTempDir dir;
    for (const char* d : {"opt", "ovr"}) {
        fs::create_directories(dir.file(d));
        writeBed(dir.file(std::string(d) + "/bed.vdb"), true);
    }
    std::string err;
    // analysis.key=value gives what the shorthand options give.
    ASSERT_EQ(runCli("analyze " + dir.file("opt/bed.vdb") + " --rings 8 --height 6 --end-exclusion 0.5 -q --no-report", dir, &err), 0)
        << err;
    ASSERT_EQ(runCli("analyze " + dir.file("ovr/bed.vdb") +
                         " analysis.rings=8 analysis.height=6 analysis.end_exclusion=0.5 -q --no-report",
                     dir, &err),
              0)
        << err;
    EXPECT_EQ(readFile(dir.file("opt/radial.csv")), readFile(dir.file("ovr/radial.csv")));
    EXPECT_EQ(readFile(dir.file("opt/axial.csv")), readFile(dir.file("ovr/axial.csv")));
    EXPECT_NE(readFile(dir.file("ovr/radial.csv")).find("\n"), std::string::npos);

    // Errors name the override, the key and the fix, and nothing is written.
    fs::remove(dir.file("ovr/radial.csv"));
    EXPECT_EQ(runCli("analyze " + dir.file("ovr/bed.vdb") + " analysis.ring=8", dir, &err), 1);
    EXPECT_NE(err.find("did you mean analysis.rings"), std::string::npos) << err;
    EXPECT_EQ(runCli("analyze " + dir.file("ovr/bed.vdb") + " packing.seed=3", dir, &err), 1);
    EXPECT_NE(err.find("packing.seed is not an [analysis] key"), std::string::npos) << err;
    EXPECT_EQ(runCli("analyze " + dir.file("ovr/bed.vdb") + " analysis.rings=0", dir, &err), 1);
    EXPECT_NE(err.find("[analysis] rings = 0"), std::string::npos) << err;
    EXPECT_EQ(runCli("analyze " + dir.file("ovr/bed.vdb") + " analysis.height=tall", dir, &err), 1);
    EXPECT_NE(err.find("\"auto\""), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir.file("ovr/radial.csv")));
    // An override in the place of the bed is named as such.
    EXPECT_EQ(runCli("analyze analysis.rings=8", dir, &err), 2);
    EXPECT_NE(err.find("is an override, not a bed"), std::string::npos) << err;
}

TEST(AnalyzeCli, PoseTableWithItsBedFile)
{
    // A rigid-body reference bed of data/ (135 HC1 cylinders) at 0.6 mm.
    AnalysisTempDir dir;
    const std::string data = std::string(VDBPACK_SOURCE_DIR) + "/data/";
    const std::string poses = data + "reference/blender/HC1_s1/poses.csv", bed = data + "beds/hc1.toml";
    std::string err;
    ASSERT_EQ(runCli("analyze --poses " + poses + " --bed " + bed + " --voxel-size 0.6 -o " + dir.file("out") +
                         " --write-bed --no-report",
                     dir, &err),
              0)
        << err;
    for (const char* f : {"radial.csv", "axial.csv", "summary.json", "bed.vdb", "pellets.csv"})
        EXPECT_TRUE(fs::exists(dir.file(std::string("out/") + f))) << f;
    const std::string out = readFile(dir.file("stdout.txt"));
    EXPECT_NE(out.find("pose table: 135 pellets voxelised at 0.6 mm"), std::string::npos) << out;
    EXPECT_NE(out.find("wall band voidage"), std::string::npos) << out;
    const std::string summary = readFile(dir.file("out/summary.json"));
    EXPECT_NE(summary.find("\"shared_voxels\""), std::string::npos);
    EXPECT_NE(summary.find("\"envelope_solid_share\": 0."), std::string::npos);
    // The voxelised bed analyses again as a .vdb (its pellets.csv next to it).
    ASSERT_EQ(runCli("analyze " + dir.file("out/bed.vdb") + " -o " + dir.file("again") + " --no-report -q", dir, &err), 0) << err;

    // Bad command lines: exit 2; bad tables: exit 1 naming file, line and column.
    EXPECT_EQ(runCli("analyze --poses " + poses, dir), 2);
    EXPECT_EQ(runCli("analyze", dir), 2);
    EXPECT_EQ(runCli("analyze --poses " + poses + " --bed " + bed + " --grid pellet_id", dir), 2);
    writeFileAtomic(dir.file("bad.csv"), "id,x_mm,y_mm,z_mm,qw,qx,qy,qz\n0,1,2,3,1,0,0,0\n1,1,2,three,1,0,0,0\n");
    EXPECT_EQ(runCli("analyze --poses " + dir.file("bad.csv") + " --bed " + bed + " -o " + dir.file("bad"), dir, &err), 1);
    EXPECT_NE(err.find(dir.file("bad.csv") + ":3: column z_mm (field 4) must be a finite number, found \"three\""), std::string::npos)
        << err;
    EXPECT_FALSE(fs::exists(dir.file("bad/summary.json")));
}
