/// @file tests/fuzz/FuzzVdbHeader.cpp
/// @brief libFuzzer harness: a .vdb's header and metadata as the analysis reads them
/// (readVdbHeader(): file header, file metadata, grid descriptors, transforms and grid
/// metadata; metadataText() of every entry; storedAnalysisParams(): the bed file stored
/// in the metadata). The grids' trees are OpenVDB's to read and are not fuzzed here.
#include "FuzzInput.h"

#include <vdbpack/io/Analyze.h>
#include <vdbpack/io/VdbFile.h>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    using namespace vdbpack;
    static const bool init = (initOpenVdb(), true);
    (void)init;
    const std::string path = fuzz::writeInput(data, size, "bed.vdb");
    fuzz::expectOnlyVdbpackErrors("readVdbHeader", [&] {
        const VdbHeader hdr = readVdbHeader(path);
        for (auto it = hdr.metadata->beginMeta(); it != hdr.metadata->endMeta(); ++it)
            if (it->second) (void)metadataText(*it->second);
        for (const auto& g : hdr.grids)
            for (auto it = g->beginMeta(); it != g->endMeta(); ++it)
                if (it->second) (void)metadataText(*it->second);
    });
    fuzz::expectOnlyVdbpackErrors("storedAnalysisParams", [&] { (void)storedAnalysisParams(path); });
    return 0;
}
