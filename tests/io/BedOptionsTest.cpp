/// @file tests/io/BedOptionsTest.cpp
/// @brief The option tables of src/io/BedOptions.cpp, one key at a time: unknown and
/// misplaced keys with their suggestions, types, ranges, defaults, and the help and the
/// documentation generated from the tables.
#include "io/BedFileTestUtil.h"

using namespace vdbpack;
using namespace vdbpack::test;

namespace {

class BedOptionsTest : public BedFileFixture {};

} // namespace

TEST_F(BedOptionsTest, UnknownKeySuggestsTheClosestKey)
{
    const std::string msg = loadError("typo.toml", std::string(MINIMAL) + "\n[packing]\nrebound_probabilty = 0.3\n");
    expectContains(msg, {"typo.toml:16: [packing] rebound_probabilty: unknown key (did you mean rebound_probability?)"});
}

TEST_F(BedOptionsTest, MisplacedKeyAndUnknownSectionAreReported)
{
    const std::string msg = loadError("misplaced.toml",
        std::string(MINIMAL) + "\n[analysis]\nseed = 3\n\n[pakcing]\nmode = \"walk\"\n");
    expectContains(msg, {"misplaced.toml:16: [analysis] seed: unknown key (it belongs in [packing])",
                         "misplaced.toml:18: [pakcing]: unknown section (did you mean [packing]?)"});
}

TEST_F(BedOptionsTest, UnknownShapeKeySaysWhichShapesHaveIt)
{
    const std::string msg = loadError("shapekey.toml", std::string(COLUMN) +
        "\n[[pellets]]\nshape = \"cylinder\"\ndiameter = 6\nheight = 6\nhole_diameter = 2\ncount = 3\n");
    expectContains(msg, {"shapekey.toml:13: [pellets] 1 hole_diameter: unknown key for shape \"cylinder\"",
                         "ring, multihole"});
}

TEST_F(BedOptionsTest, MissingRequiredKeysAreReported)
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

TEST_F(BedOptionsTest, WrongTypesAreReported)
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

TEST_F(BedOptionsTest, NonPositiveSizesAreRefused)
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

TEST_F(BedOptionsTest, ReboundProbabilityMustBeAProbability)
{
    const std::string msg = loadError("rebound.toml", std::string(MINIMAL) + "\n[packing]\nrebound_probability = 1.5\n");
    expectContains(msg, {"rebound.toml:16: [packing] rebound_probability = 1.5: expected a number in [0, 1] "
                         "(rebound_probability: rebounding probability p_r"});
}

TEST_F(BedOptionsTest, FeedRateMustBePositive)
{
    const std::string msg = loadError("rate.toml", std::string(MINIMAL) + "\n[packing]\nfeed_rate = 0\n");
    expectContains(msg, {"rate.toml:16: [packing] feed_rate = 0: expected a number > 0 (feed_rate: pellets fed per 100 steps of feed_rate_voxel mm of fall"});
}

TEST_F(BedOptionsTest, OrificeRatioMustBeInZeroToOne)
{
    const std::string msg = loadError("orifice.toml", std::string(MINIMAL) +
        "\n[packing]\norifice_ratio = 0\n");
    expectContains(msg, {"orifice.toml:16: [packing] orifice_ratio = 0: expected a number in (0, 1]"});
    const std::string big = loadError("orifice2.toml", std::string(MINIMAL) + "\n[packing]\norifice_ratio = 1.2\n");
    expectContains(big, {"orifice2.toml:16: [packing] orifice_ratio = 1.2: expected a number in (0, 1]"});
}

TEST_F(BedOptionsTest, RingsMustBeAtLeastOneAndAVoxelWide)
{
    const std::string msg = loadError("rings.toml", std::string(MINIMAL) + "\n[analysis]\nrings = 0\nslice = 0\n");
    expectContains(msg, {"rings.toml:16: [analysis] rings = 0: expected an integer >= 1",
                         "rings.toml:17: [analysis] slice = 0: expected an integer >= 1"});
    const std::string narrow = loadError("narrow.toml", std::string(MINIMAL) + "\n[analysis]\nrings = 70\n");
    expectContains(narrow, {"narrow.toml:16: [analysis] rings = 70: rings would be 0.42", "narrower than one voxel (0.5 mm)",
                            "use rings <= 60"});
}

TEST_F(BedOptionsTest, AnalysisHeightIsANumberOrAuto)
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

TEST_F(BedOptionsTest, DefaultsAreApplied)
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
    EXPECT_EQ(bed.packing.cgp.translation, p.cgp.translation);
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

TEST_F(BedOptionsTest, ParameterHelpListsEveryKey)
{
    const std::string help = parameterHelp();
    for (const char* key : {"voxel_size", "fill_height", "rebound_probability", "feed_block_limit", "end_exclusion",
                            "inner_diameter", "tubes[].diameter", "size_x", "unit_scale", "hole_count",
                            "pitch_radius", "lobe_diameter", "centre_radius", "fraction"}) {
        EXPECT_NE(help.find(key), std::string::npos) << key;
    }
    expectContains(help, {"rebound_probability = 0.4", "mode = \"cgp\"", "in [0, 1]"});
}

TEST_F(BedOptionsTest, ParameterHelpOfOneTopicHoldsItsKeysOnly)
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

TEST_F(BedOptionsTest, DocumentationHoldsTheGeneratedTables)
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
