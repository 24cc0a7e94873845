/// @file tools/vdbpack/Pack.cpp
/// @brief `vdbpack pack BED.toml -o OUTDIR`: pack a bed and write its output folder.
#include "Commands.h"

#include <vdbpack/Error.h>
#include <vdbpack/analysis/AnalysisOutput.h>
#include <vdbpack/io/Analyze.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PackOutput.h>
#include <vdbpack/io/Replicates.h>
#include <vdbpack/io/StartPoses.h>
#include <vdbpack/packing/MotionModel.h>
#include <vdbpack/packing/Packer.h>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <unistd.h>

namespace vdbpack::cli {

namespace {

std::atomic<int> gSignal{0};

extern "C" void onSignal(int sig)
{
    gSignal = sig;
    // A second signal ends the program at once.
    std::signal(sig, SIG_DFL);
}

struct PackCliOptions {
    std::string bedFile;
    std::string outDir;
    long long seed = -1;
    int threads = 0;
    std::string mode;
    bool quiet = false;
    int replicates = 1;
    bool analyze = true;
    bool report = true;
    std::string from;                    ///< --from: the pose table the run starts from
    std::vector<StartPellet> startPellets; ///< its pellets (run())
    std::vector<std::string> overrides;
};

/// The progress line on stderr: rewritten in place on a terminal, a plain line every few
/// seconds otherwise.
class ProgressLine final : public PackObserver {
public:
    explicit ProgressLine(bool quiet) : mQuiet(quiet), mTty(::isatty(STDERR_FILENO) != 0) {}

    bool interrupted() override { return gSignal != 0; }

    void progress(const PackProgress& p) override
    {
        if (mQuiet) return;
        const auto now = std::chrono::steady_clock::now();
        const double since = std::chrono::duration<double>(now - mLast).count();
        if (since < (mTty ? 0.25 : 5.0)) return;
        mLast = now;
        const double elapsed = std::chrono::duration<double>(now - mStart).count();
        char eta[64] = "?";
        double done = 0;
        if (p.target > 0) done = double(p.locked + p.atRest) / double(p.target);
        else if (p.fillHeight > 0) done = std::min(1.0, p.fillLevel / p.fillHeight);
        if (done > 0.02) std::snprintf(eta, sizeof eta, "%.0f s", elapsed * (1.0 - done) / done);
        char target[32];
        if (p.target > 0) std::snprintf(target, sizeof target, "%ld", p.target);
        else std::snprintf(target, sizeof target, "to %.1f mm", p.fillHeight);
        char level[48] = "";
        if (p.fillHeight > 0) std::snprintf(level, sizeof level, "  fill level %.1f mm", p.fillLevel);
        char line[320];
        std::snprintf(line, sizeof line,
                      "fed %ld/%s  at rest %ld  locked %ld  step %lld  %.0f steps/s  bed top %.1f mm%s  left ~%s",
                      p.fed, target, p.atRest, p.locked, (long long)p.step, elapsed > 0 ? double(p.step) / elapsed : 0.0,
                      p.bedTop, level, eta);
        if (mTty) std::fprintf(stderr, "\r\033[K%s", line);
        else std::fprintf(stderr, "%s\n", line);
        std::fflush(stderr);
        mPrinted = true;
    }

    void finish()
    {
        if (mTty && mPrinted && !mQuiet) std::fprintf(stderr, "\n");
    }

private:
    bool mQuiet, mTty;
    bool mPrinted = false;
    std::chrono::steady_clock::time_point mStart = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point mLast = mStart;
};

/// Pack one replicate into @a outDir, analyse it, and return the exit code of the run.
int packOne(const Bed& bed, const std::vector<std::string>& overrides, const std::string& outDir, int threads,
            const PackCliOptions& o)
{
    checkOutputDirectory(outDir); // fail before a long run, not after it
    gSignal = 0;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    ProgressLine line(o.quiet);
    PackOptions opt;
    opt.threads = threads;
    opt.observer = &line;
    opt.startPellets = o.startPellets;
    const std::clock_t cpu0 = std::clock();
    PackResult res = packBed(bed, opt);
    line.finish();

    RunInfo info;
    info.commandLine = commandLine();
    info.overrides = overrides;
    info.threads = threads;
    info.cpuSeconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    info.peakMemoryKb = processPeakMemoryKb();
    info.startPoses = o.from;
    writePackOutput(outDir, bed, res, info);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);

    std::printf("%s\n", res.message.c_str());
    std::printf("pellets fed %ld, at rest %ld, locked %ld; steps %lld; wall %.2f s, cpu %.2f s, packing peak memory %.1f MB\n",
                res.fed, res.atRest, res.locked, (long long)res.steps, res.wallSeconds, info.cpuSeconds,
                double(info.peakMemoryKb) / 1024.0);
    std::printf("wrote %s/{bed.vdb,pellets.csv,run.json,bed.toml,effective-bed.toml}\n", outDir.c_str());
    if (res.stopped == StopReason::Interrupted) {
        std::fprintf(stderr, "vdbpack: interrupted; the bed packed so far is in %s (run.json: \"stopped\": \"interrupted\")\n", outDir.c_str());
        return EXIT_INTERRUPTED;
    }
    if (o.analyze && !res.pellets.empty()) {
        // The same analysis as `vdbpack analyze`, with the bed file's [analysis] defaults.
        AnalyzeOptions ao;
        ao.images = o.report; // --no-report: no report.html, so no pictures either
        const VoidageResult r = analyzeBed(outDir + "/bed.vdb", bed.analysis, ao);
        WriteOptions w;
        w.commandLine = commandLine();
        w.report = o.report;
        writeAnalysis(outDir, r, w);
        std::fputs(bulkFiguresText(r).c_str(), stdout);
        std::printf("wrote %s/{radial.csv,axial.csv,summary.json%s}\n", outDir.c_str(), o.report ? ",report.html" : "");
        // run.json's peak is the whole process's, the analysis included.
        recordProcessPeakMemory(outDir);
    }
    std::printf("peak memory of the process %.1f MB (run.json: peak_memory_mb)\n", double(processPeakMemoryKb()) / 1024.0);
    if (res.stopped == StopReason::FeedBlocked) {
        std::fprintf(stderr, "vdbpack: error: %s\n", res.message.c_str());
        return EXIT_FEED_BLOCKED;
    }
    if (res.stopped == StopReason::MaxSteps) {
        std::fprintf(stderr, "vdbpack: warning: %s\n", res.message.c_str());
        return EXIT_NOT_SETTLED;
    }
    return EXIT_OK;
}

int run(PackCliOptions& o)
{
    std::vector<std::string> overrides = o.overrides;
    if (o.seed >= 0) overrides.push_back("packing.seed=" + std::to_string(o.seed));
    if (!o.mode.empty()) overrides.push_back("packing.mode=" + o.mode);

    Bed bed = loadBedFile(o.bedFile);
    applyOverrides(bed, overrides);
    for (const std::string& w : meshUnitWarnings(bed)) std::fprintf(stderr, "vdbpack: warning: %s\n", w.c_str());
    // A given bed to settle: its pellets are the run's, nothing more is fed.
    if (!o.from.empty()) o.startPellets = startFromPoses(o.from, bed);
    checkOutputDirectory(o.outDir);

    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    if (o.replicates <= 1) return packOne(bed, overrides, o.outDir, threads, o);

    // Replicates (replicates()): seeds seed .. seed + n - 1, each in its own folder, one
    // after another with all threads, then the average of their profiles in OUTDIR.
    std::vector<std::string> dirs;
    int worst = EXIT_OK;
    const std::vector<Replicate> reps = replicates(bed, overrides, o.outDir, o.replicates);
    for (size_t n = 0; n < reps.size(); ++n) {
        const Replicate& rep = reps[n];
        std::fprintf(stderr, "vdbpack: replicate %zu of %zu, seed %llu -> %s\n", n + 1, reps.size(),
                     (unsigned long long)rep.bed.packing.seed, rep.dir.c_str());
        const int code = packOne(rep.bed, rep.overrides, rep.dir, threads, o);
        if (code == EXIT_INTERRUPTED) return code;
        worst = std::max(worst, code);
        dirs.push_back(rep.dir);
    }
    if (o.analyze) {
        WriteOptions w;
        w.commandLine = commandLine();
        w.report = o.report;
        const AggregateResult agg = aggregateRuns(dirs, o.outDir, w);
        for (const RunFigure& f : agg.figures)
            if (f.key == "/bulk_voidage")
                std::printf("bulk voidage over %d replicates: %.4f +- %.4f (stdev across replicates)\n", f.count, f.mean, f.stdev);
        std::printf("wrote %s/{radial.csv,axial.csv,summary.json%s} (mean of the replicates)\n", o.outDir.c_str(),
                    o.report ? ",report.html" : "");
    }
    return worst;
}

} // namespace

Runner addPackCommand(CLI::App& app)
{
    auto o = std::make_shared<PackCliOptions>();
    CLI::App* sub = app.add_subcommand("pack", "Pack a bed: pour its pellets into its container and write the bed");
    sub->add_option("bed", o->bedFile, "bed file (TOML), see docs/bed-file.md")->required()->check(CLI::ExistingFile);
    sub->add_option("-o,--output", o->outDir, "output folder (created if needed)")->required();
    sub->add_option("--seed", o->seed, "random seed (overrides packing.seed)")->check(CLI::NonNegativeNumber);
    sub->add_option("--threads", o->threads, "worker threads (default: all cores); the bed does not depend on it")
        ->check(CLI::PositiveNumber);
    std::vector<std::string> modes; // from the motion-model table, the one place a model is named
    for (const MotionModelInfo& m : motionModels()) modes.push_back(m.name);
    sub->add_option("--mode", o->mode, "motion model (overrides packing.mode)")->check(CLI::IsMember(modes));
    sub->add_flag("-q,--quiet", o->quiet, "no progress line");
    sub->add_option("--replicates", o->replicates,
                    "pack seeds seed .. seed+N-1 into OUTDIR/seed-S and average their profiles in OUTDIR")
        ->check(CLI::PositiveNumber);
    sub->add_option("--from", o->from,
                    "start from the bed of this pose table (pellets.csv, or id,x_mm,y_mm,z_mm,qw,qx,qy,qz from another tool) "
                    "and settle it: its pellets are the run's and nothing more is fed; a pellet whose voxels overlap a "
                    "neighbour's is moved to the nearest free place within 1 mm")
        ->check(CLI::ExistingFile);
    sub->add_flag("!--no-analysis", o->analyze, "skip the voidage analysis at the end");
    sub->add_flag("!--no-report", o->report, "analyse, but write no report.html or pictures");
    sub->add_option("overrides", o->overrides, "bed-file overrides section.key=value, e.g. packing.rebound_probability=0.3");
    sub->footer("Exit codes: 0 packed; 1 error; 2 bad command line; 3 feeding blocked (container full); "
                "4 max_steps reached before the bed settled; 130 interrupted. In cases 3, 4 and 130 the bed packed so far "
                "is written.");
    return [o] { return run(*o); };
}

} // namespace vdbpack::cli
