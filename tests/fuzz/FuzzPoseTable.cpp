/// @file tests/fuzz/FuzzPoseTable.cpp
/// @brief libFuzzer harness: pose tables (pellets.csv, `analyze --poses`, `pack --from`):
/// readPelletsCsv(), readPoseTable(), and startFromPoses() with a bed of one kind and a
/// bed of two (the kinds of the rows and the pellets' place in the column, the checks
/// `analyze --poses` shares).
#include "FuzzInput.h"

#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/StartPoses.h>

#include <string>

namespace {

const char* const COLUMN = R"(
[grid]
voxel_size = 0.5
[container]
type = "column"
inner_diameter = 30.0
height = 40.0
[analysis]
rings = 20
)";

const char* const ONE_KIND = R"(
[[pellets]]
name = "demo"
shape = "cylinder"
diameter = 6.0
height = 6.0
count = 10
)";

const char* const TWO_KINDS = R"(
[[pellets]]
name = "ring"
shape = "ring"
diameter = 6.0
height = 6.0
hole_diameter = 3.0
fraction = 0.5
[[pellets]]
name = "ball"
shape = "sphere"
diameter = 4.0
fraction = 0.5
[feed]
count = 10
)";

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    using namespace vdbpack;
    static const Bed oneKind = parseBed(std::string(COLUMN) + ONE_KIND, "one-kind.toml", fuzz::scratchDir());
    static const Bed twoKinds = parseBed(std::string(COLUMN) + TWO_KINDS, "two-kinds.toml", fuzz::scratchDir());
    const std::string path = fuzz::writeInput(data, size, "poses.csv");
    fuzz::expectOnlyVdbpackErrors("readPelletsCsv", [&] { (void)readPelletsCsv(path); });
    fuzz::expectOnlyVdbpackErrors("readPoseTable", [&] { (void)readPoseTable(path); });
    for (const Bed* base : {&oneKind, &twoKinds}) {
        fuzz::expectOnlyVdbpackErrors("startFromPoses", [&] {
            Bed bed = *base;
            (void)startFromPoses(path, bed);
        });
    }
    return 0;
}
