/// @file tools/vdbpack/Info.cpp
/// @brief `vdbpack info FILE.vdb`: what a bed file holds.
#include "Commands.h"

#include <vdbpack/BedVdbKeys.h>
#include <vdbpack/io/VdbFile.h>

#include <cstdio>
#include <set>

namespace vdbpack::cli {

namespace {

template <typename GridT>
void printGrid(const char* name, const typename GridT::Ptr& grid)
{
    if (!grid) {
        std::printf("  %-10s (absent)\n", name);
        return;
    }
    const openvdb::CoordBBox bb = grid->evalActiveVoxelBoundingBox();
    std::printf("  %-10s %-6s active voxels %llu, index bbox [%d %d %d] .. [%d %d %d], %.3f MB in memory\n", name,
                grid->valueType().c_str(), (unsigned long long)grid->activeVoxelCount(), bb.min().x(), bb.min().y(),
                bb.min().z(), bb.max().x(), bb.max().y(), bb.max().z(), double(grid->memUsage()) / 1e6);
}

int run(const std::string& path, bool showBed)
{
    const BedVdb bed = readBedVdb(path);
    std::printf("%s\n", path.c_str());
    std::printf("  voxel size %.6g mm\n", bed.voxelSize);
    printGrid<openvdb::Int32Grid>(vdbkeys::PELLET_ID, bed.pelletId);
    printGrid<openvdb::BoolGrid>(vdbkeys::CONTAINER, bed.container);
    printGrid<openvdb::FloatGrid>(vdbkeys::DENSITY, bed.density);
    if (bed.pelletId) {
        std::set<int32_t> ids;
        for (auto it = bed.pelletId->cbeginValueOn(); it; ++it) ids.insert(*it);
        const double h3 = bed.voxelSize * bed.voxelSize * bed.voxelSize;
        std::printf("  pellets    %zu, solid volume %.3f mm^3\n", ids.size(), double(bed.pelletId->activeVoxelCount()) * h3);
    }
    std::printf("  metadata\n");
    for (const auto& [key, value] : bed.metadata) {
        if ((key == vdbkeys::BED_FILE || key == vdbkeys::EFFECTIVE_BED) && !showBed) {
            std::printf("    %-28s (%zu characters; --bed prints it)\n", key.c_str(), value.size());
        } else if (value.find('\n') != std::string::npos) {
            std::printf("    %s:\n%s\n", key.c_str(), value.c_str());
        } else {
            std::printf("    %-28s %s\n", key.c_str(), value.c_str());
        }
    }
    return EXIT_OK;
}

} // namespace

Runner addInfoCommand(CLI::App& app)
{
    auto path = std::make_shared<std::string>();
    auto showBed = std::make_shared<bool>(false);
    CLI::App* sub = app.add_subcommand("info", "Print the grids and metadata of a bed .vdb");
    sub->add_option("file", *path, "a .vdb written by vdbpack (or any .vdb with pellet_id / container / density grids)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_flag("--bed", *showBed, "also print the bed file stored in the metadata");
    return [path, showBed] { return run(*path, *showBed); };
}

} // namespace vdbpack::cli
