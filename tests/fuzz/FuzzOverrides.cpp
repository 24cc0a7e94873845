/// @file tests/fuzz/FuzzOverrides.cpp
/// @brief libFuzzer harness: command-line overrides `section.key=value` (one a line of
/// the input) applied to a valid bed of two pellet kinds (applyOverrides(), as `pack` and
/// `pack --set` take them), and as `analyze` takes them (applyAnalysisOverrides()).
#include "FuzzInput.h"

#include <vdbpack/analysis/AnalysisParams.h>
#include <vdbpack/io/BedFile.h>

#include <sstream>
#include <string>
#include <vector>

namespace {

const char* const BASE_BED = R"(
[grid]
voxel_size = 0.5
[container]
type = "column"
inner_diameter = 30.0
height = 40.0
[analysis]
rings = 20
[[pellets]]
name = "big"
shape = "cylinder"
diameter = 6.0
height = 6.0
fraction = 0.5
[[pellets]]
name = "small"
shape = "sphere"
diameter = 4.0
fraction = 0.5
[feed]
count = 20
[packing]
mode = "cgp"
)";

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    using namespace vdbpack;
    static const Bed base = parseBed(BASE_BED, "base.toml", fuzz::scratchDir());
    std::vector<std::string> overrides;
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    for (std::string line; std::getline(in, line);) overrides.push_back(line);

    fuzz::expectOnlyVdbpackErrors("applyOverrides", [&] {
        Bed bed = base;
        applyOverrides(bed, overrides);
        (void)effectiveBedToml(bed);
    });
    fuzz::expectOnlyVdbpackErrors("applyAnalysisOverrides", [&] {
        AnalysisParams params = base.analysis;
        applyAnalysisOverrides(params, overrides, "fuzz");
    });
    return 0;
}
