/// @file tests/cli/ValidationSmokeTest.cpp
/// @brief The CI smoke version of the validation run (tools/validate.py, docs/validation.md):
/// bed HC1 (solid 12.7 mm cylinders in the 103 mm column, measured bulk voidage 0.380)
/// packed once in cgp mode with the default parameters at coarse 0.5 mm voxels (29 per
/// d_pv, about 50 s of CPU), then analysed. The test fails when the bulk
/// voidage leaves the band below.
///
/// The band: at 0.5 mm the default cgp (tap_amplitude 1.05 mm, fitted on HC1 in
/// docs/calibration.md) gave HC1 bulk voidages 0.377, 0.383, 0.370 and 0.394 for seeds 1-4
/// (mean 0.381, seed-to-seed stdev 0.010; the confirmation of docs/calibration.md,
/// `vdbpack pack data/beds/hc1.toml --seed S --threads 1 grid.voxel_size=0.5
/// packing.tap_amplitude=1.05`, 42 s of CPU each). A change that alters the random streams
/// changes the bed as a new seed would, so the band is the mean +- 3 seed stdevs (+- 0.030).
/// It excludes the paper's cgp read literally (0.424 at 0.5 mm, seed 1) and cgp without
/// taps (0.429 ± 0.021, seeds 1-4); the tap amplitude itself is too weak a knob for the band
/// to tell 0.5 mm from 2 mm (0.394 and 0.367). Seed 1 packs the same bed at any thread count.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

constexpr double SMOKE_MEAN = 0.381;    // seeds 1-4 at 0.5 mm, see above
constexpr double SMOKE_SEED_SD = 0.010; // their sample stdev
constexpr double SMOKE_HALF_BAND = 3 * SMOKE_SEED_SD;

} // namespace

TEST(ValidationSmokeTest, Hc1AtHalfMillimetreLandsInTheBand)
{
    const fs::path out = fs::temp_directory_path() / ("vdbpack-smoke-" + std::to_string(::getpid()));
    fs::remove_all(out);
    const fs::path log = out.string() + ".log";
    const std::string cmd = std::string("'") + VDBPACK_BINARY + "' pack '" + VDBPACK_SOURCE_DIR +
                            "/data/beds/hc1.toml' -o '" + out.string() +
                            "' --seed 1 -q --no-report grid.voxel_size=0.5 > '" + log.string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream logIn(log);
    const std::string logText((std::istreambuf_iterator<char>(logIn)), std::istreambuf_iterator<char>());
    ASSERT_EQ(status, 0) << cmd << "\n" << logText;

    std::ifstream in(out / "summary.json");
    const nlohmann::json s = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    ASSERT_TRUE(s.is_object()) << "no readable summary.json in " << out;
    const double bulk = s.value("bulk_voidage", -1.0);
    EXPECT_NEAR(bulk, SMOKE_MEAN, SMOKE_HALF_BAND)
        << "HC1 bulk voidage at 0.5 mm left the validated band (measured bed: 0.380); see docs/validation.md\n"
        << logText;
    // The wall structure of the measured beds: the first radial minimum within 0.4-0.8 d_p
    // of the wall (the wall ring's voidage, 0.89-0.90 at these voxels against the target's
    // 0.9, is reported in docs/validation.md, not tested here).
    const double minAt = s["radial_first_minimum"].value("wall_distance_dpv", -1.0);
    EXPECT_GT(minAt, 0.4) << logText;
    EXPECT_LT(minAt, 0.8) << logText;
    fs::remove_all(out);
    fs::remove(log);
}
