/// @file io/ReplicatesTest.cpp
/// @brief replicates(): consecutive seeds, one folder each, overrides that reproduce each.
#include <vdbpack/Error.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/Replicates.h>

#include <gtest/gtest.h>

using namespace vdbpack;

namespace {

const std::string DEMO = VDBPACK_SOURCE_DIR "/data/beds/demo.toml";

TEST(Replicates, ConsecutiveSeedsEachInItsFolderAndReproducibleFromTheBedFile)
{
    const std::vector<std::string> overrides = {"packing.seed=7", "packing.rebound_probability=0.3"};
    Bed bed = loadBedFile(DEMO);
    applyOverrides(bed, overrides);
    const std::vector<Replicate> reps = replicates(bed, overrides, "runs/demo", 3);
    ASSERT_EQ(reps.size(), 3u);
    for (size_t n = 0; n < reps.size(); ++n) {
        const Replicate& r = reps[n];
        const uint64_t seed = 7 + n;
        EXPECT_EQ(r.bed.packing.seed, seed);
        EXPECT_EQ(r.dir, "runs/demo/seed-" + std::to_string(seed));
        EXPECT_DOUBLE_EQ(r.bed.packing.reboundProbability, 0.3) << "the run's other overrides are kept";
        ASSERT_EQ(r.overrides.size(), overrides.size() + 1);
        EXPECT_EQ(r.overrides.back(), "packing.seed=" + std::to_string(seed));
        // The bed file with the replicate's overrides is the replicate's bed.
        Bed again = loadBedFile(DEMO);
        applyOverrides(again, r.overrides);
        EXPECT_EQ(effectiveBedToml(again), effectiveBedToml(r.bed)) << r.dir;
    }
    EXPECT_EQ(bed.packing.seed, 7u) << "the run's bed is not changed";
    EXPECT_EQ(replicates(bed, overrides, "one", 1).at(0).dir, "one/seed-7");
}

TEST(Replicates, FewerThanOneIsAnError)
{
    const Bed bed = loadBedFile(DEMO);
    for (int n : {0, -2}) {
        try {
            replicates(bed, {}, "out", n);
            ADD_FAILURE() << n << " replicates were accepted";
        } catch (const BedFileError& e) {
            EXPECT_NE(std::string(e.what()).find("at least 1, not " + std::to_string(n)), std::string::npos) << e.what();
        }
    }
}

} // namespace
