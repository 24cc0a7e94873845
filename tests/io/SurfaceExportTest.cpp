/// @file tests/io/SurfaceExportTest.cpp
/// @brief vdbpack export's surfaces: volumes of known shapes, closed and manifold meshes,
/// the contacts of a hand-made bed, the fluid region's parts and volume, the writers.
#include <gtest/gtest.h>

#include <vdbpack/Error.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/SurfaceExport.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace vdbpack;
namespace fs = std::filesystem;

namespace {

const double PI = 3.14159265358979323846;

/// A column bed of one pellet kind (the [[pellets]] keys given), packing voxel 0.5 mm.
Bed columnBed(const std::string& pelletKeys, double diameter = 40.0)
{
    std::ostringstream t;
    t << "[grid]\nvoxel_size = 0.5\n[container]\ntype = \"column\"\ninner_diameter = " << diameter
      << "\nheight = 40.0\nwall_thickness = 1.0\nbase_thickness = 1.0\n[[pellets]]\nname = \"p\"\n"
      << pelletKeys << "\ncount = 3\n[analysis]\nrings = 10\n";
    return parseBed(t.str(), "test.toml");
}

PelletRecord at(int id, const Vec3d& com, const Quatd& q = Quatd::Identity())
{
    PelletRecord r;
    r.id = id;
    r.kind = "p";
    r.pose.com = com;
    r.pose.rotation = q;
    return r;
}

/// Volume of one posed pellet, exported alone with the default export voxel.
double exportedVolume(const Bed& bed, const PelletRecord& r, MeshCheck& check)
{
    ExportReport rep;
    const PartMesh mesh = exportSurface(bed, {r}, ExportOptions(), rep);
    check = checkMesh(mesh);
    EXPECT_NEAR(check.volume, rep.meshVolume, 1e-6 * rep.meshVolume);
    return check.volume;
}

/// Three spheres of 10 mm on the base, each touching the other two: 3 pellet-pellet and
/// 3 pellet-base contacts, none with the wall of the 60 mm column.
std::vector<PelletRecord> sphereTriangle()
{
    const double r = 5.0;
    return {at(1, {-r, -r / std::sqrt(3.0), r}), at(2, {r, -r / std::sqrt(3.0), r}), at(3, {0, 2 * r / std::sqrt(3.0), r})};
}

} // namespace

TEST(SurfaceExport, SphereAndCylinderVolumesWithinHalfAPercent)
{
    MeshCheck check;
    const Bed spheres = columnBed("shape = \"sphere\"\ndiameter = 10.0");
    const double vs = exportedVolume(spheres, at(1, {1.3, -2.1, 12.7}), check);
    EXPECT_TRUE(check.closed()) << check.boundaryEdges << " open, " << check.nonManifoldEdges << " non-manifold";
    EXPECT_NEAR(vs, PI / 6 * 1000.0, 0.005 * PI / 6 * 1000.0);

    // A cylinder tilted about an oblique axis: the export follows the true shape, not the lattice.
    const Bed cylinders = columnBed("shape = \"cylinder\"\ndiameter = 12.7\nheight = 12.7");
    const Quatd q(Eigen::AngleAxisd(0.7, Vec3d(1, 2, 0.5).normalized()));
    const double vc = exportedVolume(cylinders, at(1, {0.4, 0.2, 15.0}, q), check);
    EXPECT_TRUE(check.closed());
    const double exact = PI / 4 * 12.7 * 12.7 * 12.7;
    EXPECT_NEAR(vc, exact, 0.005 * exact);

    // A ring keeps its hole: the volume is the ring's, not the envelope's.
    const Bed rings = columnBed("shape = \"ring\"\ndiameter = 12.7\nheight = 12.7\nhole_diameter = 6.0");
    const double vr = exportedVolume(rings, at(1, {0, 0, 15.0}, q), check);
    EXPECT_TRUE(check.closed());
    const double ring = PI / 4 * (12.7 * 12.7 - 36.0) * 12.7;
    EXPECT_NEAR(vr, ring, 0.01 * ring);
}

TEST(SurfaceExport, HandMadeBedHasItsContactsAndOneBridgeEach)
{
    const Bed bed = columnBed("shape = \"sphere\"\ndiameter = 10.0", 60.0);
    ExportOptions opt;
    opt.contacts = ContactTreatment::Bridges;
    ExportReport rep;
    const PartMesh mesh = exportSurface(bed, sphereTriangle(), opt, rep);
    EXPECT_EQ(rep.pelletPelletContacts, 3);
    EXPECT_EQ(rep.pelletWallContacts, 3) << "each sphere on the base, none at the wall";
    EXPECT_EQ(rep.bridges, 6);
    for (const ExportContact& c : rep.contacts) {
        if (c.b == 0) {
            EXPECT_NEAR(c.point.z(), 0.0, 0.5) << "a base contact lies on the base";
            EXPECT_NEAR(c.normal.z(), -1.0, 1e-6);
        } else {
            // Between two touching spheres: the midpoint of their centres, along the line between them.
            const Vec3d a = sphereTriangle()[size_t(c.a - 1)].pose.com, b = sphereTriangle()[size_t(c.b - 1)].pose.com;
            EXPECT_LT((c.point - 0.5 * (a + b)).norm(), 0.5);
            EXPECT_GT(c.normal.dot((b - a).normalized()), 0.95);
        }
    }
    EXPECT_GT(rep.solidVolumeTreated, rep.solidVolumeUntreated) << "bridges add solid";
    EXPECT_LT(rep.solidVolumeTreated - rep.solidVolumeUntreated, 0.01 * rep.pelletVolume);
    const MeshCheck check = checkMesh(mesh);
    EXPECT_TRUE(check.closed()) << check.boundaryEdges << " open, " << check.nonManifoldEdges << " non-manifold";

    // Apart by more than the tolerance, the spheres have no contact.
    std::vector<PelletRecord> apart = sphereTriangle();
    for (PelletRecord& r : apart) r.pose.com = 1.2 * r.pose.com + Vec3d(0, 0, 2.0);
    exportSurface(bed, apart, opt, rep);
    EXPECT_EQ(rep.pelletPelletContacts + rep.pelletWallContacts, 0);
}

TEST(SurfaceExport, ShrinkAndGapsRemoveSolidAndSeparateThePellets)
{
    const Bed bed = columnBed("shape = \"sphere\"\ndiameter = 10.0", 60.0);
    ExportOptions opt;
    opt.contacts = ContactTreatment::Shrink;
    opt.shrink = 0.3;
    ExportReport rep;
    PartMesh mesh = exportSurface(bed, sphereTriangle(), opt, rep);
    // Three spheres of radius 5 shrunk to 4.7.
    const double shrunk = 3 * PI / 6 * std::pow(9.4, 3);
    EXPECT_NEAR(rep.solidVolumeTreated, shrunk, 0.01 * shrunk);
    EXPECT_TRUE(checkMesh(mesh).closed());

    opt.contacts = ContactTreatment::Gaps;
    opt.gap = 0.5;
    mesh = exportSurface(bed, sphereTriangle(), opt, rep);
    EXPECT_LT(rep.solidVolumeTreated, rep.solidVolumeUntreated);
    EXPECT_GT(rep.solidVolumeTreated, 0.97 * rep.solidVolumeUntreated) << "gaps take a small cap, not a shell";
    EXPECT_TRUE(checkMesh(mesh).closed());
    // The mesh holds the treated solid's volume.
    EXPECT_NEAR(checkMesh(mesh).volume, rep.solidVolumeTreated, 0.01 * rep.solidVolumeTreated);
}

TEST(SurfaceExport, FluidRegionHasItsPartsAndTheVolumeLeftByThePellets)
{
    const Bed bed = columnBed("shape = \"sphere\"\ndiameter = 10.0", 30.0);
    ExportOptions opt;
    opt.what = ExportWhat::Fluid;
    opt.contacts = ContactTreatment::Bridges;
    opt.z0 = -3.0;
    opt.z1 = 12.0;
    ExportReport rep;
    const PartMesh mesh = exportSurface(bed, sphereTriangle(), opt, rep);
    // Below z = 0 the region has an entry section instead of the base: no bridges to the base.
    EXPECT_EQ(rep.pelletWallContacts, 0);
    EXPECT_EQ(rep.bridges, 3);
    std::vector<std::string> names;
    for (const PartMesh::Part& p : mesh.parts) names.push_back(p.name);
    EXPECT_EQ(names, (std::vector<std::string>{"inlet", "outlet", "wall", "pellets"}));
    const MeshCheck check = checkMesh(mesh);
    EXPECT_TRUE(check.closed()) << check.boundaryEdges << " open, " << check.nonManifoldEdges << " non-manifold";
    const double region = PI * 15.0 * 15.0 * 15.0;
    EXPECT_NEAR(rep.regionVolume, region, 0.005 * region);
    // The spheres lie wholly inside the region (tops at 10 mm, below z1 = 12).
    EXPECT_NEAR(rep.fluidVolume, rep.regionVolume - rep.solidVolumeTreated, 0.003 * rep.regionVolume);
    EXPECT_NEAR(check.volume, rep.fluidVolume, 0.003 * rep.fluidVolume);
    // Inlet and outlet are the discs of the column, flat at z0 and z1.
    for (const PartMesh::Part& p : mesh.parts) {
        if (p.name != "inlet" && p.name != "outlet") continue;
        const double z = p.name == "inlet" ? opt.z0 : opt.z1;
        double area = 0;
        for (const auto& t : p.triangles) {
            for (uint32_t v : t) EXPECT_NEAR(mesh.points[v].z(), z, rep.voxelSize);
            area += 0.5 * (mesh.points[t[1]] - mesh.points[t[0]]).cross(mesh.points[t[2]] - mesh.points[t[0]]).norm();
        }
        EXPECT_NEAR(area, PI * 15.0 * 15.0, 0.02 * PI * 15.0 * 15.0) << p.name;
    }
}

TEST(SurfaceExport, WrittenFilesReadBackClosed)
{
    const fs::path dir = fs::temp_directory_path() / ("vdbpack-export-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const Bed bed = columnBed("shape = \"sphere\"\ndiameter = 10.0", 60.0);
    ExportReport rep;
    ExportOptions opt;
    opt.contacts = ContactTreatment::Bridges;
    const PartMesh mesh = exportSurface(bed, sphereTriangle(), opt, rep);
    for (const char* name : {"bed.stl", "bed.obj", "bed.ply"}) {
        const std::string path = (dir / name).string();
        writePartMesh(path, mesh);
        // loadMesh welds, checks closedness and orientation on its own, independently of checkMesh.
        const TriangleMesh back = loadMesh(path);
        EXPECT_EQ(back.triangles.size(), mesh.triangleCount()) << name;
        EXPECT_NEAR(meshProperties(back).volume, rep.meshVolume, 1e-4 * rep.meshVolume) << name;
    }
    // A mesh of parts: ASCII STL with one solid per part.
    opt.what = ExportWhat::Fluid;
    opt.z1 = 12.0;
    const PartMesh fluid = exportSurface(bed, sphereTriangle(), opt, rep);
    writePartMesh((dir / "fluid.stl").string(), fluid);
    std::ifstream in(dir / "fluid.stl");
    std::string line, solids;
    while (std::getline(in, line))
        if (line.rfind("solid ", 0) == 0) solids += line.substr(6) + ",";
    EXPECT_EQ(solids, "inlet,outlet,wall,pellets,");
    EXPECT_THROW(writePartMesh((dir / "fluid.ply").string(), fluid), ExportError);
    EXPECT_FALSE(fs::exists(dir / "fluid.ply"));
    EXPECT_THROW(writePartMesh((dir / "bed.xyz").string(), mesh), ExportError);
    EXPECT_THROW(writePartMesh((dir / "missing" / "bed.stl").string(), mesh), IoError);
    fs::remove_all(dir);
}

TEST(SurfaceExport, BadOptionsNameWhatToChange)
{
    const Bed bed = columnBed("shape = \"sphere\"\ndiameter = 10.0", 60.0);
    ExportReport rep;
    auto message = [&](const ExportOptions& o, std::vector<PelletRecord> pellets) {
        try {
            exportSurface(bed, pellets, o, rep);
        } catch (const ExportError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    ExportOptions coarse;
    coarse.voxelSize = 2.0;
    EXPECT_NE(message(coarse, sphereTriangle()).find("--voxel-size 2 mm is too coarse"), std::string::npos);
    ExportOptions thin;
    thin.contacts = ContactTreatment::Bridges;
    thin.bridgeRatio = 0.02;
    EXPECT_NE(message(thin, sphereTriangle()).find("--bridge-ratio 0.02"), std::string::npos);
    ExportOptions flat;
    flat.what = ExportWhat::Fluid;
    flat.z0 = 5;
    flat.z1 = 5.1;
    EXPECT_NE(message(flat, sphereTriangle()).find("--z1"), std::string::npos);
    EXPECT_NE(message(ExportOptions(), {}).find("no pellets"), std::string::npos);
    std::vector<PelletRecord> stranger = sphereTriangle();
    stranger[1].kind = "q";
    EXPECT_NE(message(ExportOptions(), stranger).find("pellet 2 is of kind \"q\""), std::string::npos);
}
