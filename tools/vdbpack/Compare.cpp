/// @file tools/vdbpack/Compare.cpp
/// @brief `vdbpack compare A B [C ...] -o OUTDIR`: beds (pack folders, replicate folders,
/// .vdb files, pose tables with a bed file) measured the same way and reported side by
/// side in compare.html and summary.json.
#include "Commands.h"

#include <vdbpack/Format.h>
#include <vdbpack/analysis/Compare.h>
#include <vdbpack/io/CompareInputs.h>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <memory>

namespace vdbpack::cli {

namespace {

struct CompareCliOptions {
    std::vector<std::string> args;  ///< beds, then analysis.key=value overrides
    std::string outDir, bedFile, height;
    std::string labels;  ///< comma-separated (one argument, so that the beds after it stay beds)
    double voxelSize = 0, endExclusion = 1.0;
    int rings = 50, slice = 5, bins = 9, threads = 0;
    bool noReport = false, quiet = false;
    CLI::Option *ringsOpt = nullptr, *sliceOpt = nullptr, *heightOpt = nullptr, *endOpt = nullptr;
};

/// An [analysis] override analysis.key=value rather than a bed.
bool isOverride(const std::string& arg) { return arg.rfind("analysis.", 0) == 0 && arg.find('=') != std::string::npos; }

int run(const CompareCliOptions& o)
{
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));

    // Positionals: the beds, and analysis.key=value overrides (as `analyze` takes them).
    std::vector<CompareInput> inputs;
    CompareOptions opt;
    for (const std::string& a : o.args) {
        if (isOverride(a)) opt.overrides.emplace_back("vdbpack compare", a);
        else inputs.push_back(parseCompareInput(a));
    }
    const struct {
        CLI::Option* given;
        const char* key;
        std::string value;
    } shorthands[] = {{o.ringsOpt, "rings", std::to_string(o.rings)},
                      {o.sliceOpt, "slice", std::to_string(o.slice)},
                      {o.heightOpt, "height", o.height},
                      {o.endOpt, "end_exclusion", formatNumber(o.endExclusion, 17)}};
    // The shorthands first, the explicit overrides after them (as for analyze).
    std::vector<std::pair<std::string, std::string>> overrides;
    for (const auto& s : shorthands)
        if (s.given->count()) overrides.emplace_back(s.given->get_name(), std::string("analysis.") + s.key + "=" + s.value);
    overrides.insert(overrides.end(), opt.overrides.begin(), opt.overrides.end());
    opt.overrides = overrides;
    opt.voxelSize = o.voxelSize;
    opt.bedFile = o.bedFile;
    opt.orientationBins = o.bins;
    for (size_t a = 0; !o.labels.empty();) {
        const size_t b = o.labels.find(',', a);
        opt.labels.push_back(o.labels.substr(a, b == std::string::npos ? std::string::npos : b - a));
        if (b == std::string::npos) break;
        a = b + 1;
    }

    opt.outDir = o.outDir;
    const Comparison c = compareInputs(inputs, opt);
    WriteOptions wo;
    wo.commandLine = commandLine();
    wo.report = !o.noReport;
    const std::vector<std::string> written = writeComparison(o.outDir, c, wo);
    if (!o.quiet) {
        std::printf("%s", comparisonText(c).c_str());
        for (const std::string& n : c.notes) std::printf("note: %s\n", n.c_str());
        std::printf("wrote");
        for (const std::string& p : written) std::printf(" %s", p.c_str());
        std::printf("\n");
    }
    return EXIT_OK;
}

} // namespace

Runner addCompareCommand(CLI::App& app)
{
    auto o = std::make_shared<CompareCliOptions>();
    CLI::App* sub = app.add_subcommand(
        "compare", "Measure several beds the same way and report them side by side, each against the first (compare.html, summary.json)");
    sub->add_option("beds", o->args,
                    "beds: folders written by `vdbpack pack` (a --replicates folder counts as one bed with its spread), "
                    ".vdb files, or pose tables POSES.csv (with --bed, or as POSES.csv:BED.toml); then optional "
                    "analysis.key=value overrides")
        ->required();
    sub->add_option("-o,--out", o->outDir, "output folder")->required();
    sub->add_option("--bed", o->bedFile, "bed file (TOML) of the pose tables given without their own: shapes, column, voxel size")
        ->check(CLI::ExistingFile);
    sub->add_option("--voxel-size", o->voxelSize,
                    "measure every bed on this lattice, in mm (default: the first bed's); beds on another one are "
                    "voxelised again from their poses")
        ->check(CLI::PositiveNumber);
    sub->add_option("--labels", o->labels, "names of the beds in the tables and plots, comma-separated (default A,B,C,...)");
    o->ringsOpt = sub->add_option("--rings", o->rings, "radial rings from the wall to the axis (default: the first bed's [analysis], else 50)")
                      ->check(CLI::PositiveNumber);
    o->sliceOpt = sub->add_option("--slice", o->slice, "axial slice thickness in voxels (default: the first bed's, else 5)")
                      ->check(CLI::PositiveNumber);
    o->heightOpt = sub->add_option("--height", o->height, "packing height H in mm for every bed, or \"auto\": each bed's own (default: the first bed's, else auto)");
    o->endOpt = sub->add_option("--end-exclusion", o->endExclusion, "end effects cut for the bulk figures, in d_pv (default: the first bed's, else 1)")
                    ->check(CLI::NonNegativeNumber);
    sub->add_option("--orientation-bins", o->bins, "bins of the tilt histograms over 0..90 degrees (default 9)")
        ->check(CLI::PositiveNumber);
    sub->add_option("-j,--threads", o->threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
    sub->add_flag("--no-report", o->noReport, "write only summary.json (no compare.html)");
    sub->add_flag("-q,--quiet", o->quiet, "print nothing on success");
    sub->callback([o] {
        for (const std::string& a : o->args)
            if (!isOverride(a)) return;
        throw CLI::ValidationError("compare", "give at least one bed (the arguments are all analysis.key=value overrides)");
    });
    return [o] { return run(*o); };
}

} // namespace vdbpack::cli
