/// @file tests/fuzz/FuzzBedFile.cpp
/// @brief libFuzzer harness: bed-file text to a Bed through the checks `vdbpack pack`
/// makes before it packs (parseBed(), then the effective bed written and read back, as
/// pack's outputs do). Mesh files named by the input are looked for in an empty folder.
#include "FuzzInput.h"

#include <vdbpack/io/BedFile.h>

#include <nlohmann/json.hpp>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    using namespace vdbpack;
    const std::string text(reinterpret_cast<const char*>(data), size);
    fuzz::expectOnlyVdbpackErrors("parseBed", [&] {
        const Bed bed = parseBed(text, "fuzz.toml", fuzz::scratchDir());
        // What pack writes of a valid bed must read back (effective-bed.toml, run.json).
        const std::string effective = effectiveBedToml(bed);
        (void)effectiveParameters(bed).dump();
        try {
            (void)parseBed(effective, "effective-bed.toml", fuzz::scratchDir());
        } catch (const Error& e) {
            std::fprintf(stderr, "fuzz: the effective bed of a valid bed does not read back: %s\n--- bed\n%s\n--- effective\n%s\n",
                         e.what(), text.c_str(), effective.c_str());
            std::abort();
        }
    });
    return 0;
}
