/// @file tools/vdbpack/Export.cpp
/// @brief `vdbpack export BED_DIR|BED.vdb -o FILE [--what pellets|fluid] [--contacts ...]`:
/// the surface of a packed bed, or of its fluid region, as STL, OBJ or PLY (docs/cli.md).
#include "Commands.h"

#include <vdbpack/Error.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/SurfaceExport.h>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace vdbpack::cli {

namespace {

namespace fs = std::filesystem;

struct ExportCliOptions {
    std::string input, out, what = "pellets", contacts = "none", bedFile, poses, reportJson;
    ExportOptions opt;
    int threads = 0;
    bool quiet = false;
};

/// The bed file and the pose table of @a input (a bed folder or a .vdb in one), unless
/// given explicitly.
void locateInputs(const ExportCliOptions& o, std::string& bedFile, std::string& poses)
{
    bedFile = o.bedFile;
    poses = o.poses;
    if (!o.input.empty()) {
        const fs::path in(o.input);
        const fs::path dir = fs::is_directory(in) ? in : in.parent_path().empty() ? fs::path(".") : in.parent_path();
        if (poses.empty()) {
            poses = (dir / "pellets.csv").string();
            if (!fs::exists(poses))
                throw IoError(o.input + ": no pellets.csv in " + dir.string() +
                              ": give the folder `vdbpack pack` wrote, or --poses FILE --bed FILE");
        }
        if (bedFile.empty()) {
            for (const char* name : {"effective-bed.toml", "bed.toml"})
                if (fs::exists(dir / name)) {
                    bedFile = (dir / name).string();
                    break;
                }
            if (bedFile.empty())
                throw IoError(o.input + ": no effective-bed.toml or bed.toml in " + dir.string() + ": give the bed file with --bed FILE");
        }
    }
    if (poses.empty() || bedFile.empty()) throw ExportError("give a bed folder (or its .vdb), or --poses FILE with --bed FILE");
}

int run(ExportCliOptions o)
{
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    const auto start = std::chrono::steady_clock::now();

    std::string bedFile, posesFile;
    locateInputs(o, bedFile, posesFile);
    const Bed bed = loadBedFile(bedFile);
    const PoseTable table = readPoseTable(posesFile);
    // Rows without a kind are of the bed's only kind (exportSurface()); with several kinds
    // the table must name them.
    const std::vector<PelletRecord>& pellets = table.pellets;
    if (!table.hasKind && bed.population.kinds.size() > 1)
        throw ExportError(posesFile + ": the bed file " + bedFile + " has " + std::to_string(bed.population.kinds.size()) +
                          " pellet kinds, so every row needs a kind column");

    o.opt.what = o.what == "fluid" ? ExportWhat::Fluid : ExportWhat::Pellets;
    o.opt.contacts = o.contacts == "bridges" ? ContactTreatment::Bridges
                     : o.contacts == "gaps"  ? ContactTreatment::Gaps
                     : o.contacts == "shrink" ? ContactTreatment::Shrink
                                              : ContactTreatment::None;
    // Fail on an unwritable destination before the work, not after it.
    const fs::path outDir = fs::path(o.out).parent_path().empty() ? fs::path(".") : fs::path(o.out).parent_path();
    if (!fs::is_directory(outDir)) throw IoError("cannot write " + o.out + ": the folder " + outDir.string() + " does not exist");
    if (fs::is_directory(o.out)) throw IoError("cannot write " + o.out + ": it is a folder; give a file name ending in .stl, .obj or .ply");
    checkMeshPath(o.out, o.opt.what == ExportWhat::Fluid);

    ExportReport rep;
    const PartMesh mesh = exportSurface(bed, pellets, o.opt, rep);
    const MeshCheck check = checkMesh(mesh);
    writePartMesh(o.out, mesh);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    nlohmann::json j;
    j["output"] = o.out;
    j["bed_file"] = bedFile;
    j["poses"] = posesFile;
    j["command_line"] = commandLine();
    j["what"] = o.what;
    j["contacts"] = o.contacts;
    j["voxel_size_mm"] = rep.voxelSize;
    j["pellets"] = pellets.size();
    j["contacts_pellet_pellet"] = rep.pelletPelletContacts;
    j["contacts_pellet_container"] = rep.pelletWallContacts;
    j["bridges"] = rep.bridges;
    j["pellet_volume_mm3"] = rep.pelletVolume;
    j["solid_volume_untreated_mm3"] = rep.solidVolumeUntreated;
    j["solid_volume_treated_mm3"] = rep.solidVolumeTreated;
    j["solid_volume_change_mm3"] = rep.solidVolumeTreated - rep.solidVolumeUntreated;
    if (o.opt.what == ExportWhat::Fluid) {
        j["z0_mm"] = rep.z0;
        j["z1_mm"] = rep.z1;
        j["region_volume_mm3"] = rep.regionVolume;
        j["fluid_volume_mm3"] = rep.fluidVolume;
        j["region_voidage"] = rep.regionVolume > 0 ? rep.fluidVolume / rep.regionVolume : 0.0;
    }
    j["mesh_volume_mm3"] = rep.meshVolume;
    j["triangles"] = rep.triangles;
    nlohmann::json parts = nlohmann::json::object();
    for (const PartMesh::Part& p : mesh.parts) parts[p.name] = p.triangles.size();
    j["parts"] = parts;
    j["degenerate_triangles_dropped"] = rep.weldedTriangles;
    j["closed"] = check.closed();
    j["boundary_edges"] = check.boundaryEdges;
    j["non_manifold_edges"] = check.nonManifoldEdges;
    j["seconds"] = seconds;
    j["notes"] = rep.notes;
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& [name, sec] : rep.stageSeconds) stages[name] = sec;
    j["stage_seconds"] = stages;
    if (!o.reportJson.empty()) writeFileAtomic(o.reportJson, j.dump(2) + "\n");

    if (!o.quiet) {
        std::printf("export: %zu pellets at %.4g mm voxels; contacts: %ld pellet-pellet, %ld pellet-container (tolerance %s)\n",
                    pellets.size(), rep.voxelSize, rep.pelletPelletContacts, rep.pelletWallContacts,
                    o.opt.tolerance > 0 ? "given" : "the packing voxel");
        std::printf("solid volume: pellets %.6g mm^3, united %.6g mm^3, after %s %.6g mm^3 (%+.3f %%)\n", rep.pelletVolume,
                    rep.solidVolumeUntreated, o.contacts.c_str(), rep.solidVolumeTreated,
                    100.0 * (rep.solidVolumeTreated - rep.solidVolumeUntreated) / rep.solidVolumeUntreated);
        if (o.opt.what == ExportWhat::Fluid)
            std::printf("fluid region z %.4g..%.4g mm: %.6g mm^3 of %.6g mm^3 (voidage %.4f)\n", rep.z0, rep.z1, rep.fluidVolume,
                        rep.regionVolume, rep.fluidVolume / rep.regionVolume);
        std::printf("mesh: %zu triangles,", rep.triangles);
        for (const PartMesh::Part& p : mesh.parts) std::printf(" %s %zu", p.name.c_str(), p.triangles.size());
        std::printf("; %s\n", check.closed() ? "closed and manifold"
                                             : ("NOT closed: " + std::to_string(check.boundaryEdges) + " open, " +
                                                std::to_string(check.nonManifoldEdges) + " non-manifold edges").c_str());
        std::printf("time:");
        for (const auto& [name, sec] : rep.stageSeconds) std::printf(" %s %.1f s,", name.c_str(), sec);
        std::printf(" all %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        for (const std::string& n : rep.notes) std::printf("note: %s\n", n.c_str());
        std::printf("wrote %s%s%s (%.1f s)\n", o.out.c_str(), o.reportJson.empty() ? "" : " ", o.reportJson.c_str(), seconds);
    }
    return EXIT_OK;
}

} // namespace

Runner addExportCommand(CLI::App& app)
{
    auto o = std::make_shared<ExportCliOptions>();
    CLI::App* sub = app.add_subcommand("export", "Write the surface of a packed bed (or of its fluid region) as STL, OBJ or PLY, "
                                                 "with the contacts treated for CFD meshers");
    sub->add_option("bed", o->input, "bed folder written by `vdbpack pack` (pellets.csv and effective-bed.toml), or its bed.vdb")
        ->check(CLI::ExistingPath);
    sub->add_option("-o,--out", o->out, "mesh file to write: .stl, .obj or .ply")->required();
    sub->add_option("--what", o->what, "pellets (their surface) or fluid (the container's inside between --z0 and --z1 minus the "
                                       "pellets and tubes, with parts inlet, outlet, wall, tubes, pellets); default pellets")
        ->check(CLI::IsMember({"pellets", "fluid"}));
    sub->add_option("--contacts", o->contacts,
                    "none, bridges (a cylinder of --bridge-ratio x d_pv across each contact), gaps (surfaces pulled --gap "
                    "apart at each contact) or shrink (every pellet shrunk by --shrink); default none")
        ->check(CLI::IsMember({"none", "bridges", "gaps", "shrink"}));
    sub->add_option("--voxel-size", o->opt.voxelSize, "export voxel in mm (default: the smallest pellet width / 40)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--adaptivity", o->opt.adaptivity, "volumeToMesh adaptivity in [0, 1]: fewer, larger triangles on flat parts (default 0)")
        ->check(CLI::Range(0.0, 1.0));
    sub->add_option("--bridge-ratio", o->opt.bridgeRatio, "bridge diameter over the smaller d_pv of the two bodies (default 0.1)")
        ->check(CLI::Range(0.0, 1.0));
    sub->add_option("--gap", o->opt.gap, "gaps: distance between the surfaces at a contact, mm (default 2 export voxels)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--shrink", o->opt.shrink, "shrink: how far every pellet surface moves inwards, mm (default 1 export voxel)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--tolerance", o->opt.tolerance,
                    "surfaces that come within this (mm) are in contact (default: the bed's packing voxel, the lattice's resolution)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--z0", o->opt.z0, "fluid: the inlet plane in mm (default 0, the base; below 0 an empty entry section)");
    sub->add_option("--z1", o->opt.z1, "fluid: the outlet plane in mm (default: the top of the highest pellet)");
    sub->add_option("--bed", o->bedFile, "bed file giving the shapes and the container (default: the one in the bed folder)")
        ->check(CLI::ExistingFile);
    sub->add_option("--poses", o->poses, "pose table to export instead of the bed folder's pellets.csv (id,x_mm,y_mm,z_mm,qw,qx,qy,qz[,kind]: "
                                         "a DEM or Blender bed); needs --bed")
        ->check(CLI::ExistingFile);
    sub->add_option("--report", o->reportJson, "also write the figures (contacts, volumes, parts) to this JSON file");
    sub->add_option("-j,--threads", o->threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
    sub->add_flag("-q,--quiet", o->quiet, "print nothing on success");
    return [o] { return run(*o); };
}

} // namespace vdbpack::cli
