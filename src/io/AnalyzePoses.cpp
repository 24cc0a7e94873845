/// @file io/AnalyzePoses.cpp
/// @brief analyzePoses(): a pose table voxelised with the library's voxeliser into the
/// pellet_id and container grids of a packed bed, then measured by measureSolidGrid().
#include <vdbpack/io/Analyze.h>

#include <vdbpack/BedVdbKeys.h>
#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/analysis/GridMeasure.h>
#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PackOutput.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/VdbFile.h>

#include "io/PoseTableKinds.h"

#include <openvdb/tree/ValueAccessor.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace vdbpack {

namespace {

/// The pellet_id grid of the voxelised pellets: a voxel claimed by two pellets keeps
/// the lower id; one whose centre is outside the container's free interior (in its
/// walls, base or tubes, or beyond them; the space above the rim is free) is left out.
/// Both are counted in @a stats.
openvdb::Int32Grid::Ptr labelGrid(const std::vector<VoxelSet>& solids, double h, const Container& container,
                                  PoseBedStats& stats)
{
    auto ids = openvdb::Int32Grid::create(0);
    openvdb::MaskGrid shared, walled;
    openvdb::tree::ValueAccessor<openvdb::Int32Tree> acc(ids->tree());
    openvdb::tree::ValueAccessor<openvdb::MaskTree> sharedAcc(shared.tree()), walledAcc(walled.tree());
    const double top = container.height();
    for (size_t n = 0; n < solids.size(); ++n) {
        const int32_t id = int32_t(n + 1);
        solids[n].forEachRun([&](int32_t i, int32_t j, int32_t z0, int32_t z1) {
            const double x = voxelCentre(i, h), y = voxelCentre(j, h);
            for (int32_t k = z0; k <= z1; ++k) {
                const openvdb::Coord xyz(i, j, k);
                const Vec3d p(x, y, voxelCentre(k, h));
                if (p.z() <= top && !container.isInterior(p)) {
                    if (!walledAcc.isValueOn(xyz)) {
                        walledAcc.setValueOn(xyz);
                        ++stats.containerVoxels;
                    }
                } else if (acc.isValueOn(xyz)) {
                    if (!sharedAcc.isValueOn(xyz)) {
                        sharedAcc.setValueOn(xyz);
                        ++stats.sharedVoxels;
                    }
                } else {
                    acc.setValue(xyz, id);
                }
            }
        });
    }
    stats.claimedVoxels = (long long)ids->activeVoxelCount() + stats.containerVoxels;
    ids->setName(vdbkeys::PELLET_ID);
    ids->setTransform(latticeTransform(h));
    return ids;
}

} // namespace

VoidageResult analyzePoses(const std::string& path, const Bed& bed, const AnalysisParams& params, const PoseAnalyzeOptions& opt)
{
    initOpenVdb();
    const auto start = std::chrono::steady_clock::now();
    const std::string bedName = bed.sourcePath.empty() ? "(bed text)" : bed.sourcePath;
    if (bed.container->kind() != "column")
        throw AnalysisError(bedName + ": the container is a " + bed.container->kind() + " (" + bed.container->describe() +
                            "); the analysis measures cylindrical columns");
    if (!opt.bedOutDir.empty()) {
        std::error_code ec;
        const fs::path out = fs::path(opt.bedOutDir) / "pellets.csv";
        if (fs::exists(out, ec) && fs::equivalent(out, path, ec))
            throw AnalysisError(path + ": the voxelised bed's pellets.csv would overwrite the pose table itself; "
                                "write it to another folder (-o DIR)");
    }

    // The table, each row's kind, and a check that every pellet can be in the column.
    const PoseTable table = readPoseTable(path);
    const std::vector<const PelletKind*> kindOf = detail::kindsOfRows(table, bed, bedName);
    detail::checkInside(table, kindOf, *bed.container);

    // Voxelise every pellet at its pose, then the container, then the labelled solid.
    const double h = bed.voxelSize;
    const size_t n = table.pellets.size();
    std::vector<VoxelSet> solids(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t p = r.begin(); p != r.end(); ++p) solids[p] = voxelize(*kindOf[p]->shape, table.pellets[p].pose, h);
    });
    const openvdb::BoolGrid::Ptr container = buildObstacleGrid(*bed.container, h);
    PoseBedStats stats;
    stats.available = true;
    stats.bedFile = bedName;
    stats.pellets = long(n);
    const openvdb::Int32Grid::Ptr ids = labelGrid(solids, h, *bed.container, stats);
    solids.clear();

    // Poses under the grid's ids, and what the measurement needs of the bed.
    std::vector<PelletRecord> records = table.pellets;
    for (size_t p = 0; p < n; ++p) {
        records[p].id = int(p + 1);
        records[p].kind = kindOf[p]->name;
        records[p].shape = kindOf[p]->shape->kind();
    }
    std::vector<PelletKindShape> kinds;
    for (const PelletKind& k : bed.population.kinds) kinds.push_back({k.name, k.shape});
    const PelletKind* largest = bed.population.largestKind();
    GridMeasureInput in;
    in.what = path;
    in.geometry.voxelSize = h;
    in.geometry.innerRadius = bed.container->innerRadius();
    in.geometry.height = bed.container->height();
    in.geometry.tubes = bed.container->tubes();
    in.geometry.dpv = opt.dpv > 0 ? opt.dpv : largest->shape->dpv();
    in.geometry.dps = opt.dps > 0 ? opt.dps : largest->shape->dps();
    in.params = params;
    in.poses = &records;
    in.kinds = &kinds;
    in.orientationBins = opt.orientationBins;
    in.images = opt.images;
    in.container = container;
    VoidageResult res = measureSolidGrid(ids, "int32", in);

    res.source = path;
    res.solidGrid = "pellet_id: the " + std::to_string(n) + " pellets of the pose table voxelised at " + formatNumber(h) +
                    " mm (ids 1.." + std::to_string(n) + " in table order)";
    res.geometrySource = "the container of " + bedName + ": " + bed.container->describe();
    res.pelletsSource = path;
    res.poseBed = stats;
    std::vector<std::string> notes;
    if (bed.population.kinds.size() > 1)
        notes.push_back("several pellet kinds: lengths are in d_pv and d_ps of the largest kind (" + largest->name + ")");
    if (stats.sharedVoxels > 0 || stats.containerVoxels > 0)
        notes.push_back("the pellets overlap: " + std::to_string(stats.sharedVoxels) + " voxels are claimed by two pellets "
                        "(solid once) and " + std::to_string(stats.containerVoxels) + " pellet voxels lie in the container's walls, "
                        "base or tubes or beyond them (not solid)");
    res.notes.insert(res.notes.begin(), notes.begin(), notes.end());

    // The voxelised bed, to look at or to analyse again.
    if (!opt.bedOutDir.empty()) {
        checkOutputDirectory(opt.bedOutDir);
        BedVdb vdb;
        vdb.voxelSize = h;
        vdb.pelletId = ids;
        vdb.container = container;
        vdb.density = buildDensityGrid(*ids);
        vdb.metadata = bedVdbMetadata(bed);
        vdb.metadata[vdbkeys::PELLET_COUNT] = std::to_string(n);
        vdb.metadata[vdbkeys::POSE_TABLE] = path;
        writeBedVdb((fs::path(opt.bedOutDir) / "bed.vdb").string(), vdb);
        writePelletsCsv((fs::path(opt.bedOutDir) / "pellets.csv").string(), records);
    }
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - res.imageSeconds;
    return res;
}

} // namespace vdbpack
