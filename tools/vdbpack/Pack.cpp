/// @file tools/vdbpack/Pack.cpp
/// @brief `vdbpack pack BED.toml -o OUTDIR`: pack a bed and write its output folder.
#include "Commands.h"

#include <vdbpack/Error.h>
#include <vdbpack/Files.h>
#include <vdbpack/analysis/AnalysisOutput.h>
#include <vdbpack/io/Analyze.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/Checkpoint.h>
#include <vdbpack/io/PackOutput.h>
#include <vdbpack/io/Replicates.h>
#include <vdbpack/io/StartPoses.h>
#include <vdbpack/packing/MotionModel.h>
#include <vdbpack/packing/Packer.h>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>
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
    double checkpointEvery = 300;        ///< --checkpoint-every (s; 0: off)
    long long checkpointSteps = 0;       ///< --checkpoint-steps (0: off)
    std::string resume;                  ///< --resume: the output folder to go on in
};

/// @return true when the first word of `pack` is an override (section.key=value naming no file)
bool looksLikeOverride(const std::string& word)
{
    std::error_code ec;
    return word.find('=') != std::string::npos && !std::filesystem::exists(word, ec);
}

/// The default of --checkpoint-every (s): a long run loses at most five minutes to a kill.
constexpr double DEFAULT_CHECKPOINT_SECONDS = 300;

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

/// The observer of a run: the progress line, the stop on a signal, and the checkpoints
/// (every --checkpoint-every seconds of wall time or --checkpoint-steps steps, and at a stop).
class RunObserver final : public PackObserver {
public:
    RunObserver(ProgressLine& line, std::string outDir, Checkpoint base, double everySeconds, long long everySteps)
        : mLine(line), mOutDir(std::move(outDir)), mCp(std::move(base)), mEvery(everySeconds), mEverySteps(everySteps)
    {
    }

    bool interrupted() override { return mLine.interrupted(); }
    void progress(const PackProgress& p) override { mLine.progress(p); }

    bool checkpointDue(int64_t step, bool stopping) override
    {
        if (mEvery <= 0 && mEverySteps <= 0) return false; // checkpoints off
        const auto now = std::chrono::steady_clock::now();
        const bool due = stopping || (mEverySteps > 0 && step % mEverySteps == 0) ||
                         (mEvery > 0 && std::chrono::duration<double>(now - mLast).count() >= mEvery);
        if (due) mDueAt = now; // the engine's copy of its state is part of the checkpoint's cost
        return due;
    }

    void checkpoint(int64_t step, const std::string& state) override
    {
        const auto now = std::chrono::steady_clock::now();
        mLast = now;
        Checkpoint cp = mCp; // the run's record; the state is new
        cp.step = step;
        cp.wallSeconds = mCp.wallSeconds + std::chrono::duration<double>(now - mStart).count();
        cp.checkpoints = mCp.checkpoints + mWritten + 1;
        cp.engineState = state;
        try {
            writeCheckpoint(mOutDir, cp);
            ++mWritten;
            mLastStep = step;
            mSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - mDueAt).count();
        } catch (const Error& e) {
            // The run goes on: the previous checkpoint is intact, and the bed may still be written.
            std::fprintf(stderr, "\nvdbpack: warning: checkpoint at step %lld not written: %s; the previous one is kept\n",
                         (long long)step, e.what());
        }
    }

    /// @return checkpoints this segment wrote
    int64_t written() const { return mWritten; }
    /// @return the step of the last checkpoint written, or -1
    int64_t lastStep() const { return mLastStep; }
    /// @return wall time this segment spent on its checkpoints (s): the engine's copy of
    ///         its state and the file's write
    double seconds() const { return mSeconds; }

private:
    ProgressLine& mLine;
    std::string mOutDir;
    Checkpoint mCp;
    double mEvery;
    long long mEverySteps;
    int64_t mWritten = 0, mLastStep = -1;
    double mSeconds = 0;
    std::chrono::steady_clock::time_point mStart = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point mLast = mStart;
    std::chrono::steady_clock::time_point mDueAt = mStart;
};

/// Pack one replicate into @a outDir, analyse it, and return the exit code of the run.
/// @param resume  the checkpoint to go on from (`--resume`), or null for a new run
int packOne(const Bed& bed, const std::vector<std::string>& overrides, const std::string& outDir, int threads,
            const PackCliOptions& o, const Checkpoint* resume = nullptr)
{
    checkOutputDirectory(outDir); // fail before a long run, not after it
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!resume && fs::exists(checkpointPath(outDir), ec))
        std::fprintf(stderr, "vdbpack: warning: %s holds the checkpoint of an earlier run; this new run replaces it "
                     "(to go on with that run instead: vdbpack pack --resume %s)\n", outDir.c_str(), outDir.c_str());
    // What the checkpoints record: the run as it was started.
    Checkpoint base;
    if (resume) {
        base = *resume;
        base.resumes = resume->resumes + 1;
        base.engineState.clear();
    } else {
        base.run = checkpointRun(bed, overrides, o.from, commandLine(), o.analyze, o.report);
    }
    gSignal = 0;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    ProgressLine line(o.quiet);
    RunObserver observer(line, outDir, base, o.checkpointEvery, o.checkpointSteps);
    PackOptions opt;
    opt.threads = threads;
    opt.observer = &observer;
    opt.startPellets = o.startPellets;
    if (resume) opt.resumeState = &resume->engineState;
    const std::clock_t cpu0 = std::clock();
    PackResult res = packBed(bed, opt);
    line.finish();

    RunInfo info;
    info.commandLine = resume ? resume->run.commandLine : commandLine();
    info.overrides = overrides;
    info.threads = threads;
    info.cpuSeconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    info.peakMemoryKb = processPeakMemoryKb();
    info.startPoses = resume ? resume->run.startPoses : o.from;
    info.checkpointEverySeconds = o.checkpointEvery;
    info.checkpointsWritten = base.checkpoints + observer.written();
    info.checkpointSeconds = observer.seconds();
    if (resume) {
        info.resumes = base.resumes;
        info.resumedFromStep = res.resumedFromStep;
        info.wallSecondsAllSegments = resume->wallSeconds + res.wallSeconds;
        info.resumeCommandLine = commandLine();
    }
    try {
        writePackOutput(outDir, bed, res, info);
    } catch (const IoError& e) {
        // A full disk at the end of a long run: the last checkpoint still holds most of it.
        if (observer.lastStep() < 0 && !fs::exists(checkpointPath(outDir), ec)) throw;
        throw IoError(std::string(e.what()) + "; the run's last checkpoint, " + checkpointPath(outDir) +
                      ", is kept: make room, then vdbpack pack --resume " + outDir + " goes on from it");
    }
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);

    std::printf("%s\n", res.message.c_str());
    std::printf("pellets fed %ld, at rest %ld, locked %ld; steps %lld; wall %.2f s, cpu %.2f s, packing peak memory %.1f MB\n",
                res.fed, res.atRest, res.locked, (long long)res.steps, res.wallSeconds, info.cpuSeconds,
                double(info.peakMemoryKb) / 1024.0);
    std::printf("wrote %s/{bed.vdb,pellets.csv,run.json,bed.toml,effective-bed.toml}\n", outDir.c_str());
    if (res.stopped == StopReason::Interrupted) {
        std::fprintf(stderr, "vdbpack: interrupted; the bed packed so far is in %s (run.json: \"stopped\": \"interrupted\")\n", outDir.c_str());
        if (observer.lastStep() == int64_t(res.steps))
            std::fprintf(stderr, "vdbpack: checkpoint at step %lld in %s; go on with: vdbpack pack --resume %s\n",
                         (long long)res.steps, checkpointPath(outDir).c_str(), outDir.c_str());
        else if (fs::exists(checkpointPath(outDir), ec))
            std::fprintf(stderr, "vdbpack: no checkpoint written at the stop; the last one, %s, resumes an earlier step: "
                         "vdbpack pack --resume %s\n", checkpointPath(outDir).c_str(), outDir.c_str());
        return EXIT_INTERRUPTED;
    }
    // The run has ended: its checkpoint has nothing left to resume.
    fs::remove(checkpointPath(outDir), ec);
    if (o.analyze && !res.pellets.empty()) {
        // The same analysis as `vdbpack analyze`, with the bed file's [analysis] defaults.
        AnalyzeOptions ao;
        ao.images = o.report; // --no-report: no report.html, so no pictures either
        ao.bed = &bed;        // its shapes: the bed text stored in bed.vdb opens no mesh outside the folder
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

/// The average of the replicates in @a dirs, into @a outDir (pack --replicates).
void averageReplicates(const std::vector<std::string>& dirs, const std::string& outDir, const PackCliOptions& o)
{
    if (!o.analyze) return;
    WriteOptions w;
    w.commandLine = commandLine();
    w.report = o.report;
    const AggregateResult agg = aggregateRuns(dirs, outDir, w);
    for (const RunFigure& f : agg.figures)
        if (f.key == "/bulk_voidage")
            std::printf("bulk voidage over %d replicates: %.4f +- %.4f (stdev across replicates)\n", f.count, f.mean, f.stdev);
    std::printf("wrote %s/{radial.csv,axial.csv,summary.json%s} (mean of the replicates)\n", outDir.c_str(),
                o.report ? ",report.html" : "");
}

/// A replicate's folder without a checkpoint: the run it holds. Its effective-bed.toml
/// (the bed file, overrides and seed) must be the replicate's, else the folder holds
/// another run and is refused, naming it. A run of that bed that finished ("stopped" other
/// than "interrupted" in run.json) with every file it writes (the analysis's too when it is
/// asked for) is kept.
/// @return the kept run's exit code, or -1 when there is nothing to keep (the replicate is
///         then packed from the start)
int finishedRunCode(const Replicate& rep, const PackCliOptions& o)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    const std::string effective = rep.dir + "/effective-bed.toml";
    if (!fs::is_regular_file(effective, ec)) return -1;
    // Its keys, not its comment lines (they name the version and the bed file's path as given).
    auto keys = [](const std::string& text) {
        std::string out, line;
        std::istringstream is(text);
        while (std::getline(is, line))
            if (line.empty() || line[0] != '#') out += line + "\n";
        return out;
    };
    if (keys(readFile(effective)) != keys(effectiveBedToml(rep.bed)))
        throw Error("cannot resume " + rep.dir + ": it holds another run (its effective-bed.toml is not this command's bed "
                    "file with these overrides and seed " + std::to_string(rep.bed.packing.seed) +
                    "); give the first command's bed file, overrides and --replicates, or pack into another folder");
    std::vector<std::string> files = {"bed.vdb", "pellets.csv", "run.json"};
    if (o.analyze) files.insert(files.end(), {"summary.json", "radial.csv", "axial.csv"});
    if (o.analyze && o.report) files.push_back("report.html");
    for (const std::string& f : files)
        if (!fs::is_regular_file(rep.dir + "/" + f, ec)) return -1;
    try {
        const std::string stopped = nlohmann::json::parse(readFile(rep.dir + "/run.json")).at("stopped").get<std::string>();
        if (stopped == "complete") return EXIT_OK;
        if (stopped == "feed_blocked") return EXIT_FEED_BLOCKED;
        if (stopped == "max_steps") return EXIT_NOT_SETTLED;
    } catch (const std::exception&) { // a damaged run.json: the replicate is packed again
    }
    return -1;
}

/// `pack BED --replicates N --resume OUT`: the replicates of `pack BED --replicates N -o OUT`
/// after a stop. Each replicate's folder goes on from its checkpoint (checked as for one
/// run), one that holds its finished run is kept (finishedRunCode()), one without either
/// (never started, or stopped before its first checkpoint) is packed; then their average,
/// as --replicates writes it: the very folders and average the uninterrupted command writes.
int resumeReplicates(PackCliOptions& o, const std::vector<std::string>& overrides)
{
    namespace fs = std::filesystem;
    if (o.bedFile.empty())
        throw Error("--resume " + o.resume + " with --replicates " + std::to_string(o.replicates) +
                    " needs the bed file of the run: vdbpack pack BED.toml --replicates " + std::to_string(o.replicates) +
                    " --resume " + o.resume);
    if (!o.from.empty()) throw Error("--resume with --replicates takes no --from (pack --replicates starts from no poses)");
    std::error_code ec;
    if (!fs::is_directory(o.resume, ec))
        throw Error("cannot resume " + o.resume + ": no such folder (pack --replicates " + std::to_string(o.replicates) +
                    " writes one folder per seed there)");
    Bed bed = loadBedFile(o.bedFile);
    applyOverrides(bed, overrides);
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    const std::vector<Replicate> reps = replicates(bed, overrides, o.resume, o.replicates);
    std::vector<std::string> dirs;
    int worst = EXIT_OK;
    for (size_t n = 0; n < reps.size(); ++n) {
        const Replicate& rep = reps[n];
        const unsigned long long seed = rep.bed.packing.seed;
        int code = -1;
        if (fs::exists(checkpointPath(rep.dir), ec)) {
            const Checkpoint cp = readCheckpoint(rep.dir);
            checkCheckpointMatches(cp, checkpointRun(rep.bed, rep.overrides, "", commandLine(), o.analyze, o.report),
                                   checkpointPath(rep.dir));
            std::fprintf(stderr, "vdbpack: replicate %zu of %zu, seed %llu: resuming %s from step %lld\n", n + 1, reps.size(),
                         seed, rep.dir.c_str(), (long long)cp.step);
            code = packOne(rep.bed, rep.overrides, rep.dir, threads, o, &cp);
        } else if ((code = finishedRunCode(rep, o)) >= 0) {
            std::fprintf(stderr, "vdbpack: replicate %zu of %zu, seed %llu: finished in %s, kept\n", n + 1, reps.size(), seed,
                         rep.dir.c_str());
        } else {
            std::fprintf(stderr, "vdbpack: replicate %zu of %zu, seed %llu -> %s (no checkpoint and no finished run there: "
                         "packed from the start)\n", n + 1, reps.size(), seed, rep.dir.c_str());
            code = packOne(rep.bed, rep.overrides, rep.dir, threads, o);
        }
        if (code == EXIT_INTERRUPTED) return code;
        worst = std::max(worst, code);
        dirs.push_back(rep.dir);
    }
    averageReplicates(dirs, o.resume, o);
    return worst;
}

/// `pack --resume OUT`: the run of OUT's checkpoint, checked against what the command
/// line gives (a bed file, overrides, --from: each must be the checkpoint's), and resumed.
int resumeRun(PackCliOptions& o, const std::vector<std::string>& given)
{
    namespace fs = std::filesystem;
    if (!o.outDir.empty() && fs::path(o.outDir).lexically_normal() != fs::path(o.resume).lexically_normal())
        throw Error("--resume " + o.resume + " goes on in its own folder; leave out -o " + o.outDir);
    if (o.replicates > 1) return resumeReplicates(o, given);
    const Checkpoint cp = readCheckpoint(o.resume);
    const std::string path = checkpointPath(o.resume);
    // The bed file: the one named now, else the checkpoint's (as named, or absolute).
    std::error_code ec;
    std::string bedFile = o.bedFile;
    if (bedFile.empty()) bedFile = fs::exists(cp.run.bedFile, ec) ? cp.run.bedFile : cp.run.bedFileAbsolute;
    if (!fs::exists(bedFile, ec))
        throw Error("cannot resume from " + path + ": its bed file " + cp.run.bedFile + " is not found (nor " +
                    cp.run.bedFileAbsolute + "); name it: vdbpack pack BED.toml --resume " + o.resume);
    const std::vector<std::string> overrides = given.empty() ? cp.run.overrides : given;
    const std::string from = o.from.empty() ? cp.run.startPoses : o.from;
    if (!from.empty() && !fs::exists(from, ec))
        throw Error("cannot resume from " + path + ": its start poses " + from + " are not found");
    Bed bed = loadBedFile(bedFile);
    applyOverrides(bed, overrides);
    checkCheckpointMatches(cp, checkpointRun(bed, overrides, from, commandLine(), o.analyze, o.report), path);
    o.analyze = o.analyze && cp.run.analyze;
    o.report = o.report && cp.run.report;
    o.from = from;
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    std::fprintf(stderr, "vdbpack: resuming %s from step %lld (checkpoint %s; resumed %d time%s before)\n", o.resume.c_str(),
                 (long long)cp.step, path.c_str(), cp.resumes, cp.resumes == 1 ? "" : "s");
    return packOne(bed, overrides, o.resume, threads, o, &cp);
}

int run(PackCliOptions& o)
{
    if (looksLikeOverride(o.bedFile)) {
        o.overrides.insert(o.overrides.begin(), o.bedFile);
        o.bedFile.clear();
    }
    std::vector<std::string> overrides = o.overrides;
    if (o.seed >= 0) overrides.push_back("packing.seed=" + std::to_string(o.seed));
    if (!o.mode.empty()) overrides.push_back("packing.mode=" + o.mode);
    if (!o.resume.empty()) return resumeRun(o, overrides);
    if (o.bedFile.empty() || o.outDir.empty()) {
        std::fprintf(stderr, "vdbpack: error: pack needs %s: vdbpack pack BED.toml -o OUTDIR, or vdbpack pack --resume OUTDIR\n",
                     o.bedFile.empty() ? "a bed file" : "an output folder (-o OUTDIR)");
        return EXIT_USAGE;
    }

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
    averageReplicates(dirs, o.outDir, o);
    return worst;
}

} // namespace

Runner addPackCommand(CLI::App& app)
{
    auto o = std::make_shared<PackCliOptions>();
    CLI::App* sub = app.add_subcommand("pack", "Pack a bed: pour its pellets into its container and write the bed");
    // With --resume the bed file may be left out, and an override then comes first: a
    // first word with '=' that names no file is taken as one (run()).
    sub->add_option("bed", o->bedFile, "bed file (TOML), see docs/bed-file.md (with --resume: optional, checked)")
        ->check([](const std::string& s) {
            return looksLikeOverride(s) ? std::string() : CLI::ExistingFile(s);
        });
    sub->add_option("-o,--output", o->outDir, "output folder (created if needed)");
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
    sub->add_option("--checkpoint-every", o->checkpointEvery,
                    "write OUTDIR/checkpoint.vdbpack every this many seconds of wall time, and at SIGINT/SIGTERM "
                    "(0: no checkpoints)")
        ->check(CLI::NonNegativeNumber)
        ->default_val(DEFAULT_CHECKPOINT_SECONDS);
    sub->add_option("--checkpoint-steps", o->checkpointSteps, "also write a checkpoint every this many steps (0: not by steps)")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--resume", o->resume,
                    "go on with the run whose checkpoint is in this output folder; it ends with the bed the run would "
                    "have packed uninterrupted (a bed file, overrides or --from given too must be the checkpoint's); "
                    "with the bed file and --replicates N: finish the replicates in their folders and average them");
    sub->add_flag("!--no-analysis", o->analyze, "skip the voidage analysis at the end");
    sub->add_flag("!--no-report", o->report, "analyse, but write no report.html or pictures");
    sub->add_option("overrides", o->overrides, "bed-file overrides section.key=value, e.g. packing.rebound_probability=0.3");
    sub->footer("Exit codes: 0 packed; 1 error; 2 bad command line; 3 feeding blocked (container full); "
                "4 max_steps reached before the bed settled; 130 interrupted. In cases 3, 4 and 130 the bed packed so far "
                "is written; at 130 also a checkpoint, unless --checkpoint-every 0.");
    return [o] { return run(*o); };
}

} // namespace vdbpack::cli
