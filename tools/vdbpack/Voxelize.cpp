/// @file tools/vdbpack/Voxelize.cpp
/// @brief `vdbpack voxelize`: one pellet and/or the container of a bed (or a mesh file)
/// to a .vdb, printing the shape's and the container's figures.
#include "Commands.h"

#include <vdbpack/BedVdbKeys.h>
#include <vdbpack/Error.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PackOutput.h>
#include <vdbpack/io/VdbFile.h>
#include <vdbpack/shape/MeshShape.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace vdbpack::cli {

namespace {

struct VoxelizeOptions {
    std::string bedFile;
    std::string meshFile;
    double meshScale = 1.0;
    std::string meshUnit;
    std::string meshAxes = "principal";
    double closeHoles = 0.0;
    double voxelSize = 0;
    std::string output;
    std::string pellet;
    bool pelletOnly = false, containerOnly = false;
    std::vector<double> quat;
    std::vector<double> com;
};

void printShape(const std::string& name, const Shape& shape, const Pose& pose, double h, const VoxelSet& vox)
{
    const double vVox = double(vox.voxelCount()) * h * h * h;
    std::printf("pellet %s: %s\n", name.c_str(), shape.describe().c_str());
    std::printf("  volume V            %.4f mm^3\n", shape.volume());
    std::printf("  surface S           %.4f mm^2\n", shape.surfaceArea());
    std::printf("  d_pv = (6V/pi)^1/3  %.4f mm\n", shape.dpv());
    std::printf("  d_ps = 6V/S         %.4f mm\n", shape.dps());
    std::printf("  bounding radius     %.4f mm\n", shape.boundingRadius());
    if (const auto* mesh = dynamic_cast<const MeshShape*>(&shape)) {
        // The body frame in the file's coordinates (after the unit), and the moments.
        const Vec3d c = mesh->fileCentroid();
        const Eigen::Matrix3d a = mesh->bodyAxes();
        const Vec3d inertia = mesh->inertiaPerMass();
        std::printf("  body frame          origin at the COM, file (%.4f, %.4f, %.4f) mm; axes %s\n", c.x(), c.y(), c.z(),
                    mesh->axes() == MeshAxes::Principal ? "principal (of inertia)" : "the file's");
        for (int i = 0; i < 3; ++i)
            std::printf("    body %c = file     (%+.6f, %+.6f, %+.6f)   I/m %.4f mm^2\n", "xyz"[i], a(0, i), a(1, i),
                        a(2, i), inertia[i]);
        if (const std::string hint = mesh->unitHint(); !hint.empty())
            std::printf("  unit                %s (--unit)\n", hint.c_str());
        if (mesh->resampled()) {
            std::printf("  pose mesh           resampled, %zu triangles (file %zu), volume %+.3f %% of the file's\n",
                        mesh->poseTriangleCount(), mesh->triangleCount(), 100.0 * mesh->resampleVolumeError());
        } else {
            std::printf("  pose mesh           the file's, %zu triangles\n", mesh->triangleCount());
        }
    }
    std::printf("  pose                COM (%.4f, %.4f, %.4f) mm, q (w x y z) = (%.6f %.6f %.6f %.6f)\n", pose.com.x(),
                pose.com.y(), pose.com.z(), pose.rotation.w(), pose.rotation.x(), pose.rotation.y(), pose.rotation.z());
    std::printf("  voxel size          %.4f mm (%.1f voxels per d_pv)\n", h, shape.dpv() / h);
    std::printf("  voxels              %zu\n", vox.voxelCount());
    std::printf("  voxel volume        %.4f mm^3 (%+.3f %% of V)\n", vVox, 100.0 * (vVox / shape.volume() - 1.0));
}

void printContainer(const Container& c, const openvdb::BoolGrid& grid, double h)
{
    const double zMid = 0.5 * c.height();
    // Free cross-section counted in voxels at mid-height.
    const int32_t k = int32_t(std::floor(zMid / h));
    const Bounds b = c.bounds();
    long free = 0;
    for (int32_t i = int32_t(std::floor(b.min.x() / h)); i <= int32_t(std::ceil(b.max.x() / h)); ++i)
        for (int32_t j = int32_t(std::floor(b.min.y() / h)); j <= int32_t(std::ceil(b.max.y() / h)); ++j)
            free += c.isInterior(Vec3d(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k, h)));
    const double aVox = double(free) * h * h;
    std::printf("container: %s\n", c.describe().c_str());
    std::printf("  free cross-section  %.3f mm^2 (voxels: %.3f mm^2, %+.3f %%)\n", c.freeArea(zMid), aVox,
                100.0 * (aVox / c.freeArea(zMid) - 1.0));
    std::printf("  wetted perimeter    %.3f mm\n", c.wettedPerimeter(zMid));
    std::printf("  d_te = 4A/P         %.3f mm\n", c.hydraulicDiameter(zMid));
    std::printf("  obstacle voxels     %llu\n", (unsigned long long)grid.activeVoxelCount());
}

int run(const VoxelizeOptions& o)
{
    // The folder of -o is created like pack's output folder, and checked before any work.
    if (!o.output.empty()) {
        const std::filesystem::path parent = std::filesystem::path(o.output).parent_path();
        if (!parent.empty()) checkOutputDirectory(parent.string());
    }
    std::unique_ptr<Bed> bed;
    ShapePtr shape;
    std::string name;
    double h = o.voxelSize;
    if (!o.bedFile.empty()) {
        bed = std::make_unique<Bed>(loadBedFile(o.bedFile));
        if (h <= 0) h = bed->voxelSize;
        const PelletKind* kind = &bed->population.kinds.front();
        if (!o.pellet.empty()) {
            kind = nullptr;
            for (const auto& k : bed->population.kinds)
                if (k.name == o.pellet) kind = &k;
            if (!kind) throw Error("bed file '" + o.bedFile + "' has no pellet kind named '" + o.pellet + "'");
        }
        shape = kind->shape;
        name = kind->name;
    } else {
        if (h <= 0) throw Error("--voxel-size is required with --mesh (mm per voxel, > 0)");
        // Made for the lattice, as a bed's mesh pellet is: its poses may use a mesh
        // resampled for it.
        const double scale = o.meshUnit.empty() ? o.meshScale : meshUnitScale(o.meshUnit);
        shape = std::make_shared<MeshShape>(o.meshFile, scale, h, o.closeHoles,
                                            o.meshAxes == "file" ? MeshAxes::File : MeshAxes::Principal);
        name = o.meshFile;
    }

    BedVdb out;
    out.voxelSize = h;
    if (!o.containerOnly) {
        Pose pose;
        if (!o.quat.empty()) pose.rotation = Quatd(o.quat[0], o.quat[1], o.quat[2], o.quat[3]).normalized();
        if (!o.com.empty()) {
            pose.com = Vec3d(o.com[0], o.com[1], o.com[2]);
        } else {
            // Default: on the axis, resting on the base (half a voxel off the lattice planes).
            pose.com = Vec3d(0.5 * h, 0.5 * h, bed ? shape->boundingRadius() + 0.5 * h : 0.5 * h);
        }
        const VoxelSet vox = voxelize(*shape, pose, h);
        printShape(name, *shape, pose, h, vox);
        out.pelletId = buildPelletIdGrid({&vox}, h);
        out.density = buildDensityGrid(*out.pelletId);
    }
    if (bed && !o.pelletOnly) {
        out.container = buildObstacleGrid(*bed->container, h);
        printContainer(*bed->container, *out.container, h);
    }
    if (bed) out.metadata[vdbkeys::BED_FILE] = bed->sourceText;
    if (!o.output.empty()) {
        writeBedVdb(o.output, out);
        std::fprintf(stderr, "wrote %s\n", o.output.c_str());
    }
    return EXIT_OK;
}

} // namespace

Runner addVoxelizeCommand(CLI::App& app)
{
    auto o = std::make_shared<VoxelizeOptions>();
    CLI::App* sub = app.add_subcommand("voxelize", "Voxelise one pellet and the container of a bed (or a mesh file) and print their figures");
    auto bed = sub->add_option("bed", o->bedFile, "bed file (TOML)")->check(CLI::ExistingFile);
    auto mesh = sub->add_option("--mesh", o->meshFile, "voxelise this mesh file (STL, OBJ, PLY, ...) instead of a bed's pellet")->check(CLI::ExistingFile);
    bed->excludes(mesh);
    auto scale = sub->add_option("--scale", o->meshScale, "unit scale of --mesh: file units times scale = mm")->needs(mesh);
    sub->add_option("--unit", o->meshUnit, "length unit of --mesh's file (instead of --scale)")
        ->check(CLI::IsMember({"mm", "cm", "m", "in", "um"}))
        ->excludes(scale)
        ->needs(mesh);
    sub->add_option("--axes", o->meshAxes, "body frame of --mesh: its principal axes of inertia, or the file's axes")
        ->check(CLI::IsMember({"principal", "file"}))
        ->capture_default_str()
        ->needs(mesh);
    sub->add_option("--close-holes", o->closeHoles, "close holes of --mesh up to this size (mm across); 0: refuse an open mesh")
        ->check(CLI::NonNegativeNumber)
        ->needs(mesh);
    sub->add_option("--voxel-size", o->voxelSize, "voxel edge in mm (default: the bed's grid.voxel_size)");
    sub->add_option("-o,--output", o->output, "write the voxelised bodies to this .vdb (its folder is created if needed)");
    sub->add_option("--pellet", o->pellet, "name of the pellet kind to voxelise (default: the first)")->needs(bed);
    auto po = sub->add_flag("--pellet-only", o->pelletOnly, "skip the container");
    auto co = sub->add_flag("--container-only", o->containerOnly, "skip the pellet")->needs(bed);
    po->excludes(co);
    sub->add_option("--quat", o->quat, "pellet orientation as a quaternion w x y z (body to world)")->expected(4);
    sub->add_option("--com", o->com, "pellet centre of mass x y z in mm")->expected(3);
    sub->callback([sub, bed, mesh] {
        if (bed->count() == 0 && mesh->count() == 0) throw CLI::ValidationError("voxelize", "give a bed file or --mesh FILE");
        (void)sub;
    });
    return [o] { return run(*o); };
}

} // namespace vdbpack::cli
