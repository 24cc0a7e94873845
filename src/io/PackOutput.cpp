/// @file io/PackOutput.cpp
#include <vdbpack/BedVdbKeys.h>
#include <vdbpack/io/PackOutput.h>

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/Version.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/VdbFile.h>
#include <vdbpack/shape/MeshShape.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <sys/resource.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace vdbpack {

namespace {

const char* statusName(PelletStatus s)
{
    switch (s) {
    case PelletStatus::Falling: return "falling";
    case PelletStatus::Mobile: return "mobile";
    case PelletStatus::AtRest: return "at_rest";
    case PelletStatus::Locked: return "locked";
    }
    return "?";
}

} // namespace

long processPeakMemoryKb()
{
    struct rusage ru {};
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

void recordProcessPeakMemory(const std::string& outDir)
{
    const std::string path = (fs::path(outDir) / "run.json").string();
    std::ifstream in(path);
    if (!in) throw IoError("cannot read '" + path + "' to record the peak memory: " + std::strerror(errno));
    nlohmann::json run = nlohmann::json::parse(in, nullptr, false);
    if (run.is_discarded() || !run.is_object())
        throw IoError("'" + path + "' is not a run.json object; cannot record the peak memory");
    const double peakMb = double(processPeakMemoryKb()) / 1024.0;
    run["peak_memory_mb"] = std::max(peakMb, run.value("peak_memory_mb", 0.0));
    writeFileAtomic(path, run.dump(2) + "\n");
}

nlohmann::json runRecord(const Bed& bed, const PackResult& res, const RunInfo& info)
{
    nlohmann::json j;
    j["vdbpack_version"] = version();
    j["openvdb_version"] = openvdbVersion();
    j["command_line"] = info.commandLine;
    j["bed_file"] = bed.sourcePath;
    j["overrides"] = info.overrides;
    j["seed"] = bed.packing.seed;
    j["mode"] = toString(bed.packing.mode);
    j["threads"] = info.threads;
    j["parameters"] = effectiveParameters(bed);
    j["feed_rate_per_100_steps"] = effectiveFeedRate(bed.packing, bed.voxelSize);
    j["stopped"] = toString(res.stopped);
    j["message"] = res.message;
    j["steps"] = res.steps;
    j["turns"] = res.turns;
    j["pellets_fed"] = res.fed;
    j["pellets_at_rest"] = res.atRest;
    j["pellets_locked"] = res.locked;
    long moving = 0;
    for (PelletStatus s : res.status) moving += (s == PelletStatus::Mobile || s == PelletStatus::Falling);
    j["pellets_moving"] = moving;
    j["bed_top_mm"] = res.bedTop;
    if (res.fillLevel > 0) j["fill_level_mm"] = res.fillLevel;
    if (bed.population.fillHeight > 0) j["feed_top_ups"] = res.topUps;
    j["rotations_tried"] = res.rotationsTried;
    j["rotations_done"] = res.rotationsDone;
    j["commit_conflicts"] = res.commitConflicts;
    j["wall_seconds"] = res.wallSeconds;
    j["cpu_seconds"] = info.cpuSeconds;
    j["steps_per_second"] = res.wallSeconds > 0 ? double(res.steps) / res.wallSeconds : 0.0;
    // The packing's own peak, and the process's peak so far (writePackOutput() samples it
    // after building the grids; recordProcessPeakMemory() after the analysis).
    j["packing_peak_memory_mb"] = double(info.peakMemoryKb) / 1024.0;
    j["peak_memory_mb"] = double(std::max(info.peakMemoryKb, processPeakMemoryKb())) / 1024.0;
    j["occupancy_memory_mb"] = double(res.occupancyBytes) / (1024.0 * 1024.0);
    j["occupancy_top_mm"] = res.occupancyTopMm;
    j["step_replays"] = res.stepReplays;
    // Mesh pellets: the mesh their poses used (MeshShape, "Resampling").
    nlohmann::json meshes = nlohmann::json::array();
    for (const PelletKind& k : bed.population.kinds) {
        const auto* mesh = dynamic_cast<const MeshShape*>(k.shape.get());
        if (!mesh) continue;
        nlohmann::json m = {{"kind", k.name},
                            {"file_triangles", mesh->triangleCount()},
                            {"pose_triangles", mesh->poseTriangleCount()},
                            {"resampled", mesh->resampled()},
                            {"vertices_welded_near", mesh->weldedNearCount()},
                            {"crossing_surfaces_united", mesh->crossingSurfaces()},
                            {"holes_closed", mesh->holesClosed()},
                            {"hole_patch_area_mm2", mesh->holePatchArea()}};
        // The body frame in the file's coordinates: file point f = c + A b for body point b.
        const Vec3d c = mesh->fileCentroid();
        const Eigen::Matrix3d a = mesh->bodyAxes();
        m["axes"] = mesh->axes() == MeshAxes::Principal ? "principal" : "file";
        m["centre_of_mass_in_file_mm"] = {c.x(), c.y(), c.z()};
        m["body_axes_in_file"] = {{"x", {a(0, 0), a(1, 0), a(2, 0)}},
                                  {"y", {a(0, 1), a(1, 1), a(2, 1)}},
                                  {"z", {a(0, 2), a(1, 2), a(2, 2)}}};
        if (mesh->resampled()) m["volume_error"] = mesh->resampleVolumeError();
        else if (!mesh->resampleNote().empty()) m["why_not_resampled"] = mesh->resampleNote();
        meshes.push_back(m);
    }
    if (!meshes.empty()) j["mesh_pellets"] = meshes;
    j["checkpoint_every_s"] = info.checkpointEverySeconds;
    j["checkpoints_written"] = info.checkpointsWritten;
    j["checkpoint_seconds"] = info.checkpointSeconds;
    if (info.resumes > 0) {
        j["resumes"] = info.resumes;
        j["resumed_from_step"] = info.resumedFromStep;
        j["wall_seconds_all_segments"] = info.wallSecondsAllSegments;
        j["resume_command_line"] = info.resumeCommandLine;
    }
    if (!info.startPoses.empty()) {
        j["start_poses"] = info.startPoses;
        j["start_pellets_nudged"] = res.startNudged;
        j["start_pellets_lifted"] = res.startLifted;
        j["start_lift_max_mm"] = res.startLiftMaxMm;
    }
    return j;
}

std::map<std::string, std::string> bedVdbMetadata(const Bed& bed)
{
    std::map<std::string, std::string> m;
    m[vdbkeys::BED_FILE] = bed.sourceText;
    m[vdbkeys::BED_FILE_PATH] = bed.sourcePath;
    m[vdbkeys::EFFECTIVE_BED] = effectiveBedToml(bed);
    m[vdbkeys::PELLET_DIAMETER_DPV_MM] = formatNumber(bed.pelletDiameter(), 17);
    // d_ps of the kind with the largest d_pv, as the analysis uses it.
    if (const PelletKind* largest = bed.population.largestKind()) m[vdbkeys::PELLET_DIAMETER_DPS_MM] = formatNumber(largest->shape->dps(), 17);
    m[vdbkeys::CONTAINER_KIND] = bed.container->kind();
    m[vdbkeys::CONTAINER_TEXT] = bed.container->describe();
    m[vdbkeys::CONTAINER_INNER_RADIUS_MM] = formatNumber(bed.container->innerRadius(), 17);
    m[vdbkeys::CONTAINER_HEIGHT_MM] = formatNumber(bed.container->height(), 17);
    nlohmann::json tubes = nlohmann::json::array();
    for (const Tube& t : bed.container->tubes()) tubes.push_back({{"x", t.x}, {"y", t.y}, {"diameter", t.diameter}});
    m[vdbkeys::CONTAINER_TUBES] = tubes.dump();
    return m;
}

void writePackOutput(const std::string& outDir, const Bed& bed, const PackResult& res, const RunInfo& info)
{
    checkOutputDirectory(outDir);
    const fs::path dir(outDir);
    // The files are written into a staging folder beside them and moved into place only
    // when every one is written: a write that fails (a full disk) leaves the folder's
    // earlier outputs as they were, all of them, not a new pellets.csv beside an old bed.vdb.
    const fs::path stage = dir / (".pack-output.tmp-" + std::to_string(long(::getpid())));
    std::error_code ec;
    fs::remove_all(stage, ec);
    if (!fs::create_directory(stage, ec) || ec)
        throw IoError("cannot write the bed into " + outDir + ": cannot create the staging folder " + stage.string() + " (" +
                      ec.message() + ")");
    std::vector<std::string> names;
    try {
        // Poses first: they are the bed; the grids are derived from them.
        writePelletsCsv((stage / "pellets.csv").string(), res.pellets);
        names.push_back("pellets.csv");

        BedVdb vdb;
        vdb.voxelSize = bed.voxelSize;
        std::vector<const VoxelSet*> solids;
        for (const VoxelSet& s : res.solids) solids.push_back(&s);
        vdb.pelletId = buildPelletIdGrid(solids, bed.voxelSize);
        vdb.container = buildObstacleGrid(*bed.container, bed.voxelSize);
        vdb.density = buildDensityGrid(*vdb.pelletId);
        vdb.metadata = bedVdbMetadata(bed);
        vdb.metadata[vdbkeys::SEED] = std::to_string(bed.packing.seed);
        vdb.metadata[vdbkeys::MODE] = toString(bed.packing.mode);
        vdb.metadata[vdbkeys::PELLET_COUNT] = std::to_string(res.pellets.size());
        vdb.metadata[vdbkeys::STOPPED] = toString(res.stopped);
        writeBedVdb((stage / "bed.vdb").string(), vdb);
        names.push_back("bed.vdb");

        nlohmann::json run = runRecord(bed, res, info);
        nlohmann::json status = nlohmann::json::array();
        for (PelletStatus s : res.status) status.push_back(statusName(s));
        run["pellet_status"] = status;
        writeFileAtomic((stage / "run.json").string(), run.dump(2) + "\n");
        names.push_back("run.json");

        // The bed file as given, and the effective one (overrides applied), to re-run it.
        if (!bed.sourceText.empty()) {
            writeFileAtomic((stage / "bed.toml").string(), bed.sourceText);
            names.push_back("bed.toml");
        }
        writeFileAtomic((stage / "effective-bed.toml").string(), effectiveBedToml(bed));
        names.push_back("effective-bed.toml");
    } catch (const Error& e) {
        fs::remove_all(stage, ec);
        // The message names the file by its final name, not the staging folder's.
        std::string why = e.what();
        const std::string staged = (stage / "").string();
        for (size_t at; (at = why.find(staged)) != std::string::npos;) why.replace(at, staged.size(), (dir / "").string());
        throw IoError(why + "; nothing was written into " + outDir + ", whose earlier files are as they were");
    } catch (...) {
        fs::remove_all(stage, ec);
        throw;
    }
    // Into place, each by a rename (atomic within the file system).
    for (const std::string& name : names) {
        fs::rename(stage / name, dir / name, ec);
        if (ec) {
            const std::string why = ec.message();
            fs::remove_all(stage, ec);
            throw IoError("cannot write " + (dir / name).string() + ": moving it into place failed (" + why + ")");
        }
    }
    fs::remove(stage, ec);
}

} // namespace vdbpack
