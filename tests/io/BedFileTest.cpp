/// @file tests/io/BedFileTest.cpp
/// @brief Bed files as a whole (src/io/BedFile.cpp, BedEffective.cpp): the shipped beds load,
/// syntax errors, every problem reported at once, overrides, and the effective bed.
#include "io/BedFileTestUtil.h"

using namespace vdbpack;
using namespace vdbpack::test;

namespace {

class BedFileTest : public BedFileFixture {};

} // namespace

TEST_F(BedFileTest, EveryShippedBedLoads)
{
    const std::vector<fs::path> beds = shippedBeds();
    EXPECT_GE(beds.size(), 13u);
    for (const fs::path& p : beds) {
        SCOPED_TRACE(p.string());
        const std::string text = readText(p);
        EXPECT_EQ(text.rfind("# ", 0), 0u) << "starts with a comment";
        // Its source: a bed of the paper, or ours (the sphere beds of the physics comparison).
        const std::string head = text.substr(0, 1000);
        EXPECT_NE(head.find("# Source: "), std::string::npos) << "names its source";
        EXPECT_TRUE(head.find("Caulkin et al. (2009)") != std::string::npos || head.find("data/reference/bullet") != std::string::npos)
            << "the source is the paper or the rigid-body reference";
        Bed bed;
        ASSERT_NO_THROW(bed = loadBedFile(p.string()));
        EXPECT_EQ(bed.sourcePath, p.string());
        EXPECT_EQ(bed.sourceText, text);
        EXPECT_FALSE(bed.population.kinds.empty());
        EXPECT_TRUE(bed.population.totalCount > 0 || bed.population.fillHeight > 0);
        EXPECT_GT(bed.pelletDiameter(), 0);
    }
}

// tools/bench/scale-bench.sh packs this bed with 500 and 5,000 pellets and makes its tall
// column by rewriting the height line: the bed must load, take both counts, hold 5,000
// pellets even at a loose voidage, and keep the line the script rewrites.
TEST_F(BedFileTest, ScaleBenchBedHoldsItsPelletsAndTheLineTheBenchRewrites)
{
    const fs::path p = VDBPACK_SOURCE_DIR "/tools/bench/scale-5000.toml";
    const std::string text = readText(p);
    EXPECT_NE(text.find("\nheight = 240.0 "), std::string::npos) << "the line scale-bench.sh rewrites";
    Bed bed = loadBedFile(p.string());
    ASSERT_TRUE(bed.container);
    EXPECT_EQ(bed.population.totalCount, 5000L);
    const double pellets = double(bed.population.totalCount) * bed.population.kinds.at(0).shape->volume();
    const double looseHeight = pellets / ((1 - 0.45) * bed.container->freeArea(1.0)); // voidage 0.45
    EXPECT_LT(looseHeight, bed.container->height() - bed.pelletDiameter());
    EXPECT_GT(looseHeight, 0.5 * bed.container->height()) << "the column is not needlessly tall";
    applyOverrides(bed, {"feed.count=500"});
    EXPECT_EQ(bed.population.totalCount, 500L);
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

TEST_F(BedFileTest, SyntaxErrorNamesTheLine)
{
    const std::string msg = loadError("syntax.toml", "[grid]\nvoxel_size = 0.5\n\n[container\ntype = \"column\"\n");
    expectContains(msg, {"syntax.toml:4:", "TOML syntax error"});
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
                            "tap_amplitude", "tap_rotation_probability", "tipping", "tip_margin", "pivots", "translation",
                            "slide_probability", "slide_reach", "feed_block_limit"}) {
        EXPECT_TRUE(j["packing"].contains(key)) << key;
    }
    for (const char* key : {"rings", "slice", "height", "end_exclusion"}) EXPECT_TRUE(j["analysis"].contains(key)) << key;
}

TEST_F(BedFileTest, UnreadableFileIsABedFileError)
{
    EXPECT_THROW(loadBedFile((mDir / "absent.toml").string()), BedFileError);
    EXPECT_THROW(loadBedFile(mDir.string()), BedFileError);
}
