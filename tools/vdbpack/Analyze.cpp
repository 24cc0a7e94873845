/// @file tools/vdbpack/Analyze.cpp
/// @brief `vdbpack analyze BED.vdb [-o OUTDIR] ...` and `vdbpack analyze --poses POSES.csv
/// --bed BED.toml ...`: measure a bed (or a pose table voxelised with the bed file's
/// shapes) and write radial.csv, axial.csv, summary.json, report.html and the pictures.
#include "Commands.h"

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/analysis/AnalysisOutput.h>
#include <vdbpack/analysis/Voidage.h>
#include <vdbpack/io/Analyze.h>
#include <vdbpack/io/BedFile.h>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace vdbpack::cli {

namespace {

struct AnalyzeCliOptions {
    std::string vdb, outDir;
    int rings = 50, slice = 5, bins = 9, threads = 0;
    std::string height;
    double endExclusion = 1.0;
    double columnDiameter = 0, columnHeight = 0, voxelSize = 0, dpv = 0, dps = 0;
    std::string tubes, pellets, grid, poses, bedFile;
    std::vector<std::string> overrides; ///< analysis.key=value
    bool noReport = false, quiet = false, writeBed = false;
    CLI::Option *ringsOpt = nullptr, *sliceOpt = nullptr, *heightOpt = nullptr, *endOpt = nullptr, *tubesOpt = nullptr;
};

/// The [analysis] parameters of @a base with the options and the overrides given on top,
/// all through the bed file's option table: --rings N is analysis.rings=N, and so on, with
/// the same checks and messages (which name the option).
AnalysisParams analysisParams(const AnalyzeCliOptions& o, AnalysisParams params)
{
    const struct {
        CLI::Option* given;
        const char* key;
        std::string value;
    } shorthands[] = {{o.ringsOpt, "rings", std::to_string(o.rings)},
                      {o.sliceOpt, "slice", std::to_string(o.slice)},
                      {o.heightOpt, "height", o.height},
                      {o.endOpt, "end_exclusion", formatNumber(o.endExclusion, 17)}};
    for (const auto& s : shorthands)
        if (s.given->count())
            applyAnalysisOverrides(params, {std::string("analysis.") + s.key + "=" + s.value}, s.given->get_name());
    applyAnalysisOverrides(params, o.overrides, "vdbpack analyze");
    return params;
}

/// A pose table voxelised with the bed file's shapes, container and voxel size.
VoidageResult analyzePoseTable(const AnalyzeCliOptions& o, const std::string& outDir)
{
    Bed bed = loadBedFile(o.bedFile);
    if (o.voxelSize > 0) applyOverrides(bed, {"grid.voxel_size=" + formatNumber(o.voxelSize, 17)});
    PoseAnalyzeOptions opt;
    opt.dpv = o.dpv;
    opt.dps = o.dps;
    opt.orientationBins = o.bins;
    opt.images = !o.noReport;
    if (o.writeBed) opt.bedOutDir = outDir;
    return analyzePoses(o.poses, bed, analysisParams(o, bed.analysis), opt);
}

int run(const AnalyzeCliOptions& o)
{
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    const std::string input = o.poses.empty() ? o.vdb : o.poses;
    std::string outDir = o.outDir;
    if (outDir.empty()) {
        outDir = std::filesystem::path(input).parent_path().string();
        if (outDir.empty()) outDir = ".";
    }

    VoidageResult res;
    if (!o.poses.empty()) {
        res = analyzePoseTable(o, outDir);
    } else {
        // Parameters: the bed file's [analysis] section, then the options given.
        const AnalysisParams params = analysisParams(o, storedAnalysisParams(o.vdb).value_or(AnalysisParams()));
        AnalyzeOptions opt;
        opt.geometry.columnDiameter = o.columnDiameter;
        opt.geometry.columnHeight = o.columnHeight;
        opt.geometry.voxelSize = o.voxelSize;
        opt.geometry.dpv = o.dpv;
        opt.geometry.dps = o.dps;
        if (o.tubesOpt->count()) opt.geometry.tubes = parseTubes(o.tubes);
        opt.pelletsCsv = o.pellets;
        opt.bedFile = o.bedFile;
        opt.gridName = o.grid;
        opt.orientationBins = o.bins;
        opt.images = !o.noReport;
        res = analyzeBed(o.vdb, params, opt);
    }
    WriteOptions wo;
    wo.commandLine = commandLine();
    wo.report = !o.noReport;
    std::vector<std::string> written = writeAnalysis(outDir, res, wo);
    if (o.writeBed) {
        written.push_back((std::filesystem::path(outDir) / "bed.vdb").string());
        written.push_back((std::filesystem::path(outDir) / "pellets.csv").string());
    }
    if (!o.quiet) {
        std::printf("%s", bulkFiguresText(res).c_str());
        for (const std::string& n : res.notes) std::printf("note: %s\n", n.c_str());
        std::printf("wrote");
        for (const std::string& p : written) std::printf(" %s", p.c_str());
        std::printf("\n");
    }
    return EXIT_OK;
}

} // namespace

Runner addAnalyzeCommand(CLI::App& app)
{
    auto o = std::make_shared<AnalyzeCliOptions>();
    CLI::App* sub = app.add_subcommand("analyze", "Measure a packed bed (a .vdb, or a pose table with --poses): voidage profiles, bulk voidage, structure, orientation, contacts");
    auto vdb = sub->add_option("bed", o->vdb, "bed .vdb (from `vdbpack pack`, or any .vdb following docs/analysis.md)");
    sub->add_option("overrides", o->overrides,
                    "[analysis] overrides section.key=value, as for pack (e.g. analysis.rings=20 analysis.height=auto); "
                    "`vdbpack params analysis` lists the keys");
    auto poses = sub->add_option("--poses", o->poses,
                                 "measure this pose table instead of a .vdb (id,x_mm,y_mm,z_mm,qw,qx,qy,qz, optionally kind): "
                                 "every pellet voxelised at its pose with the shapes of --bed")
                     ->check(CLI::ExistingFile);
    auto bedFile = sub->add_option("--bed", o->bedFile,
                                   "bed file (TOML) giving the pellet shapes (with --poses also the container and the voxel "
                                   "size; default for a .vdb: the bed file in its metadata)")
                       ->check(CLI::ExistingFile);
    poses->needs(bedFile);
    sub->add_flag("--write-bed", o->writeBed, "with --poses: also write bed.vdb and pellets.csv of the voxelised bed to the output folder")
        ->needs(poses);
    sub->add_option("-o,--out", o->outDir, "output folder (default: the folder of the .vdb or of the pose table)");
    o->ringsOpt = sub->add_option("--rings", o->rings, "number of equal-width radial rings from the wall to the axis (default: the bed file's, else " + std::to_string(AnalysisParams().rings) + ")")
                      ->check(CLI::PositiveNumber);
    o->sliceOpt = sub->add_option("--slice", o->slice, "axial slice thickness in voxels (default: the bed file's, else " + std::to_string(AnalysisParams().sliceVoxels) + ")")
                      ->check(CLI::PositiveNumber);
    o->heightOpt = sub->add_option("--height", o->height, "packing height H in mm, or \"auto\" (default: the bed file's, else auto)");
    o->endOpt = sub->add_option("--end-exclusion", o->endExclusion,
                                "end effects cut at the base and below H for the bulk voidage, in pellet diameters d_pv (default: the bed file's, else " + formatNumber(AnalysisParams().endExclusion) + ")")
                    ->check(CLI::NonNegativeNumber);
    sub->add_option("--column-diameter", o->columnDiameter, "column inner diameter D in mm (replaces the file's metadata)")
        ->check(CLI::PositiveNumber)
        ->excludes(poses);
    sub->add_option("--column-height", o->columnHeight, "column interior height in mm (replaces the file's metadata)")
        ->check(CLI::PositiveNumber)
        ->excludes(poses);
    o->tubesOpt = sub->add_option("--tubes", o->tubes, "internal tubes \"x,y,d;x,y,d\" in mm, or \"none\" (replaces the file's metadata)")
                      ->excludes(poses);
    sub->add_option("--voxel-size", o->voxelSize,
                    "voxel edge in mm: with --poses the lattice to voxelise on (default: the bed file's grid.voxel_size); "
                    "for a .vdb only for files without voxel_size metadata")
        ->check(CLI::PositiveNumber);
    sub->add_option("--dpv", o->dpv, "volume-equivalent pellet diameter d_pv in mm (default: from the file)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--dps", o->dps, "surface-volume pellet diameter d_ps in mm (default: from the file)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--pellets", o->pellets,
                    "pose table for the orientation, tilt and hole-fill figures (default: pellets.csv next to the .vdb)")
        ->check(CLI::ExistingFile)
        ->excludes(poses);
    sub->add_option("--grid", o->grid, "name of the solid grid (default: pellet_id, then density, then the only grid)")
        ->excludes(poses);
    sub->add_option("--orientation-bins", o->bins, "bins of the orientation histograms over 0..90 degrees (default 9)")
        ->check(CLI::PositiveNumber);
    sub->add_option("-j,--threads", o->threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
    sub->add_flag("--no-report", o->noReport, "write only the csv and json files (no report.html, no pictures)");
    sub->add_flag("-q,--quiet", o->quiet, "print nothing on success");
    sub->callback([o, vdb, poses] {
        // With --poses every positional is an override: the first one lands in "bed".
        if (poses->count() && !o->vdb.empty()) {
            if (o->vdb.find('=') == std::string::npos)
                throw CLI::ValidationError("analyze", "give a bed .vdb or --poses POSES.csv --bed BED.toml, not both (" +
                                                          o->vdb + " and --poses " + o->poses + ")");
            o->overrides.insert(o->overrides.begin(), o->vdb);
            o->vdb.clear();
        }
        if (vdb->count() == 0 && poses->count() == 0)
            throw CLI::ValidationError("analyze", "give a bed .vdb or --poses POSES.csv --bed BED.toml");
        if (!o->vdb.empty()) {
            std::string path = o->vdb;
            const std::string problem = CLI::ExistingFile(path);
            if (!problem.empty() && o->vdb.find('=') != std::string::npos)
                throw CLI::ValidationError("bed", "\"" + o->vdb + "\" is an override, not a bed: give the bed .vdb first "
                                                  "(analyze BED.vdb analysis.key=value ...)");
            if (!problem.empty()) throw CLI::ValidationError("bed", problem);
        }
    });
    return [o] { return run(*o); };
}

} // namespace vdbpack::cli
