/// @file io/CompareInputs.cpp
/// @brief compareInputs(): each input of `vdbpack compare` found (folder, replicates,
/// .vdb, pose table), measured on the comparison's lattice with its parameters
/// (analyzeBed() or analyzePoses()), its replicates aggregated, and the beds compared.
#include <vdbpack/io/CompareInputs.h>

#include <vdbpack/BedVdbKeys.h>
#include <vdbpack/Error.h>
#include <vdbpack/Files.h>
#include <vdbpack/Format.h>
#include <vdbpack/io/Analyze.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/VdbFile.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace vdbpack {

namespace {

/// One measurable run of a bed: a .vdb, or a pose table with its bed file, or both (a
/// folder of `vdbpack pack`: its bed.vdb, else its pellets.csv voxelised again).
struct RunSource {
    std::string name;     ///< in messages and the report
    std::string vdb;      ///< "" for a pose table
    std::string poses;    ///< "" when there is none
    std::string bedFile;  ///< "" when there is none
};

/// An input with its runs (one, or the replicates of a `pack --replicates` folder).
struct InputBed {
    std::string input, kind;
    std::vector<RunSource> runs;
};

std::string lowerExtension(const fs::path& p)
{
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

/// The run of a .vdb, with the pose table and bed file of its folder when they are there.
RunSource vdbRun(const std::string& name, const fs::path& vdb)
{
    RunSource r;
    r.name = name;
    r.vdb = vdb.string();
    const fs::path dir = vdb.parent_path().empty() ? fs::path(".") : vdb.parent_path();
    if (fs::is_regular_file(dir / "pellets.csv")) r.poses = (dir / "pellets.csv").string();
    for (const char* bed : {"effective-bed.toml", "bed.toml"})
        if (fs::is_regular_file(dir / bed)) {
            r.bedFile = (dir / bed).string();
            break;
        }
    return r;
}

/// The seed-S folders of a `pack --replicates` folder, by seed.
std::vector<std::pair<unsigned long long, fs::path>> replicateFolders(const fs::path& dir)
{
    std::vector<std::pair<unsigned long long, fs::path>> reps;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (!e.is_directory() || n.rfind("seed-", 0) != 0 || n.size() == 5) continue;
        if (!std::all_of(n.begin() + 5, n.end(), [](unsigned char c) { return std::isdigit(c); })) continue;
        reps.emplace_back(std::strtoull(n.c_str() + 5, nullptr, 10), e.path());
    }
    std::sort(reps.begin(), reps.end());
    return reps;
}

InputBed findInput(const CompareInput& in, const std::string& defaultBedFile)
{
    InputBed b;
    b.input = in.path;
    const fs::path p(in.path);
    if (!fs::exists(p)) throw IoError(in.path + ": no such file or folder");
    if (fs::is_directory(p)) {
        if (fs::is_regular_file(p / "bed.vdb")) {
            b.kind = "folder";
            b.runs.push_back(vdbRun(in.path, p / "bed.vdb"));
            return b;
        }
        for (const auto& [seed, dir] : replicateFolders(p)) {
            if (!fs::is_regular_file(dir / "bed.vdb"))
                throw IoError(dir.string() + ": a replicate folder of " + in.path + " without bed.vdb");
            b.runs.push_back(vdbRun(dir.string(), dir / "bed.vdb"));
        }
        if (b.runs.empty())
            throw IoError(in.path + ": no bed in this folder: compare takes a folder written by `vdbpack pack` (with "
                                    "bed.vdb) or by `vdbpack pack --replicates` (with seed-S/bed.vdb)");
        b.kind = "replicates";
        return b;
    }
    const std::string ext = lowerExtension(p);
    if (ext == ".vdb") {
        b.kind = "vdb";
        b.runs.push_back(vdbRun(in.path, p));
        return b;
    }
    if (ext == ".csv") {
        b.kind = "poses";
        RunSource r;
        r.name = in.path;
        r.poses = in.path;
        r.bedFile = in.bedFile.empty() ? defaultBedFile : in.bedFile;
        if (r.bedFile.empty())
            throw IoError(in.path + ": a pose table needs a bed file for the pellet shapes, the column and the voxel size: "
                                    "give --bed BED.toml, or " + in.path + ":BED.toml");
        if (!fs::is_regular_file(r.bedFile)) throw IoError(r.bedFile + ": no such bed file (for the pose table " + in.path + ")");
        b.runs.push_back(r);
        return b;
    }
    throw IoError(in.path + ": not a bed compare can read (\"" + p.extension().string() +
                  "\"): give a folder written by `vdbpack pack`, a .vdb file, or a pose table .csv with --bed BED.toml");
}

/// The voxel size of a .vdb as its metadata (else its first grid's transform) gives it.
double vdbVoxelSize(const std::string& path)
{
    const VdbHeader hdr = readVdbHeader(path);
    if (openvdb::Metadata::Ptr m = (*hdr.metadata)[vdbkeys::VOXEL_SIZE]) {
        const double h = std::strtod(metadataText(*m).c_str(), nullptr);
        if (h > 0) return h;
    }
    for (const openvdb::GridBase::Ptr& g : hdr.grids)
        if (g->getName() == vdbkeys::PELLET_ID) return g->voxelSize()[0];
    if (hdr.grids.empty()) throw AnalysisError(path + ": no grids");
    return hdr.grids.front()->voxelSize()[0];
}

/// The lattice a run has of its own (mm).
double ownVoxelSize(const RunSource& r)
{
    if (!r.vdb.empty()) return vdbVoxelSize(r.vdb);
    return loadBedFile(r.bedFile).voxelSize;
}

bool sameVoxelSize(double a, double b) { return std::abs(a - b) <= VOXEL_SIZE_TOLERANCE * b; }

/// Measure @a run on the lattice @a h with @a params.
VoidageResult measureRun(const RunSource& run, double h, const AnalysisParams& params, int bins, std::string& measured)
{
    const std::string hText = formatNumber(h) + " mm";
    if (!run.vdb.empty()) {
        const double own = vdbVoxelSize(run.vdb);
        if (sameVoxelSize(own, h)) {
            AnalyzeOptions opt;
            opt.orientationBins = bins;
            opt.images = false;
            measured = run.vdb + ": its own " + hText + " voxels";
            return analyzeBed(run.vdb, params, opt);
        }
        if (run.poses.empty() || run.bedFile.empty())
            throw AnalysisError(run.vdb + ": its voxels are " + formatNumber(own) + " mm, the comparison's " + hText +
                                ", and it has no pellets.csv and effective-bed.toml beside it to be voxelised again: "
                                "give --voxel-size " + formatNumber(own) + " (or compare it first)");
        measured = run.poses + " voxelised at " + hText + " with the shapes of " + run.bedFile + " (its bed.vdb has " +
                   formatNumber(own) + " mm voxels)";
    } else {
        measured = run.poses + " voxelised at " + hText + " with the shapes and column of " + run.bedFile;
    }
    Bed bed = loadBedFile(run.bedFile);
    if (!sameVoxelSize(bed.voxelSize, h)) applyOverrides(bed, {"grid.voxel_size=" + formatNumber(h, 17)});
    PoseAnalyzeOptions opt;
    opt.orientationBins = bins;
    opt.images = false;
    return analyzePoses(run.poses, bed, params, opt);
}

std::string defaultLabel(size_t n)
{
    std::string s;
    for (size_t k = n + 1; k > 0; k = (k - 1) / 26) s.insert(s.begin(), char('A' + (k - 1) % 26));
    return s;
}

} // namespace

CompareInput parseCompareInput(const std::string& text)
{
    const size_t colon = text.rfind(':');
    if (colon != std::string::npos && colon > 0) {
        const fs::path table(text.substr(0, colon)), bed(text.substr(colon + 1));
        if (lowerExtension(table) == ".csv" && lowerExtension(bed) == ".toml") return {table.string(), bed.string()};
    }
    return {text, ""};
}

Comparison compareInputs(const std::vector<CompareInput>& inputs, const CompareOptions& options)
{
    if (inputs.empty()) throw AnalysisError("compare: no beds given");
    initOpenVdb();

    // Every input found before anything is measured, so that a typo costs no time.
    std::vector<InputBed> beds;
    for (const CompareInput& in : inputs) beds.push_back(findInput(in, options.bedFile));
    if (options.labels.size() > inputs.size())
        throw AnalysisError("compare: " + std::to_string(options.labels.size()) + " labels for " +
                            std::to_string(inputs.size()) + " beds");
    if (!options.outDir.empty()) checkOutputDirectory(options.outDir);

    // The lattice and the parameters: given, else the first bed's.
    const RunSource& first = beds.front().runs.front();
    double h = options.voxelSize;
    std::string rule = "--voxel-size";
    if (!(h > 0)) {
        h = ownVoxelSize(first);
        rule = "the first bed's, " + beds.front().input;
    }
    AnalysisParams params;
    if (!first.vdb.empty()) params = storedAnalysisParams(first.vdb).value_or(AnalysisParams());
    else params = loadBedFile(first.bedFile).analysis;
    for (const auto& [source, override] : options.overrides) applyAnalysisOverrides(params, {override}, source);

    // Each run measured; replicates aggregated into one bed with its spread.
    std::vector<ComparedBed> compared;
    for (size_t n = 0; n < beds.size(); ++n) {
        ComparedBed c;
        c.label = n < options.labels.size() && !options.labels[n].empty() ? options.labels[n] : defaultLabel(n);
        c.input = beds[n].input;
        c.kind = beds[n].kind;
        std::vector<VoidageResult> results;
        std::vector<std::string> names;
        std::vector<std::string> notes;
        for (const RunSource& run : beds[n].runs) {
            std::string measured;
            results.push_back(measureRun(run, h, params, options.orientationBins, measured));
            c.measured.push_back(measured);
            names.push_back(run.name);
            for (const std::string& note : results.back().notes)
                notes.push_back(beds[n].runs.size() > 1 ? run.name + ": " + note : note);
        }
        c.result = aggregateResults(results, names);
        c.result.notes.insert(c.result.notes.begin(), notes.begin(), notes.end());
        compared.push_back(std::move(c));
    }
    return compareBeds(std::move(compared), h, rule, options.orientationBins);
}

} // namespace vdbpack
