/// @file tests/io/BedBuildTest.cpp
/// @brief The checks of src/io/BedBuild.cpp that need more than one key (pellets against their
/// holes, tubes, the container, the voxel size and the memory; the population's counts and
/// fractions), the shapes and containers the tables build, mesh files.
#include "io/BedFileTestUtil.h"
#include "io/BedOptions.h"
#include "io/MemoryLimit.h"

#include <vdbpack/packing/Packer.h>
#include <vdbpack/shape/MeshShape.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

using namespace vdbpack;
using namespace vdbpack::test;

namespace {

class BedBuildTest : public BedFileFixture {};

} // namespace

TEST_F(BedBuildTest, HoleWiderThanItsPelletIsRefused)
{
    const std::string msg = loadError("hole.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"ring\"\ndiameter = 12.7\nheight = 12.7\nhole_diameter = 14\ncount = 3\n");
    expectContains(msg, {"hole.toml:13: [pellets] 1 hole_diameter = 14: must be smaller than diameter (12.7 mm)"});
}

TEST_F(BedBuildTest, MultiholeHolesMustLieInsideAndApart)
{
    const std::string outside = loadError("outside.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"multihole\"\ndiameter = 12.7\nheight = 12.7\nhole_count = 4\n"
        "hole_diameter = 2\npitch_radius = 6\ncount = 3\n");
    expectContains(outside, {"outside.toml:15: [pellets] 1 pitch_radius = 6: the holes reach outside the pellet"});
    const std::string touching = loadError("touching.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"multihole\"\ndiameter = 12.7\nheight = 12.7\nhole_count = 4\n"
        "hole_diameter = 3\npitch_radius = 2\ncount = 3\n");
    expectContains(touching, {"touching.toml:15: [pellets] 1 pitch_radius = 2: neighbouring holes touch or overlap"});
}

TEST_F(BedBuildTest, TubeOutsideTheColumnIsRefused)
{
    const std::string msg = loadError("tubeout.toml", std::string(COLUMN) +
        "tubes = [\n  { x = 28, y = 0, diameter = 8 },\n]\n\n[[pellets]]\nshape = \"cylinder\"\n"
        "diameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"tubeout.toml:9: [container] tubes: tube 1 { x = 28, y = 0, diameter = 8 } reaches outside the column",
                         "32 mm from the axis", "inner radius is 30 mm"});
}

TEST_F(BedBuildTest, OverlappingTubesAreRefused)
{
    const std::string msg = loadError("overlap.toml", std::string(COLUMN) +
        "tubes = [\n  { x = 0, y = 0, diameter = 8 },\n  { x = 5, y = 0, diameter = 8 },\n"
        "  { x = 0, y = -8, diameter = 8 },\n]\n\n"
        "[[pellets]]\nshape = \"cylinder\"\ndiameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"overlap.toml:10: [container] tubes: tube 2 { x = 5, y = 0, diameter = 8 } overlaps or touches tube 1",
                         "overlap.toml:11: [container] tubes: tube 3 { x = 0, y = -8, diameter = 8 } overlaps or touches tube 1"});
}

TEST_F(BedBuildTest, BadTubeEntriesAreReported)
{
    const std::string msg = loadError("tubekeys.toml", std::string(COLUMN) +
        "tubes = [\n  { x = 0, y = 0, diametr = 8 },\n  3,\n]\n\n"
        "[[pellets]]\nshape = \"cylinder\"\ndiameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"tubekeys.toml:9: [container] tubes 1 diametr: unknown key (did you mean diameter?)",
                         "tubekeys.toml:9: [container] tubes 1 diameter: missing (required)",
                         "tubekeys.toml:10: [container] tubes = 3: tube 2: expected an inline table"});
}

TEST_F(BedBuildTest, ConstructorErrorsAreReportedAtTheirKey)
{
    // The lobes would reach across the core: LobedExtrudate throws GeometryError.
    const std::string msg = loadError("lobes.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"trilobe\"\nlobe_diameter = 3\nlength = 6\ncentre_radius = 0.1\ncount = 3\n");
    expectContains(msg, {"lobes.toml:13: [pellets] 1 centre_radius = 0.1: ", "too small",
                         "(centre_radius: radius of the circle through the lobe centres"});
}

TEST_F(BedBuildTest, PelletWiderThanTheFreeSpaceIsRefused)
{
    // A 50 mm central tube in a 60 mm column leaves a 5 mm annulus: 6 mm pellets cannot enter.
    const std::string msg = loadError("gap.toml", std::string(COLUMN) +
        "tubes = [ { x = 0, y = 0, diameter = 50 } ]\n\n[[pellets]]\nshape = \"cylinder\"\n"
        "diameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"gap.toml:10: [pellets] 1 shape = \"cylinder\": the pellet does not fit the container",
                         "smallest width 6 mm", "largest free gap of the container (5 mm across)"});
    const std::string wide = loadError("wide.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"sphere\"\ndiameter = 65\ncount = 3\n");
    expectContains(wide, {"wide.toml:9: [pellets] 1 shape = \"sphere\": the pellet does not fit", "(60 mm across)"});
}

TEST_F(BedBuildTest, TooCoarseVoxelSizeNamesThePelletAndTheLimit)
{
    std::string text = MINIMAL;
    text.replace(text.find("voxel_size = 0.5"), 16, "voxel_size = 1.0");
    const std::string msg = loadError("coarse.toml", text);
    expectContains(msg, {"coarse.toml:2: [grid] voxel_size = 1: too coarse for pellet kind 1 (\"cylinder\")",
                         "only 6 voxels across", "at least 8", "use voxel_size <= 0.75 mm"});
}

TEST_F(BedBuildTest, TooFineVoxelSizeIsRefusedForMemory)
{
    std::string text = MINIMAL;
    text.replace(text.find("voxel_size = 0.5"), 16, "voxel_size = 0.002");
    const std::string msg = loadError("fine.toml", text);
    expectContains(msg, {"fine.toml:2: [grid] voxel_size = 0.002: too fine: the grid would need about",
                         "GB of memory, more than 75% of the", "GB of " + vdbpack::memoryLimit().what});
}

// The control-group limits, on a made-up file system of each layout.
class MemoryLimitTest : public ::testing::Test
{
protected:
    void SetUp() override { mRoot = testing::TempDir() + "memlimit-" + std::to_string(::getpid()); }
    void TearDown() override { std::filesystem::remove_all(mRoot); }
    void write(const std::string& file, const std::string& text)
    {
        std::filesystem::create_directories(std::filesystem::path(mRoot + file).parent_path());
        std::ofstream(mRoot + file) << text;
    }
    std::string mRoot;
};

TEST_F(MemoryLimitTest, CgroupV2LimitOfTheGroupOrAGroupAboveIt)
{
    const std::string mounts = "30 22 0:26 / /sys/fs/cgroup rw,nosuid - cgroup2 cgroup2 rw,nsdelegate\n";
    const std::string self = "0::/system.slice/slurmstepd.scope/job_7/step_0\n";
    write("/sys/fs/cgroup/system.slice/slurmstepd.scope/job_7/step_0/memory.max", "max\n");
    write("/sys/fs/cgroup/system.slice/slurmstepd.scope/job_7/memory.max", "4294967296\n");
    write("/sys/fs/cgroup/system.slice/memory.max", "8589934592\n");
    vdbpack::MemoryLimit l = vdbpack::cgroupMemoryLimit(mounts, self, mRoot);
    EXPECT_EQ(l.bytes, 4294967296.0);
    EXPECT_EQ(l.what, "memory limit of its control group (/sys/fs/cgroup/system.slice/slurmstepd.scope/job_7/memory.max)");
    // The step's own limit, when tighter, is the one.
    write("/sys/fs/cgroup/system.slice/slurmstepd.scope/job_7/step_0/memory.max", "1073741824\n");
    EXPECT_EQ(vdbpack::cgroupMemoryLimit(mounts, self, mRoot).bytes, 1073741824.0);
    // No limit anywhere ("max"): none.
    for (const char* f : {"/job_7/step_0/memory.max", "/job_7/memory.max"})
        write(std::string("/sys/fs/cgroup/system.slice/slurmstepd.scope") + f, "max\n");
    write("/sys/fs/cgroup/system.slice/memory.max", "max\n");
    EXPECT_EQ(vdbpack::cgroupMemoryLimit(mounts, self, mRoot).bytes, 0.0);
}

TEST_F(MemoryLimitTest, CgroupV1MemoryHierarchyAndAContainersOwnRoot)
{
    // A hybrid layout (v1 controllers, v2 unified without a limit), as on this machine.
    const std::string mounts =
        "31 22 0:28 / /sys/fs/cgroup rw,relatime - tmpfs tmpfs rw,mode=755\n"
        "32 31 0:29 / /sys/fs/cgroup/cpu rw,relatime - cgroup cgroup rw,cpu\n"
        "35 31 0:32 / /sys/fs/cgroup/memory rw,relatime shared:9 - cgroup cgroup rw,memory\n"
        "40 31 0:37 / /sys/fs/cgroup/unified rw,relatime - cgroup2 cgroup2 rw\n";
    const std::string self = "8:pids:/\n4:memory:/batch/job_12\n1:cpu:/\n0::/\n";
    write("/sys/fs/cgroup/memory/batch/job_12/memory.limit_in_bytes", "2147483648\n");
    write("/sys/fs/cgroup/memory/batch/memory.limit_in_bytes", "9223372036854771712\n"); // v1's "unlimited"
    write("/sys/fs/cgroup/memory/memory.limit_in_bytes", "9223372036854771712\n");
    EXPECT_EQ(vdbpack::cgroupMemoryLimit(mounts, self, mRoot).bytes, 2147483648.0);
    // A container: its own group is the mount's root, so the path is the mount point.
    const std::string inContainer = "700 690 0:30 /docker/abc /sys/fs/cgroup ro,nosuid - cgroup2 cgroup2 rw\n";
    write("/sys/fs/cgroup/memory.max", "536870912\n");
    const vdbpack::MemoryLimit c = vdbpack::cgroupMemoryLimit(inContainer, "0::/docker/abc\n", mRoot);
    EXPECT_EQ(c.bytes, 536870912.0);
    EXPECT_EQ(c.what, "memory limit of its control group (/sys/fs/cgroup/memory.max)");
    // Nothing readable, or no cgroup file system: no limit, and no error.
    EXPECT_EQ(vdbpack::cgroupMemoryLimit("", "", mRoot).bytes, 0.0);
    EXPECT_EQ(vdbpack::cgroupMemoryLimit(mounts, "garbage\n4:memory:relative\n", mRoot).bytes, 0.0);
}

TEST(MemoryLimit, ThisProcessHasALimitAndSaysWhichItIs)
{
    const vdbpack::MemoryLimit l = vdbpack::memoryLimit();
    EXPECT_GT(l.bytes, 1e8);
    EXPECT_TRUE(l.what == "physical memory" || l.what.rfind("memory limit of its control group (", 0) == 0) << l.what;
}

TEST_F(BedBuildTest, MemoryEstimateGrowsWithTheBedNotWithAnEmptyColumnAbove)
{
    // The engine writes the container into its grid only up to a margin above the bed, so
    // the Table 1 HC4 bed in a column ten times taller needs about the same memory; the
    // same column filled ten times higher needs more.
    std::string text = readText(VDBPACK_SOURCE_DIR "/data/beds/hc4.toml");
    const size_t at = text.find("height = 100.0");
    ASSERT_NE(at, std::string::npos);
    Bed bed = loadBedFile(write("short.toml", text));
    Bed tall = loadBedFile(write("tall.toml", text.replace(at, 14, "height = 1000")));
    Bed deep = tall;
    for (Bed* b : {&bed, &tall, &deep}) applyOverrides(*b, {"grid.voxel_size=0.5"});
    applyOverrides(deep, {"feed.fill_height=600"});
    const double a = estimateMemoryBytes(bed), b = estimateMemoryBytes(tall), c = estimateMemoryBytes(deep);
    EXPECT_GT(a, 0.0);
    EXPECT_LT(b, 1.5 * a);
    EXPECT_GT(c, 4.0 * a);
}

TEST_F(BedBuildTest, WallThinnerThanOneVoxelIsRefused)
{
    const std::string msg = loadError("wall.toml", std::string(COLUMN) +
        "wall_thickness = 0.3\n\n[[pellets]]\nshape = \"cylinder\"\ndiameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"wall.toml:8: [container] wall_thickness = 0.3: thinner than one voxel"});
}

TEST_F(BedBuildTest, FractionsMustSumToOne)
{
    const std::string msg = loadError("fractions.toml", std::string(COLUMN) + R"(
[[pellets]]
shape = "cylinder"
diameter = 6
height = 6
fraction = 0.5

[[pellets]]
shape = "sphere"
diameter = 6
fraction = 0.4

[feed]
count = 20
)");
    expectContains(msg, {"fractions.toml:13: [pellets] fraction: the fractions of the 2 kinds sum to 0.9, they must sum to 1"});
}

TEST_F(BedBuildTest, CountsAndFractionsCannotBeMixed)
{
    const std::string msg = loadError("mixed.toml", std::string(COLUMN) + R"(
[[pellets]]
shape = "cylinder"
diameter = 6
height = 6
count = 5
fraction = 0.5

[[pellets]]
shape = "sphere"
diameter = 6
fraction = 0.5
)");
    expectContains(msg, {"mixed.toml:14: [pellets] 1 fraction = 0.5: give count or fraction, not both",
                         "mixed.toml:19: [pellets] 2 fraction = 0.5: kinds with counts and kinds with fractions cannot be mixed"});
}

TEST_F(BedBuildTest, FractionsNeedACountOrAFillHeight)
{
    const std::string msg = loadError("nostop.toml", std::string(COLUMN) + R"(
[[pellets]]
shape = "cylinder"
diameter = 6
height = 6
)");
    expectContains(msg, {"nostop.toml: [feed] count / fill_height: missing", "to say when feeding stops"});
}

TEST_F(BedBuildTest, FeedCountMustMatchTheKindCounts)
{
    const std::string msg = loadError("feedcount.toml", std::string(MINIMAL) + "\n[feed]\ncount = 12\n");
    expectContains(msg, {"feedcount.toml:16: [feed] count = 12: must equal the sum of the kinds' counts (10)"});
}

TEST_F(BedBuildTest, FillHeightMustBeInsideTheContainer)
{
    const std::string msg = loadError("fill.toml", std::string(MINIMAL) + "\n[feed]\nfill_height = 45\n");
    expectContains(msg, {"fill.toml:16: [feed] fill_height = 45: higher than the container (height 40 mm)"});
}

TEST_F(BedBuildTest, KindNamesMustDiffer)
{
    const std::string msg = loadError("names.toml", std::string(COLUMN) + R"(
[[pellets]]
shape = "sphere"
diameter = 6
count = 3

[[pellets]]
shape = "sphere"
diameter = 8
count = 3
)");
    expectContains(msg, {"names.toml:14: [pellets] 2 name = \"sphere\": kind 1 has this name too"});
}

TEST_F(BedBuildTest, MeshPelletResolvesARelativePath)
{
    write("meshes/cube.stl", cubeStl(1.0)); // 1 unit = 10 mm with unit_scale = 10
    const std::string path = write("mesh.toml", std::string(COLUMN) +
        "\n[[pellets]]\nname = \"cube\"\nshape = \"mesh\"\nfile = \"meshes/cube.stl\"\nunit_scale = 10\ncount = 4\n");
    const Bed bed = loadBedFile(path);
    ASSERT_EQ(bed.population.kinds.size(), 1u);
    const PelletKind& k = bed.population.kinds[0];
    EXPECT_EQ(k.shape->kind(), "mesh");
    EXPECT_NEAR(k.shape->volume(), 1000.0, 1e-6);
    EXPECT_EQ(fs::path(bed.pelletSpec(0).file), fs::path(mDir / "meshes/cube.stl").lexically_normal());
    // The effective bed names the mesh by its absolute path, so it loads from anywhere.
    const std::string copy = write("elsewhere/effective.toml", effectiveBedToml(bed));
    expectSameBed(bed, loadBedFile(copy));
}

TEST_F(BedBuildTest, MeshVesselResolvesARelativePath)
{
    write("vessels/box.stl", cubeStl(60.0));
    const std::string path = write("vessel.toml", R"([grid]
voxel_size = 0.5

[container]
type = "mesh"
file = "vessels/box.stl"
wall_thickness = 1.0

[[pellets]]
shape = "cylinder"
diameter = 6
height = 6
count = 3
)");
    const Bed bed = loadBedFile(path);
    EXPECT_EQ(bed.container->kind(), "mesh");
    EXPECT_NEAR(bed.container->height(), 60.0, 1e-9);
    EXPECT_EQ(fs::path(bed.containerSpec.file), fs::path(mDir / "vessels/box.stl").lexically_normal());
    EXPECT_DOUBLE_EQ(bed.containerSpec.number("unit_scale"), 1.0);
    const std::string copy = write("elsewhere/vessel-effective.toml", effectiveBedToml(bed));
    expectSameBed(bed, loadBedFile(copy));
}

TEST_F(BedBuildTest, MissingMeshFileIsReported)
{
    const std::string msg = loadError("nomesh.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"absent.stl\"\ncount = 4\n");
    expectContains(msg, {"nomesh.toml:11: [pellets] 1 file = \"", "absent.stl\": mesh file not found"});
}

TEST_F(BedBuildTest, OpenOrEmptyMeshIsReportedWithItsKey)
{
    // MeshShape and MeshVessel throw MeshError; the bed file rewraps it at the file key.
    write("open.stl", cubeStl(10.0, true));
    write("empty.stl", "");
    const std::string open = loadError("openmesh.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"open.stl\"\ncount = 4\n");
    expectContains(open, {"openmesh.toml:11: [pellets] 1 file = \"", "open.stl\": ", "not closed",
                          "(file: closed triangle mesh of the pellet"});
    const std::string empty = loadError("emptymesh.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"empty.stl\"\ncount = 4\n");
    expectContains(empty, {"emptymesh.toml:11: [pellets] 1 file = \"", "empty.stl\": "});
    const std::string vessel = loadError("openvessel.toml",
        "[grid]\nvoxel_size = 0.5\n\n[container]\ntype = \"mesh\"\nfile = \"open.stl\"\n\n"
        "[[pellets]]\nshape = \"sphere\"\ndiameter = 4\ncount = 4\n");
    expectContains(vessel, {"openvessel.toml:6: [container] file = \"", "open.stl\": ", "not closed"});
    // close_holes: a hole larger than it is refused at that key with the hole's size; one
    // within it is closed (the open cube lacks its top face, 10 mm across its diagonal).
    const std::string small = loadError("smallclose.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"open.stl\"\nclose_holes = 5\ncount = 4\n");
    expectContains(small, {"smallclose.toml:12: [pellets] 1 close_holes = 5: ", "14.1421 mm across", "larger than close_holes = 5 mm"});
    const Bed closed = loadBedFile(write("close.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"open.stl\"\nclose_holes = 15\ncount = 4\n"));
    EXPECT_NEAR(closed.population.kinds[0].shape->volume(), 1000.0, 1e-6);
}

TEST_F(BedBuildTest, MeshInTheWrongUnitSaysWhichUnitToSet)
{
    // A 12 mm cube written in metres (0.012 "mm"): the resolution error says why.
    write("metres.stl", cubeStl(0.012));
    const std::string msg = loadError("metres.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"metres.stl\"\ncount = 4\n");
    expectContains(msg, {"too coarse for pellet kind 1", "the mesh is only 0.012 mm across: if its file is in metres, "
                                                         "set unit = \"m\""});
    // With the unit scale the same file loads, and a pellet of sensible size has no hint.
    const Bed bed = loadBedFile(write("mm.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"metres.stl\"\nunit_scale = 1000\ncount = 4\n"));
    const auto* mesh = dynamic_cast<const MeshShape*>(bed.population.kinds[0].shape.get());
    ASSERT_NE(mesh, nullptr);
    EXPECT_NEAR(mesh->volume(), 1728.0, 1e-3);
    EXPECT_EQ(mesh->unitHint(), "");
    // Micrometres: a 12 mm cube written as 12000.
    const MeshShape big(write("microns.stl", cubeStl(12000.0)));
    EXPECT_NE(big.unitHint().find("if its file is in micrometres, set unit = \"um\""), std::string::npos) << big.unitHint();
}

TEST_F(BedBuildTest, MeshUnitByNameIsItsUnitScale)
{
    // The 12 mm cube of 0.012 m, 1.2 cm, 12000 um and 12 / 25.4 in: the same pellet.
    write("m.stl", cubeStl(0.012));
    write("cm.stl", cubeStl(1.2));
    write("um.stl", cubeStl(12000.0));
    write("in.stl", cubeStl(12.0 / 25.4));
    for (const char* unit : {"m", "cm", "um", "in"}) {
        const Bed bed = loadBedFile(write(std::string("unit-") + unit + ".toml", std::string(COLUMN) +
            "\n[[pellets]]\nshape = \"mesh\"\nfile = \"" + unit + ".stl\"\nunit = \"" + unit + "\"\ncount = 4\n"));
        const auto* mesh = dynamic_cast<const MeshShape*>(bed.population.kinds[0].shape.get());
        ASSERT_NE(mesh, nullptr) << unit;
        EXPECT_NEAR(mesh->volume(), 1728.0, 1e-6 * 1728.0) << unit;
        EXPECT_EQ(mesh->unitHint(), "") << unit;
        EXPECT_TRUE(meshUnitWarnings(bed).empty()) << unit;
        // The effective bed holds the factor the unit gave, and loads to the same bed.
        const std::string effective = effectiveBedToml(bed);
        EXPECT_EQ(effective.find("unit = "), std::string::npos) << effective;
        expectSameBed(bed, loadBedFile(write(std::string("unit-") + unit + "-effective.toml", effective)));
    }
    EXPECT_DOUBLE_EQ(meshUnitScale("in"), 25.4);
    EXPECT_THROW(meshUnitScale("ft"), Error);
    // Both keys, or an unknown unit: refused at the key, with its line.
    const std::string both = loadError("both.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"m.stl\"\nunit = \"m\"\nunit_scale = 1000\ncount = 4\n");
    expectContains(both, {"both.toml:12: [pellets] 1 unit = \"m\": give unit or unit_scale, not both "
                          "(unit_scale = 1000 at line 13)"});
    const std::string typo = loadError("typo.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"m.stl\"\nunit = \"mmm\"\ncount = 4\n");
    expectContains(typo, {"typo.toml:12: [pellets] 1 unit = \"mmm\": expected one of \"mm\", \"cm\", \"m\", \"in\" or "
                          "\"um\" (did you mean \"mm\"?)"});
    // A pellet that loads although its size suggests another unit: pack warns.
    write("small.stl", cubeStl(0.8));
    const Bed small = loadBedFile(write("small.toml",
        "[grid]\nvoxel_size = 0.05\n\n[container]\ntype = \"column\"\ninner_diameter = 5\nheight = 5\n\n"
        "[[pellets]]\nname = \"grain\"\nshape = \"mesh\"\nfile = \"small.stl\"\ncount = 4\n"));
    const std::vector<std::string> warnings = meshUnitWarnings(small);
    ASSERT_EQ(warnings.size(), 1u);
    expectContains(warnings[0], {"small.toml", "[[pellets]] 1 (\"grain\")", "small.stl",
                                 "the mesh is only 0.8 mm across: if its file is in metres, set unit = \"m\""});
}

TEST_F(BedBuildTest, OtherShapesAndABoxLoad)
{
    const Bed bed = loadBedFile(write("box.toml", R"([grid]
voxel_size = 0.25

[container]
type = "box"
size_x = 40
size_y = 30
height = 40

[[pellets]]
name = "tri"
shape = "trilobe"
lobe_diameter = 2
length = 6
fraction = 0.5

[[pellets]]
name = "quad"
shape = "quadrilobe"
lobe_diameter = 2
length = 6
centre_radius = 1.5
fraction = 0.25

[[pellets]]
name = "ball"
shape = "sphere"
diameter = 3
fraction = 0.25

[feed]
fill_height = 20

[analysis]
rings = 10
)"));
    EXPECT_EQ(bed.container->kind(), "box");
    ASSERT_EQ(bed.population.kinds.size(), 3u);
    EXPECT_EQ(bed.population.kinds[0].shape->kind(), "trilobe");
    EXPECT_EQ(bed.population.kinds[1].shape->kind(), "quadrilobe");
    EXPECT_EQ(bed.population.kinds[2].shape->kind(), "sphere");
    EXPECT_DOUBLE_EQ(bed.pelletSpec(1).number("centre_radius"), 1.5);
    EXPECT_EQ(bed.population.totalCount, 0);
    EXPECT_DOUBLE_EQ(bed.population.fillHeight, 20);
    const std::string copy = write("box-effective.toml", effectiveBedToml(bed));
    expectSameBed(bed, loadBedFile(copy));
}

TEST_F(BedBuildTest, EveryRowOfTheGeometryTablesBuildsItsOwnKind)
{
    // Values that suit every key of every type: a 6 mm pellet (three 1 mm holes on a
    // 1.8 mm pitch circle, 2 mm lobes) and a 20 mm vessel; meshes from data/meshes.
    const std::map<std::string, double> numbers = {
        {"diameter", 6}, {"height", 5}, {"hole_diameter", 1}, {"hole_count", 3}, {"pitch_radius", 1.8},
        {"lobe_diameter", 2}, {"length", 5}, {"centre_radius", 0}, {"unit_scale", 1}, {"close_holes", 0}, {"inner_diameter", 20},
        {"size_x", 20}, {"size_y", 10}, {"wall_thickness", 1}, {"base_thickness", 1}};
    const std::string mesh = VDBPACK_SOURCE_DIR "/data/meshes/cylinder-5x5.stl";
    auto specOf = [&](const detail::GeometryType& t) {
        GeometrySpec spec;
        spec.type = t.name;
        for (const detail::GeometryKey& k : t.keys) {
            if (numbers.count(k.key)) spec.numbers[k.key] = numbers.at(k.key);
            else if (std::string(k.key) == "file") spec.file = mesh;
            else if (k.type == detail::ValueType::Choice) spec.texts[k.key] = k.defaultChoice;
            else EXPECT_EQ(std::string(k.key), "tubes") << t.name << ": no test value for key " << k.key;
        }
        return spec;
    };
    for (const detail::GeometryType& t : detail::shapeTypes()) {
        ASSERT_TRUE(t.makeShape) << t.name;
        EXPECT_FALSE(t.makeContainer) << t.name;
        const ShapePtr shape = t.makeShape(specOf(t), 0);
        ASSERT_TRUE(shape) << t.name;
        EXPECT_EQ(shape->kind(), t.name);
        EXPECT_GT(shape->volume(), 0) << t.name;
    }
    for (const detail::GeometryType& t : detail::containerTypes()) {
        ASSERT_TRUE(t.makeContainer) << t.name;
        EXPECT_FALSE(t.makeShape) << t.name;
        const ContainerPtr container = t.makeContainer(specOf(t), 0);
        ASSERT_TRUE(container) << t.name;
        EXPECT_EQ(container->kind(), t.name);
    }
    // The constructors read the spec's numbers: a ring of the table is the ring of its keys.
    const detail::GeometryType* ring = detail::findType(detail::shapeTypes(), "ring");
    ASSERT_NE(ring, nullptr);
    GeometrySpec spec = specOf(*ring);
    const double d = 6, h = 5, di = 1;
    EXPECT_NEAR(ring->makeShape(spec, 0)->volume(), 3.14159265358979 / 4 * (d * d - di * di) * h, 1e-9);
}
