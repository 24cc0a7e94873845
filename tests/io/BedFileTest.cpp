/// @file io/BedFileTest.cpp
/// @brief Bed files: the shipped beds load, defaults, every kind of invalid input is
/// reported with file, line, key and expectation, overrides, and the effective bed.
#include <gtest/gtest.h>

#include <vdbpack/Error.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/shape/AnalyticShapes.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using namespace vdbpack;

namespace {

// A small valid bed: 10 solid cylinders 6 x 6 mm in a 60 mm column at 0.5 mm (the
// default 50 rings are then 0.6 mm wide, at least one voxel).
const char* MINIMAL = R"([grid]
voxel_size = 0.5

[container]
type = "column"
inner_diameter = 60
height = 40

[[pellets]]
shape = "cylinder"
diameter = 6
height = 6
count = 10
)";

// Header lines 1-7 of a bed (grid + column), for tests that vary the pellets.
const char* COLUMN = R"([grid]
voxel_size = 0.5

[container]
type = "column"
inner_diameter = 60
height = 40
)";

std::string readText(const fs::path& p)
{
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// An ascii STL of an axis-aligned cube [0, size]^3, outward normals; without the top
// face when @a open.
std::string cubeStl(double size, bool open = false)
{
    const int faces[6][4][3] = {
        {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
        {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
        {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
    };
    const int normals[6][3] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0}};
    std::ostringstream os;
    os << "solid cube\n";
    for (int f = 0; f < 6; ++f) {
        if (open && f == 1) continue;
        for (int t = 0; t < 2; ++t) {
            const int idx[3] = {0, t == 0 ? 1 : 2, t == 0 ? 2 : 3};
            os << "  facet normal " << normals[f][0] << " " << normals[f][1] << " " << normals[f][2] << "\n"
               << "    outer loop\n";
            for (int v : idx) {
                os << "      vertex " << faces[f][v][0] * size << " " << faces[f][v][1] * size << " "
                   << faces[f][v][2] * size << "\n";
            }
            os << "    endloop\n  endfacet\n";
        }
    }
    os << "endsolid cube\n";
    return os.str();
}

class BedFileTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        static std::atomic<int> counter{0};
        const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
        mDir = fs::temp_directory_path() /
               ("vdbpack-bedfile-" + std::to_string(stamp) + "-" + std::to_string(counter++));
        fs::create_directories(mDir);
    }
    void TearDown() override
    {
        std::error_code ec;
        fs::remove_all(mDir, ec);
    }

    /// Write @a text to mDir/name; @return its path
    std::string write(const std::string& name, const std::string& text)
    {
        const fs::path p = mDir / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p.string();
    }

    /// Load @a text as mDir/name and @return the BedFileError message ("" and a
    /// failure when it loads)
    std::string loadError(const std::string& name, const std::string& text)
    {
        const std::string path = write(name, text);
        try {
            loadBedFile(path);
        } catch (const BedFileError& e) {
            return e.what();
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not a BedFileError: " << e.what();
            return e.what();
        }
        ADD_FAILURE() << name << " loaded, an error was expected";
        return "";
    }

    /// @return the message of applyOverrides() on @a bed ("" and a failure when accepted)
    static std::string overrideError(Bed bed, const std::vector<std::string>& overrides)
    {
        try {
            applyOverrides(bed, overrides);
        } catch (const BedFileError& e) {
            return e.what();
        }
        ADD_FAILURE() << "overrides accepted, an error was expected";
        return "";
    }

    fs::path mDir;
};

void expectContains(const std::string& message, const std::vector<std::string>& parts)
{
    for (const std::string& p : parts) {
        EXPECT_NE(message.find(p), std::string::npos) << "expected \"" << p << "\" in:\n" << message;
    }
}

std::string withoutComments(const std::string& text)
{
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
        if (line.rfind("#", 0) != 0) out += line + "\n";
    }
    return out;
}

size_t lineCount(const std::string& s)
{
    return s.empty() ? 0 : size_t(std::count(s.begin(), s.end(), '\n')) + 1;
}

std::vector<fs::path> shippedBeds()
{
    std::vector<fs::path> beds;
    for (const auto& entry : fs::directory_iterator(VDBPACK_SOURCE_DIR "/data/beds")) {
        if (entry.path().extension() == ".toml") beds.push_back(entry.path());
    }
    std::sort(beds.begin(), beds.end());
    return beds;
}

// Same parameters and the same shapes and container.
void expectSameBed(const Bed& a, const Bed& b)
{
    EXPECT_EQ(effectiveParameters(a), effectiveParameters(b));
    ASSERT_TRUE(a.container && b.container);
    EXPECT_EQ(a.container->describe(), b.container->describe());
    ASSERT_EQ(a.population.kinds.size(), b.population.kinds.size());
    for (size_t i = 0; i < a.population.kinds.size(); ++i) {
        const PelletKind &ka = a.population.kinds[i], &kb = b.population.kinds[i];
        EXPECT_EQ(ka.name, kb.name);
        EXPECT_EQ(ka.count, kb.count);
        EXPECT_EQ(ka.fraction, kb.fraction);
        EXPECT_EQ(ka.shape->kind(), kb.shape->kind());
        EXPECT_EQ(ka.shape->describe(), kb.shape->describe());
        EXPECT_NEAR(ka.shape->volume(), kb.shape->volume(), 1e-9 * ka.shape->volume());
    }
    EXPECT_EQ(a.population.totalCount, b.population.totalCount);
    EXPECT_EQ(a.population.fillHeight, b.population.fillHeight);
}

} // namespace

TEST_F(BedFileTest, EveryShippedBedLoads)
{
    const std::vector<fs::path> beds = shippedBeds();
    EXPECT_GE(beds.size(), 13u);
    for (const fs::path& p : beds) {
        SCOPED_TRACE(p.string());
        const std::string text = readText(p);
        EXPECT_EQ(text.rfind("# ", 0), 0u) << "starts with a comment";
        EXPECT_NE(text.substr(0, 1000).find("Caulkin et al. (2009)"), std::string::npos) << "names its source";
        Bed bed;
        ASSERT_NO_THROW(bed = loadBedFile(p.string()));
        EXPECT_EQ(bed.sourcePath, p.string());
        EXPECT_EQ(bed.sourceText, text);
        EXPECT_FALSE(bed.population.kinds.empty());
        EXPECT_TRUE(bed.population.totalCount > 0 || bed.population.fillHeight > 0);
        EXPECT_GT(bed.pelletDiameter(), 0);
    }
}

TEST_F(BedFileTest, ConventionalBedsFollowTable1)
{
    const std::map<std::string, std::pair<double, std::string>> expected = {
        {"hc1", {56, "cylinder"}}, {"hc2", {52, "ring"}}, {"hc3", {57, "ring"}},
        {"hc4", {60, "ring"}},     {"hc5", {55, "multihole"}}};
    for (const auto& [name, fillAndShape] : expected) {
        SCOPED_TRACE(name);
        const Bed bed = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/" + name + ".toml");
        EXPECT_DOUBLE_EQ(bed.voxelSize, 0.2);
        EXPECT_DOUBLE_EQ(bed.population.fillHeight, fillAndShape.first);
        EXPECT_EQ(bed.population.totalCount, 0);
        ASSERT_EQ(bed.population.kinds.size(), 1u);
        EXPECT_EQ(bed.population.kinds[0].shape->kind(), fillAndShape.second);
        EXPECT_DOUBLE_EQ(bed.population.kinds[0].fraction, 1.0);
        EXPECT_EQ(bed.containerSpec.type, "column");
        EXPECT_DOUBLE_EQ(bed.containerSpec.number("inner_diameter"), 103);
        EXPECT_DOUBLE_EQ(bed.containerSpec.number("height"), 100);
        EXPECT_DOUBLE_EQ(bed.containerSpec.number("wall_thickness"), 0.6);
        EXPECT_DOUBLE_EQ(bed.containerSpec.number("base_thickness"), 0.6);
        EXPECT_EQ(bed.packing.mode, PackMode::Cgp);
        EXPECT_DOUBLE_EQ(bed.packing.reboundProbability, 0.4);
        EXPECT_DOUBLE_EQ(bed.packing.feedRate, 3.0);
        EXPECT_DOUBLE_EQ(bed.packing.orificeRatio, 1.0);
    }
    const Bed hc5 = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/hc5.toml");
    const auto* mh = dynamic_cast<const Cylinder*>(hc5.population.kinds[0].shape.get());
    ASSERT_NE(mh, nullptr);
    ASSERT_EQ(mh->holes().size(), 4u);
    EXPECT_NEAR(std::hypot(mh->holes()[0].x, mh->holes()[0].y), 3.2, 1e-12);
    EXPECT_DOUBLE_EQ(mh->holes()[0].diameter, 2.0);
}

TEST_F(BedFileTest, ReferenceRunMatchesTheAppendix)
{
    const Bed bed = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/hc4-reference.toml");
    const double h = bed.voxelSize;
    EXPECT_DOUBLE_EQ(h, 0.2);
    EXPECT_EQ(bed.population.totalCount, 135);
    EXPECT_EQ(bed.population.kinds[0].count, 135);
    EXPECT_NEAR(bed.containerSpec.number("inner_diameter") / h, 515, 1e-9);
    const double outer = bed.containerSpec.number("inner_diameter") + 2 * bed.containerSpec.number("wall_thickness");
    EXPECT_NEAR(outer / h, 521, 1e-9);
    EXPECT_NEAR(bed.container->height() / h, 600, 1e-9);
    EXPECT_NEAR(bed.pelletSpec(0).number("hole_diameter") / h, 30, 1e-9);
    EXPECT_NEAR(bed.pelletSpec(0).number("diameter") / h, 63.5, 1e-9); // 12.7 mm
}

TEST_F(BedFileTest, ShellSideBedsHaveTheirTubes)
{
    const Bed ca3 = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/ca3.toml");
    ASSERT_EQ(ca3.container->tubes().size(), 1u);
    EXPECT_DOUBLE_EQ(ca3.container->tubes()[0].diameter, 32);
    EXPECT_DOUBLE_EQ(ca3.population.fillHeight, 61);
    const Bed ta1 = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/ta1.toml");
    ASSERT_EQ(ta1.container->tubes().size(), 3u);
    for (const Tube& t : ta1.container->tubes()) EXPECT_NEAR(std::hypot(t.x, t.y), 16 / std::sqrt(3.0), 1e-4);
    EXPECT_DOUBLE_EQ(ta1.containerSpec.number("inner_diameter"), 80);
    const Bed oa2 = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/oa2.toml");
    ASSERT_EQ(oa2.container->tubes().size(), 1u);
    EXPECT_NEAR(std::hypot(oa2.container->tubes()[0].x, oa2.container->tubes()[0].y), 9.24, 0.01);
    const Bed ca4 = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/ca4.toml");
    EXPECT_DOUBLE_EQ(ca4.pelletSpec(0).number("height"), 3.6);
}

TEST_F(BedFileTest, DefaultsAreApplied)
{
    const Bed bed = loadBedFile(write("minimal.toml", MINIMAL));
    const PackParams p;
    EXPECT_EQ(bed.packing.mode, p.mode);
    EXPECT_EQ(bed.packing.reboundProbability, p.reboundProbability);
    EXPECT_EQ(bed.packing.feedRate, p.feedRate);
    EXPECT_EQ(bed.packing.orificeRatio, p.orificeRatio);
    EXPECT_EQ(bed.packing.dropHeight, p.dropHeight);
    EXPECT_EQ(bed.packing.seed, p.seed);
    EXPECT_EQ(bed.packing.settleSteps, p.settleSteps);
    EXPECT_EQ(bed.packing.settleDistance, p.settleDistance);
    EXPECT_EQ(bed.packing.lockDepth, p.lockDepth);
    EXPECT_EQ(bed.packing.maxSteps, p.maxSteps);
    EXPECT_EQ(bed.packing.rotationCap, p.rotationCap);
    EXPECT_EQ(bed.packing.rotationRetries, p.rotationRetries);
    EXPECT_EQ(bed.packing.stepLength, p.stepLength);
    EXPECT_EQ(bed.packing.walk.rotationProbability, p.walk.rotationProbability);
    EXPECT_EQ(bed.packing.cgp.tapProbability, p.cgp.tapProbability);
    EXPECT_EQ(bed.packing.cgp.tapAmplitude, p.cgp.tapAmplitude);
    EXPECT_EQ(bed.packing.cgp.tapRotationProbability, p.cgp.tapRotationProbability);
    EXPECT_EQ(bed.packing.cgp.tipping, p.cgp.tipping);
    EXPECT_EQ(bed.packing.cgp.tipMargin, p.cgp.tipMargin);
    EXPECT_EQ(bed.packing.cgp.pivots, p.cgp.pivots);
    EXPECT_EQ(bed.packing.cgp.slideProbability, p.cgp.slideProbability);
    EXPECT_EQ(bed.packing.cgp.slideReach, p.cgp.slideReach);
    EXPECT_EQ(bed.packing.feedBlockLimit, p.feedBlockLimit);
    const AnalysisParams a;
    EXPECT_EQ(bed.analysis.rings, a.rings);
    EXPECT_EQ(bed.analysis.sliceVoxels, a.sliceVoxels);
    EXPECT_EQ(bed.analysis.height, a.height);
    EXPECT_EQ(bed.analysis.endExclusion, a.endExclusion);
    EXPECT_DOUBLE_EQ(bed.containerSpec.number("wall_thickness"), 0.6);
    EXPECT_DOUBLE_EQ(bed.containerSpec.number("base_thickness"), 0.6);
    EXPECT_TRUE(bed.containerSpec.tubes.empty());
    ASSERT_EQ(bed.population.kinds.size(), 1u);
    EXPECT_EQ(bed.population.kinds[0].name, "cylinder");
    EXPECT_EQ(bed.population.kinds[0].count, 10);
    EXPECT_DOUBLE_EQ(bed.population.kinds[0].fraction, 1.0);
    EXPECT_EQ(bed.population.totalCount, 10);
    EXPECT_EQ(bed.population.fillHeight, 0);
}

TEST_F(BedFileTest, SyntaxErrorNamesTheLine)
{
    const std::string msg = loadError("syntax.toml", "[grid]\nvoxel_size = 0.5\n\n[container\ntype = \"column\"\n");
    expectContains(msg, {"syntax.toml:4:", "TOML syntax error"});
}

TEST_F(BedFileTest, UnknownKeySuggestsTheClosestKey)
{
    const std::string msg = loadError("typo.toml", std::string(MINIMAL) + "\n[packing]\nrebound_probabilty = 0.3\n");
    expectContains(msg, {"typo.toml:16: [packing] rebound_probabilty: unknown key (did you mean rebound_probability?)"});
}

TEST_F(BedFileTest, MisplacedKeyAndUnknownSectionAreReported)
{
    const std::string msg = loadError("misplaced.toml",
        std::string(MINIMAL) + "\n[analysis]\nseed = 3\n\n[pakcing]\nmode = \"walk\"\n");
    expectContains(msg, {"misplaced.toml:16: [analysis] seed: unknown key (it belongs in [packing])",
                         "misplaced.toml:18: [pakcing]: unknown section (did you mean [packing]?)"});
}

TEST_F(BedFileTest, UnknownShapeKeySaysWhichShapesHaveIt)
{
    const std::string msg = loadError("shapekey.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"cylinder\"\ndiameter = 6\nheight = 6\nhole_diameter = 2\ncount = 3\n");
    expectContains(msg, {"shapekey.toml:13: [pellets] 1 hole_diameter: unknown key for shape \"cylinder\"",
                         "ring, multihole"});
}

TEST_F(BedFileTest, MissingRequiredKeysAreReported)
{
    const std::string msg = loadError("missing.toml", R"([grid]

[container]
type = "column"
height = 40

[[pellets]]
diameter = 6
count = 3

[[pellets]]
shape = "ring"
diameter = 6
height = 6
count = 3
)");
    expectContains(msg, {"missing.toml:1: [grid] voxel_size: missing (required)",
                         "missing.toml:3: [container] inner_diameter: missing (required for container type \"column\")",
                         "missing.toml:7: [pellets] 1 shape: missing (required)",
                         "missing.toml:11: [pellets] 2 hole_diameter: missing (required for shape \"ring\")"});
    expectContains(loadError("nocontainer.toml", "[grid]\nvoxel_size = 0.5\n"),
                   {"nocontainer.toml: [container] type: missing", "nocontainer.toml: [[pellets]] shape: missing"});
}

TEST_F(BedFileTest, WrongTypesAreReported)
{
    const std::string msg = loadError("types.toml", std::string(COLUMN) + R"(
[[pellets]]
shape = "cylinder"
diameter = "6"
height = 6
count = 2.5

[packing]
mode = "cgpp"
seed = "one"
)");
    expectContains(msg, {"types.toml:11: [pellets] 1 diameter = \"6\": expected a number (mm) (diameter: outer diameter d)",
                         "types.toml:13: [pellets] 1 count = 2.5: expected an integer",
                         "types.toml:16: [packing] mode = \"cgpp\": expected one of \"walk\" or \"cgp\" (did you mean \"cgp\"?)",
                         "types.toml:17: [packing] seed = \"one\": expected an integer"});
}

TEST_F(BedFileTest, NonPositiveSizesAreRefused)
{
    const std::string msg = loadError("sizes.toml", R"([grid]
voxel_size = 0

[container]
type = "column"
inner_diameter = -40
height = 40

[[pellets]]
shape = "cylinder"
diameter = 0
height = 6
count = 3
)");
    expectContains(msg, {"sizes.toml:2: [grid] voxel_size = 0: expected a number > 0",
                         "sizes.toml:6: [container] inner_diameter = -40: expected a number > 0 (inner_diameter: ",
                         "sizes.toml:11: [pellets] 1 diameter = 0: expected a number > 0"});
}

TEST_F(BedFileTest, HoleWiderThanItsPelletIsRefused)
{
    const std::string msg = loadError("hole.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"ring\"\ndiameter = 12.7\nheight = 12.7\nhole_diameter = 14\ncount = 3\n");
    expectContains(msg, {"hole.toml:13: [pellets] 1 hole_diameter = 14: must be smaller than diameter (12.7 mm)"});
}

TEST_F(BedFileTest, MultiholeHolesMustLieInsideAndApart)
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

TEST_F(BedFileTest, TubeOutsideTheColumnIsRefused)
{
    const std::string msg = loadError("tubeout.toml", std::string(COLUMN) +
        "tubes = [\n  { x = 28, y = 0, diameter = 8 },\n]\n\n[[pellets]]\nshape = \"cylinder\"\n"
        "diameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"tubeout.toml:9: [container] tubes: tube 1 { x = 28, y = 0, diameter = 8 } reaches outside the column",
                         "32 mm from the axis", "inner radius is 30 mm"});
}

TEST_F(BedFileTest, OverlappingTubesAreRefused)
{
    const std::string msg = loadError("overlap.toml", std::string(COLUMN) +
        "tubes = [\n  { x = 0, y = 0, diameter = 8 },\n  { x = 5, y = 0, diameter = 8 },\n"
        "  { x = 0, y = -8, diameter = 8 },\n]\n\n"
        "[[pellets]]\nshape = \"cylinder\"\ndiameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"overlap.toml:10: [container] tubes: tube 2 { x = 5, y = 0, diameter = 8 } overlaps or touches tube 1",
                         "overlap.toml:11: [container] tubes: tube 3 { x = 0, y = -8, diameter = 8 } overlaps or touches tube 1"});
}

TEST_F(BedFileTest, BadTubeEntriesAreReported)
{
    const std::string msg = loadError("tubekeys.toml", std::string(COLUMN) +
        "tubes = [\n  { x = 0, y = 0, diametr = 8 },\n  3,\n]\n\n"
        "[[pellets]]\nshape = \"cylinder\"\ndiameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"tubekeys.toml:9: [container] tubes 1 diametr: unknown key (did you mean diameter?)",
                         "tubekeys.toml:9: [container] tubes 1 diameter: missing (required)",
                         "tubekeys.toml:10: [container] tubes = 3: tube 2: expected an inline table"});
}

TEST_F(BedFileTest, ConstructorErrorsAreReportedAtTheirKey)
{
    // The lobes would reach across the core: LobedExtrudate throws GeometryError.
    const std::string msg = loadError("lobes.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"trilobe\"\nlobe_diameter = 3\nlength = 6\ncentre_radius = 0.1\ncount = 3\n");
    expectContains(msg, {"lobes.toml:13: [pellets] 1 centre_radius = 0.1: ", "too small",
                         "(centre_radius: radius of the circle through the lobe centres"});
}

TEST_F(BedFileTest, PelletWiderThanTheFreeSpaceIsRefused)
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

TEST_F(BedFileTest, TooCoarseVoxelSizeNamesThePelletAndTheLimit)
{
    std::string text = MINIMAL;
    text.replace(text.find("voxel_size = 0.5"), 16, "voxel_size = 1.0");
    const std::string msg = loadError("coarse.toml", text);
    expectContains(msg, {"coarse.toml:2: [grid] voxel_size = 1: too coarse for pellet kind 1 (\"cylinder\")",
                         "only 6 voxels across", "at least 8", "use voxel_size <= 0.75 mm"});
}

TEST_F(BedFileTest, TooFineVoxelSizeIsRefusedForMemory)
{
    std::string text = MINIMAL;
    text.replace(text.find("voxel_size = 0.5"), 16, "voxel_size = 0.002");
    const std::string msg = loadError("fine.toml", text);
    expectContains(msg, {"fine.toml:2: [grid] voxel_size = 0.002: too fine: the grid would need about",
                         "GB of memory, more than 75% of the", "GB of physical memory"});
}

TEST_F(BedFileTest, MemoryEstimateGrowsWithTheBedNotWithAnEmptyColumnAbove)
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

TEST_F(BedFileTest, WallThinnerThanOneVoxelIsRefused)
{
    const std::string msg = loadError("wall.toml", std::string(COLUMN) +
        "wall_thickness = 0.3\n\n[[pellets]]\nshape = \"cylinder\"\ndiameter = 6\nheight = 6\ncount = 3\n");
    expectContains(msg, {"wall.toml:8: [container] wall_thickness = 0.3: thinner than one voxel"});
}

TEST_F(BedFileTest, ReboundProbabilityMustBeAProbability)
{
    const std::string msg = loadError("rebound.toml", std::string(MINIMAL) + "\n[packing]\nrebound_probability = 1.5\n");
    expectContains(msg, {"rebound.toml:16: [packing] rebound_probability = 1.5: expected a number in [0, 1] "
                         "(rebound_probability: rebounding probability p_r"});
}

TEST_F(BedFileTest, FeedRateMustBePositive)
{
    const std::string msg = loadError("rate.toml", std::string(MINIMAL) + "\n[packing]\nfeed_rate = 0\n");
    expectContains(msg, {"rate.toml:16: [packing] feed_rate = 0: expected a number > 0 (feed_rate: pellets fed per 100 steps of feed_rate_voxel mm of fall"});
}

TEST_F(BedFileTest, OrificeRatioMustBeInZeroToOne)
{
    const std::string msg = loadError("orifice.toml", std::string(MINIMAL) +
        "\n[packing]\norifice_ratio = 0\n");
    expectContains(msg, {"orifice.toml:16: [packing] orifice_ratio = 0: expected a number in (0, 1]"});
    const std::string big = loadError("orifice2.toml", std::string(MINIMAL) + "\n[packing]\norifice_ratio = 1.2\n");
    expectContains(big, {"orifice2.toml:16: [packing] orifice_ratio = 1.2: expected a number in (0, 1]"});
}

TEST_F(BedFileTest, RingsMustBeAtLeastOneAndAVoxelWide)
{
    const std::string msg = loadError("rings.toml", std::string(MINIMAL) + "\n[analysis]\nrings = 0\nslice = 0\n");
    expectContains(msg, {"rings.toml:16: [analysis] rings = 0: expected an integer >= 1",
                         "rings.toml:17: [analysis] slice = 0: expected an integer >= 1"});
    const std::string narrow = loadError("narrow.toml", std::string(MINIMAL) + "\n[analysis]\nrings = 70\n");
    expectContains(narrow, {"narrow.toml:16: [analysis] rings = 70: rings would be 0.42", "narrower than one voxel (0.5 mm)",
                            "use rings <= 60"});
}

TEST_F(BedFileTest, AnalysisHeightIsANumberOrAuto)
{
    Bed bed = loadBedFile(write("auto.toml", std::string(MINIMAL) + "\n[analysis]\nrings = 20\nheight = \"auto\"\n"));
    EXPECT_EQ(bed.analysis.height, 0);
    bed = loadBedFile(write("h.toml", std::string(MINIMAL) + "\n[analysis]\nrings = 20\nheight = 12.5\n"));
    EXPECT_DOUBLE_EQ(bed.analysis.height, 12.5);
    const std::string msg = loadError("badh.toml", std::string(MINIMAL) + "\n[analysis]\nrings = 20\nheight = \"top\"\n");
    expectContains(msg, {"badh.toml:17: [analysis] height = \"top\": expected a number (mm) or \"auto\""});
    const std::string high = loadError("high.toml", std::string(MINIMAL) + "\n[analysis]\nrings = 20\nheight = 50\n");
    expectContains(high, {"high.toml:17: [analysis] height = 50: higher than the container (height 40 mm)"});
}

TEST_F(BedFileTest, FractionsMustSumToOne)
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

TEST_F(BedFileTest, CountsAndFractionsCannotBeMixed)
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

TEST_F(BedFileTest, FractionsNeedACountOrAFillHeight)
{
    const std::string msg = loadError("nostop.toml", std::string(COLUMN) + R"(
[[pellets]]
shape = "cylinder"
diameter = 6
height = 6
)");
    expectContains(msg, {"nostop.toml: [feed] count / fill_height: missing", "to say when feeding stops"});
}

TEST_F(BedFileTest, FeedCountMustMatchTheKindCounts)
{
    const std::string msg = loadError("feedcount.toml", std::string(MINIMAL) + "\n[feed]\ncount = 12\n");
    expectContains(msg, {"feedcount.toml:16: [feed] count = 12: must equal the sum of the kinds' counts (10)"});
}

TEST_F(BedFileTest, FillHeightMustBeInsideTheContainer)
{
    const std::string msg = loadError("fill.toml", std::string(MINIMAL) + "\n[feed]\nfill_height = 45\n");
    expectContains(msg, {"fill.toml:16: [feed] fill_height = 45: higher than the container (height 40 mm)"});
}

TEST_F(BedFileTest, KindNamesMustDiffer)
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

TEST_F(BedFileTest, EveryProblemOfAFileIsReportedAtOnce)
{
    const std::string msg = loadError("many.toml", R"([grid]
voxel_size = 0.5

[container]
type = "column"
inner_diameter = 60
height = 40
colour = "red"

[[pellets]]
shape = "ring"
diameter = 6
height = 6
hole_diameter = 7
count = 10

[packing]
rebound_probability = 2
feed_rate = -1
)");
    expectContains(msg, {"many.toml:8: [container] colour: unknown key",
                         "many.toml:14: [pellets] 1 hole_diameter = 7: must be smaller than diameter (6 mm)",
                         "many.toml:18: [packing] rebound_probability = 2",
                         "many.toml:19: [packing] feed_rate = -1"});
    EXPECT_EQ(lineCount(msg), 4u) << msg;
    // In line order.
    EXPECT_LT(msg.find("many.toml:8:"), msg.find("many.toml:14:"));
    EXPECT_LT(msg.find("many.toml:14:"), msg.find("many.toml:18:"));
}

TEST_F(BedFileTest, MeshPelletResolvesARelativePath)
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

TEST_F(BedFileTest, MeshVesselResolvesARelativePath)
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

TEST_F(BedFileTest, MissingMeshFileIsReported)
{
    const std::string msg = loadError("nomesh.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"mesh\"\nfile = \"absent.stl\"\ncount = 4\n");
    expectContains(msg, {"nomesh.toml:11: [pellets] 1 file = \"", "absent.stl\": mesh file not found"});
}

TEST_F(BedFileTest, OpenOrEmptyMeshIsReportedWithItsKey)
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
}

TEST_F(BedFileTest, OtherShapesAndABoxLoad)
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

TEST_F(BedFileTest, KindCountsApportionFractions)
{
    Population pop;
    for (double f : {0.5, 0.3, 0.2}) pop.kinds.push_back({"k", nullptr, 0, f});
    pop.totalCount = 11;
    const std::vector<long> counts = kindCounts(pop);
    ASSERT_EQ(counts.size(), 3u);
    EXPECT_EQ(counts[0] + counts[1] + counts[2], 11);
    EXPECT_EQ(counts[0], 6); // 5.5 -> 5 + the largest remainder
    EXPECT_EQ(counts[1], 3);
    EXPECT_EQ(counts[2], 2);
    pop.totalCount = 0;
    EXPECT_EQ(kindCounts(pop), (std::vector<long>{0, 0, 0}));
    const Bed bed = loadBedFile(write("counts.toml", MINIMAL));
    EXPECT_EQ(kindCounts(bed.population), (std::vector<long>{10}));
}

TEST_F(BedFileTest, OverridesApply)
{
    Bed bed = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/hc4.toml");
    applyOverrides(bed, {"packing.rebound_probability=0.3", "packing.mode=walk", "packing.seed = 42",
                         "grid.voxel_size=0.25", "analysis.height=auto", "analysis.rings=40",
                         "feed.fill_height=50", "feed.count=100"});
    EXPECT_DOUBLE_EQ(bed.packing.reboundProbability, 0.3);
    EXPECT_EQ(bed.packing.mode, PackMode::Walk);
    EXPECT_EQ(bed.packing.seed, 42u);
    EXPECT_DOUBLE_EQ(bed.voxelSize, 0.25);
    EXPECT_EQ(bed.analysis.height, 0);
    EXPECT_EQ(bed.analysis.rings, 40);
    EXPECT_DOUBLE_EQ(bed.population.fillHeight, 50);
    EXPECT_EQ(bed.population.totalCount, 100);
    EXPECT_EQ(bed.sourcePath, VDBPACK_SOURCE_DIR "/data/beds/hc4.toml");
    EXPECT_EQ(effectiveParameters(bed)["packing"]["rebound_probability"], 0.3);
    applyOverrides(bed, {"packing.mode=\"cgp\"", "analysis.height=30"});
    EXPECT_EQ(bed.packing.mode, PackMode::Cgp);
    EXPECT_DOUBLE_EQ(bed.analysis.height, 30);
    EXPECT_DOUBLE_EQ(bed.packing.reboundProbability, 0.3) << "earlier overrides are kept";

    // A single kind with a count: feed.count is its count.
    Bed demo = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/demo.toml");
    applyOverrides(demo, {"feed.count=12"});
    EXPECT_EQ(demo.population.kinds[0].count, 12);
    EXPECT_EQ(demo.population.totalCount, 12);
}

TEST_F(BedFileTest, OverridesKeepGeometryMadeInCode)
{
    // Beds built in code (tests, tools) have no specs: overrides keep their shapes.
    Bed bed;
    bed.voxelSize = 0.5;
    bed.container = std::make_shared<Column>(60.0, 40.0, 1.0, 1.0);
    bed.population.kinds.push_back({"ball", std::make_shared<Sphere>(6.0), 5, 1.0});
    bed.population.totalCount = 5;
    applyOverrides(bed, {"packing.rebound_probability=0.2"});
    EXPECT_DOUBLE_EQ(bed.packing.reboundProbability, 0.2);
    ASSERT_TRUE(bed.container);
    EXPECT_EQ(bed.container->kind(), "column");
    ASSERT_EQ(bed.population.kinds.size(), 1u);
    EXPECT_EQ(bed.population.kinds[0].shape->kind(), "sphere");
    EXPECT_EQ(bed.population.totalCount, 5);
    EXPECT_EQ(effectiveParameters(bed)["pellets"][0]["shape"], "sphere");
    expectContains(overrideError(bed, {"grid.voxel_size=1"}), {"too coarse for pellet kind 1 (\"ball\")"});
}

TEST_F(BedFileTest, BadOverridesAreRejectedNamingTheKey)
{
    const Bed bed = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/hc1.toml");
    expectContains(overrideError(bed, {"packing.rebound_probabilty=0.3"}),
                   {"override \"packing.rebound_probabilty=0.3\": unknown key packing.rebound_probabilty "
                    "(did you mean packing.rebound_probability?)"});
    expectContains(overrideError(bed, {"packing.rebound_probability=1.3"}),
                   {"[packing] rebound_probability = 1.3: expected a number in [0, 1]"});
    expectContains(overrideError(bed, {"packing.feed_rate=fast"}), {"[packing] feed_rate = fast: expected a number"});
    expectContains(overrideError(bed, {"packing.mode=random"}), {"[packing] mode = random: expected one of"});
    expectContains(overrideError(bed, {"rebound"}), {"override \"rebound\": expected section.key=value"});
    expectContains(overrideError(bed, {"container.height=90"}), {"unknown key container.height"});
    expectContains(overrideError(bed, {"grid.voxel_size=2"}),
                   {"with grid.voxel_size=2: [grid] voxel_size = 2: too coarse for pellet kind 1 (\"HC1\")",
                    "use voxel_size <= 1.5875 mm"});
    const std::string two = overrideError(bed, {"packing.seed=-1", "analysis.rings=0"});
    expectContains(two, {"[packing] seed = -1", "[analysis] rings = 0"});
    EXPECT_EQ(lineCount(two), 2u);
}

TEST_F(BedFileTest, EffectiveBedTomlRoundTrips)
{
    for (const fs::path& p : shippedBeds()) {
        SCOPED_TRACE(p.string());
        Bed bed = loadBedFile(p.string());
        applyOverrides(bed, {"packing.seed=7", "packing.drop_height=2.5"});
        const std::string toml = effectiveBedToml(bed);
        const Bed back = parseBed(toml, "effective.toml");
        expectSameBed(bed, back);
        EXPECT_EQ(back.packing.seed, 7u);
        EXPECT_EQ(withoutComments(effectiveBedToml(back)), withoutComments(toml)) << "stable";
    }
    // Fractions, several kinds, an explicit analysis height.
    const std::string mixed = std::string(COLUMN) + R"(
[[pellets]]
name = "big"
shape = "cylinder"
diameter = 6
height = 5
fraction = 0.7

[[pellets]]
name = "small"
shape = "multihole"
diameter = 5
height = 5
hole_count = 3
hole_diameter = 1
pitch_radius = 1.4
fraction = 0.3

[feed]
count = 40
fill_height = 30

[analysis]
rings = 20
height = 25
end_exclusion = 0.5
)";
    const Bed bed = parseBed(mixed, "mixed.toml");
    const Bed back = parseBed(effectiveBedToml(bed), "effective.toml");
    expectSameBed(bed, back);
    EXPECT_EQ(back.population.totalCount, 40);
    EXPECT_DOUBLE_EQ(back.population.kinds[1].fraction, 0.3);
}

TEST_F(BedFileTest, EffectiveParametersHaveEveryKey)
{
    const Bed bed = loadBedFile(VDBPACK_SOURCE_DIR "/data/beds/ta1.toml");
    const nlohmann::json j = effectiveParameters(bed);
    EXPECT_EQ(j["grid"]["voxel_size"], 0.2);
    EXPECT_EQ(j["container"]["type"], "column");
    EXPECT_EQ(j["container"]["tubes"].size(), 3u);
    EXPECT_EQ(j["pellets"][0]["shape"], "cylinder");
    EXPECT_EQ(j["pellets"][0]["fraction"], 1.0);
    EXPECT_EQ(j["feed"]["fill_height"], 64.0);
    EXPECT_EQ(j["packing"]["mode"], "cgp");
    EXPECT_EQ(j["analysis"]["height"], "auto");
    for (const char* key : {"mode", "rebound_probability", "feed_rate", "orifice_ratio", "drop_height", "seed",
                            "step_length", "settle_steps", "settle_distance", "lock_depth", "max_steps",
                            "rotation_cap", "rotation_retries", "walk_rotation_probability", "tap_probability",
                            "tap_amplitude", "tap_rotation_probability", "tipping", "tip_margin", "pivots",
                            "slide_probability", "slide_reach", "feed_block_limit"}) {
        EXPECT_TRUE(j["packing"].contains(key)) << key;
    }
    for (const char* key : {"rings", "slice", "height", "end_exclusion"}) EXPECT_TRUE(j["analysis"].contains(key)) << key;
}

TEST_F(BedFileTest, ParameterHelpListsEveryKey)
{
    const std::string help = parameterHelp();
    for (const char* key : {"voxel_size", "fill_height", "rebound_probability", "feed_block_limit", "end_exclusion",
                            "inner_diameter", "tubes[].diameter", "size_x", "unit_scale", "hole_count",
                            "pitch_radius", "lobe_diameter", "centre_radius", "fraction"}) {
        EXPECT_NE(help.find(key), std::string::npos) << key;
    }
    expectContains(help, {"rebound_probability = 0.4", "mode = \"cgp\"", "in [0, 1]"});
}

TEST_F(BedFileTest, ParameterHelpOfOneTopicHoldsItsKeysOnly)
{
    const std::string packing = parameterHelp("packing");
    expectContains(packing, {"[packing]", "rebound_probability = 0.4", "tap_amplitude"});
    // Group headers start a line; the text before them names every section.
    for (const char* other : {"\n[grid]:", "\n[analysis]:", "\n[container]", "\n[[pellets]]", "  voxel_size =",
                              "  end_exclusion ="})
        EXPECT_EQ(packing.find(other), std::string::npos) << other;
    const std::string ring = parameterHelp("ring");
    expectContains(ring, {"[[pellets]] shape = \"ring\"", "hole_diameter"});
    for (const char* other : {"shape = \"trilobe\"", "lobe_diameter", "\n[container]"})
        EXPECT_EQ(ring.find(other), std::string::npos) << other;
    // A section holds all its types; "mesh" is both a container type and a pellet shape.
    const std::string container = parameterHelp("container");
    expectContains(container, {"type = \"column\"", "type = \"box\"", "type = \"mesh\"", "tubes[].diameter"});
    const std::string mesh = parameterHelp("mesh");
    expectContains(mesh, {"[container] type = \"mesh\"", "[[pellets]] shape = \"mesh\""});
    EXPECT_EQ(parameterHelp(""), parameterHelp());
    // Every topic gives some help, and the whole help is every topic's groups.
    const std::vector<std::string> topics = parameterHelpTopics();
    for (const char* t : {"grid", "feed", "packing", "analysis", "container", "column", "pellets", "ring", "sphere"})
        EXPECT_NE(std::find(topics.begin(), topics.end(), t), topics.end()) << t;
    for (const std::string& t : topics) EXPECT_NO_THROW(parameterHelp(t)) << t;

    try {
        parameterHelp("trilobes");
        ADD_FAILURE() << "an unknown topic was accepted";
    } catch (const BedFileError& e) {
        expectContains(e.what(), {"\"trilobes\"", "did you mean trilobe?", "valid: grid, feed, packing"});
    }
}

TEST_F(BedFileTest, DocumentationHoldsTheGeneratedTables)
{
    const std::string doc = readText(VDBPACK_SOURCE_DIR "/docs/bed-file.md");
    const std::string tables = parameterReferenceMarkdown();
    if (doc.find(tables) == std::string::npos) {
        const fs::path out = fs::temp_directory_path() / "vdbpack-bed-file-tables.md";
        std::ofstream(out) << tables;
        ADD_FAILURE() << "docs/bed-file.md does not hold the current parameter tables; the generated text is in "
                      << out.string();
    }
}

TEST_F(BedFileTest, UnreadableFileIsABedFileError)
{
    EXPECT_THROW(loadBedFile((mDir / "absent.toml").string()), BedFileError);
    EXPECT_THROW(loadBedFile(mDir.string()), BedFileError);
}
