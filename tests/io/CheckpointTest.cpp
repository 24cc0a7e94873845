/// @file tests/io/CheckpointTest.cpp
/// @brief The checkpoint file (io/Checkpoint.h): read back as written, damaged or foreign
/// files refused with the file named, and a checkpoint of another run refused with what
/// differs named.
#include <vdbpack/Error.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/Checkpoint.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

using namespace vdbpack;
namespace fs = std::filesystem;

namespace {

const std::string DEMO = VDBPACK_SOURCE_DIR "/data/beds/demo.toml";

class CheckpointTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        mDir = (fs::temp_directory_path() / ("vdbpack-checkpoint-test-" + std::to_string(::getpid()))).string();
        fs::create_directories(mDir);
        mBed = loadBedFile(DEMO);
        mOverrides = {"packing.seed=4"};
        applyOverrides(mBed, mOverrides);
        mCp.run = checkpointRun(mBed, mOverrides, "", "vdbpack pack demo.toml -o OUT", true, false);
        mCp.step = 1234;
        mCp.wallSeconds = 56.5;
        mCp.resumes = 2;
        mCp.checkpoints = 7;
        mCp.engineState = std::string("engine\0state\n\xff bytes", 20);
    }
    void TearDown() override { fs::remove_all(mDir); }

    /// @return the message of the IoError readCheckpoint() throws, or "(read)"
    std::string readError() const
    {
        try {
            readCheckpoint(mDir);
        } catch (const IoError& e) {
            return e.what();
        }
        return "(read)";
    }
    /// @return the message checkCheckpointMatches() throws for @a now, or "(matches)"
    std::string mismatch(const CheckpointRun& now) const
    {
        try {
            checkCheckpointMatches(mCp, now, "OUT/checkpoint.vdbpack");
        } catch (const Error& e) {
            return e.what();
        }
        return "(matches)";
    }

    std::string mDir;
    Bed mBed;
    std::vector<std::string> mOverrides;
    Checkpoint mCp;
};

TEST_F(CheckpointTest, ReadsBackWhatWasWritten)
{
    writeCheckpoint(mDir, mCp);
    const Checkpoint back = readCheckpoint(mDir);
    EXPECT_EQ(back.engineState, mCp.engineState);
    EXPECT_EQ(back.step, 1234);
    EXPECT_EQ(back.wallSeconds, 56.5);
    EXPECT_EQ(back.resumes, 2);
    EXPECT_EQ(back.checkpoints, 7);
    EXPECT_EQ(back.run.bedText, mBed.sourceText);
    EXPECT_EQ(back.run.overrides, mOverrides);
    EXPECT_TRUE(back.run.analyze);
    EXPECT_FALSE(back.run.report);
    EXPECT_EQ(back.run.commandLine, "vdbpack pack demo.toml -o OUT");
    EXPECT_EQ(mismatch(back.run), "(matches)");
    // Nothing but the checkpoint is left in the folder (no temporary file).
    EXPECT_EQ(std::distance(fs::directory_iterator(mDir), fs::directory_iterator()), 1);
}

TEST_F(CheckpointTest, DamagedMissingOrForeignFilesAreRefusedNamingTheFile)
{
    const std::string path = checkpointPath(mDir);
    EXPECT_NE(readError().find("no checkpoint to resume in " + mDir), std::string::npos) << readError();
    writeCheckpoint(mDir, mCp);
    const std::string good = readFile(path);
    // One byte changed in the engine state.
    std::string flipped = good;
    flipped[good.size() - 25] ^= 0x10;
    writeFileAtomic(path, flipped);
    EXPECT_NE(readError().find(path + " is damaged: its checksum"), std::string::npos) << readError();
    // Cut short, as a copy that ran out of space would be.
    writeFileAtomic(path, good.substr(0, good.size() / 2));
    EXPECT_NE(readError().find(path + " is damaged"), std::string::npos) << readError();
    writeFileAtomic(path, "[grid]\nvoxel_size = 0.5\n");
    EXPECT_NE(readError().find(path + " is not a vdbpack checkpoint"), std::string::npos) << readError();
}

TEST_F(CheckpointTest, AnotherRunIsRefusedNamingWhatDiffers)
{
    CheckpointRun now = mCp.run;
    now.version = "0.0.1-other";
    EXPECT_NE(mismatch(now).find("written by vdbpack " + mCp.run.version + ", this is vdbpack 0.0.1-other"), std::string::npos)
        << mismatch(now);

    now = mCp.run;
    now.bedText += "\n# edited\n";
    EXPECT_NE(mismatch(now).find("texts differ"), std::string::npos) << mismatch(now);

    now = mCp.run;
    now.overrides = {"packing.seed=5"};
    EXPECT_NE(mismatch(now).find("the checkpoint's override 'packing.seed=4' is not given now"), std::string::npos) << mismatch(now);
    now.overrides = {"packing.seed=4", "packing.sleep=on"};
    EXPECT_NE(mismatch(now).find("the override 'packing.sleep=on' was not the checkpoint's"), std::string::npos) << mismatch(now);

    now = mCp.run;
    now.startPoses = "poses.csv";
    now.startPosesHash = textHash("1,2,3");
    EXPECT_NE(mismatch(now).find("the start poses differ"), std::string::npos) << mismatch(now);

    // A bed whose pellets are other shapes (a mesh file edited in place reads the same
    // bed text): the fingerprint differs.
    std::string text = mBed.sourceText;
    const size_t at = text.find("diameter = 6.0");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 14, "diameter = 5.5");
    const Bed other = parseBed(text, "demo-other.toml", VDBPACK_SOURCE_DIR "/data/beds");
    now = mCp.run;
    now.shapes = pelletShapesFingerprint(other);
    EXPECT_NE(now.shapes, mCp.run.shapes);
    EXPECT_NE(mismatch(now).find("the pellet shapes differ"), std::string::npos) << mismatch(now);
}

} // namespace
