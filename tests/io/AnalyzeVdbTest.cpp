/// @file tests/io/AnalyzeVdbTest.cpp
/// @brief analyzeBed() on .vdb files written in the test: our pellet_id beds (the same
/// answers as the pure engine, contacts across leaf boundaries, poses from pellets.csv),
/// foreign float, bool and tiled grids, and every kind of bad input.
#include "analysis/AnalysisTestUtil.h"

#include <vdbpack/Error.h>
#include <vdbpack/analysis/Voidage.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/Analyze.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/VdbFile.h>

#include <openvdb/io/File.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace vdbpack;
using namespace vdbpack::test;

namespace {

AnalyzeOptions noImages()
{
    AnalyzeOptions o;
    o.images = false;
    return o;
}

/// Pellet id of the chain of three 10^3-voxel boxes along x, crossing leaf boundaries.
int32_t chainLabel(int32_t i, int32_t j, int32_t k)
{
    if (i >= -15 && i < 15 && j >= -3 && j < 7 && k >= 0 && k < 10) return (i + 15) / 10 + 1;
    return 0;
}

/// Metadata of a column of radius R (mm), as `vdbpack pack` writes it.
std::map<std::string, std::string> columnMetadata(double R, double height, double dpv)
{
    return {{"container_kind", "column"},
            {"container_inner_radius_mm", std::to_string(R)},
            {"container_height_mm", std::to_string(height)},
            {"container_tubes", "[]"},
            {"pellet_diameter_dpv_mm", std::to_string(dpv)}};
}

void writeChainBed(const std::string& path, double h, const std::map<std::string, std::string>& meta)
{
    BedVdb bed;
    bed.voxelSize = h;
    bed.pelletId = openvdb::Int32Grid::create(0);
    bed.pelletId->setTransform(latticeTransform(h));
    auto acc = bed.pelletId->getAccessor();
    for (int32_t i = -20; i < 20; ++i)
        for (int32_t j = -5; j < 10; ++j)
            for (int32_t k = 0; k < 12; ++k)
                if (int32_t id = chainLabel(i, j, k)) acc.setValue(openvdb::Coord(i, j, k), id);
    bed.metadata = meta;
    writeBedVdb(path, bed);
}

/// Write grids with OpenVDB directly (foreign files: any names, transforms, metadata).
void writeForeign(const std::string& path, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& meta = {})
{
    openvdb::io::File file(path);
    file.write(grids, meta);
    file.close();
}

/// A shell a <= r < b (in index units times h) of a float grid with unit transform.
openvdb::FloatGrid::Ptr shellGrid(double h, double a, double b, int layers, float inside, float outside)
{
    auto grid = openvdb::FloatGrid::create(0);
    grid->setName("ct");
    auto acc = grid->getAccessor();
    const int n = int(std::ceil(b / h)) + 2;
    for (int i = -n; i < n; ++i)
        for (int j = -n; j < n; ++j) {
            const double r = std::hypot(i * h, j * h); // unit transform: centres at integer indices
            for (int k = 0; k < layers; ++k) acc.setValue(openvdb::Coord(i, j, k), r >= a && r < b ? inside : outside);
        }
    return grid;
}

template <typename F>
std::string errorOf(F&& f)
{
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(AnalyzeBed, PelletIdBedMatchesTheEngineAndCountsContactsAcrossLeaves)
{
    AnalysisTempDir dir;
    const double h = 0.5;
    writeChainBed(dir.file("bed.vdb"), h, columnMetadata(20, 30, 5));
    std::vector<PelletRecord> poses;
    for (int id = 1; id <= 3; ++id) {
        PelletRecord p;
        p.id = id;
        p.kind = "box";
        p.shape = "mesh";
        p.pose.com = Vec3d((-10 + 10 * (id - 1)) * h, 2 * h, 5 * h);
        poses.push_back(p);
    }
    writePelletsCsv(dir.file("pellets.csv"), poses);

    const VoidageResult res = analyzeBed(dir.file("bed.vdb"), params(10, 5, 5.0), noImages());
    EXPECT_EQ(res.geometry.voxelSize, h);
    EXPECT_EQ(res.geometry.innerRadius, 20);
    EXPECT_EQ(res.geometry.height, 30);
    EXPECT_EQ(res.geometry.dpv, 5);
    EXPECT_NE(res.solidGrid.find("pellet_id"), std::string::npos);
    ASSERT_TRUE(res.contacts.available);
    EXPECT_EQ(res.contacts.pairs, 2);
    EXPECT_NEAR(res.contacts.coordination, 4.0 / 3.0, 1e-12);
    // Poses found next to the file; all upright.
    EXPECT_EQ(res.pelletsSource, dir.file("pellets.csv"));
    ASSERT_TRUE(res.orientation.available);
    EXPECT_EQ(res.orientation.all.counts[0], 3);

    // The same bed through the pure engine gives the same profiles.
    LabelVolume v;
    v.min = Ijk{-20, -5, 0};
    v.max = Ijk{19, 9, 11};
    v.label = chainLabel;
    const VoidageResult ref = analyzeLabels(v, res.geometry, params(10, 5, 5.0));
    ASSERT_EQ(ref.axial.size(), res.axial.size());
    for (size_t n = 0; n < ref.axial.size(); ++n) EXPECT_EQ(ref.axial[n].solid, res.axial[n].solid);
    for (size_t n = 0; n < ref.radial.size(); ++n) EXPECT_EQ(ref.radial[n].voidage, res.radial[n].voidage);
    EXPECT_EQ(ref.solidVoxels, 3000);
    EXPECT_EQ(res.solidVoxels, 3000);
    EXPECT_EQ(ref.contacts.pairs, res.contacts.pairs);
}

TEST(AnalyzeBed, PelletDiametersComeFromTheMetadataUnlessTheOptionsGiveThem)
{
    AnalysisTempDir dir;
    auto meta = columnMetadata(20, 30, 5);
    meta["pellet_diameter_dps_mm"] = "4.25";
    writeChainBed(dir.file("bed.vdb"), 0.5, meta);
    const VoidageResult res = analyzeBed(dir.file("bed.vdb"), params(10, 5, 5.0), noImages());
    EXPECT_EQ(res.geometry.dpv, 5);
    EXPECT_EQ(res.geometry.dps, 4.25);

    AnalyzeOptions o = noImages();
    o.geometry.dpv = 6;
    o.geometry.dps = 3;
    const VoidageResult given = analyzeBed(dir.file("bed.vdb"), params(10, 5, 5.0), o);
    EXPECT_EQ(given.geometry.dpv, 6);
    EXPECT_EQ(given.geometry.dps, 3);

    // Without the key (and without a bed file to compute it from) d_ps is unknown, and said so.
    writeChainBed(dir.file("old.vdb"), 0.5, columnMetadata(20, 30, 5));
    const VoidageResult old = analyzeBed(dir.file("old.vdb"), params(10, 5, 5.0), noImages());
    EXPECT_EQ(old.geometry.dps, 0);
    EXPECT_TRUE(std::any_of(old.notes.begin(), old.notes.end(),
                            [](const std::string& n) { return n.find("d_ps unknown") != std::string::npos; }));

    // A value that is not a number names the key.
    meta["pellet_diameter_dps_mm"] = "four";
    writeChainBed(dir.file("bad.vdb"), 0.5, meta);
    const std::string msg = errorOf([&] { analyzeBed(dir.file("bad.vdb"), params(10, 5, 5.0), noImages()); });
    EXPECT_NE(msg.find("pellet_diameter_dps_mm"), std::string::npos) << msg;
}

TEST(AnalyzeBed, MissingGeometryIsAnErrorNamingTheFileAndTheOption)
{
    AnalysisTempDir dir;
    writeChainBed(dir.file("bare.vdb"), 0.5, {});
    const std::string msg = errorOf([&] { analyzeBed(dir.file("bare.vdb"), params(10, 5, 5.0), noImages()); });
    EXPECT_NE(msg.find(dir.file("bare.vdb")), std::string::npos) << msg;
    EXPECT_NE(msg.find("container_inner_radius_mm"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--column-diameter"), std::string::npos) << msg;

    AnalyzeOptions o = noImages();
    o.geometry.columnDiameter = 40;
    const VoidageResult res = analyzeBed(dir.file("bare.vdb"), params(10, 5, 5.0), o);
    EXPECT_EQ(res.geometry.innerRadius, 20);
    EXPECT_NEAR(res.contacts.coordination, 4.0 / 3.0, 1e-12);
    // No d_pv: the end exclusion cannot be applied.
    EXPECT_THROW(analyzeBed(dir.file("bare.vdb"), params(10, 5, 5.0, 1.0), o), AnalysisError);
}

TEST(AnalyzeBed, RefusesFilesThatAreNotBeds)
{
    AnalysisTempDir dir;
    EXPECT_THROW(analyzeBed(dir.file("missing.vdb"), params(10, 5, 5)), IoError);
    writeFileAtomic(dir.file("text.vdb"), "not an OpenVDB file\n");
    EXPECT_THROW(analyzeBed(dir.file("text.vdb"), params(10, 5, 5)), IoError);

    auto velocity = openvdb::Vec3SGrid::create();
    velocity->setName("velocity");
    velocity->tree().setValue(openvdb::Coord(0), openvdb::Vec3s(1, 0, 0));
    auto container = openvdb::BoolGrid::create(false);
    container->setName("container");
    container->tree().setValue(openvdb::Coord(0), true);
    writeForeign(dir.file("velocity.vdb"), {velocity, container});
    const std::string msg = errorOf([&] { analyzeBed(dir.file("velocity.vdb"), params(10, 5, 5)); });
    EXPECT_NE(msg.find("not a bed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("velocity (vec3s)"), std::string::npos) << msg;
    EXPECT_NE(msg.find(dir.file("velocity.vdb")), std::string::npos) << msg;

    // A grid asked for by name that does not exist.
    writeChainBed(dir.file("bed.vdb"), 0.5, columnMetadata(20, 30, 5));
    AnalyzeOptions o = noImages();
    o.gridName = "porosity";
    EXPECT_NE(errorOf([&] { analyzeBed(dir.file("bed.vdb"), params(10, 5, 5), o); }).find("no grid \"porosity\""),
              std::string::npos);
}

TEST(AnalyzeBed, RefusesNonUniformVoxelsAndHeightsAboveTheColumn)
{
    AnalysisTempDir dir;
    auto density = openvdb::FloatGrid::create(0);
    density->setName("density");
    openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(0.2);
    xf->preScale(openvdb::Vec3d(1, 1, 2));
    density->setTransform(xf);
    density->tree().setValue(openvdb::Coord(1, 1, 1), 1.0f);
    writeForeign(dir.file("stretched.vdb"), {density});
    AnalyzeOptions o = noImages();
    o.geometry.columnDiameter = 10;
    const std::string msg = errorOf([&] { analyzeBed(dir.file("stretched.vdb"), params(5, 5, 1), o); });
    EXPECT_NE(msg.find("non-uniform"), std::string::npos) << msg;

    writeChainBed(dir.file("bed.vdb"), 0.5, columnMetadata(20, 30, 5));
    const std::string tall = errorOf([&] { analyzeBed(dir.file("bed.vdb"), params(10, 5, 40.0), noImages()); });
    EXPECT_NE(tall.find("above the column"), std::string::npos) << tall;
    EXPECT_NE(tall.find(dir.file("bed.vdb")), std::string::npos) << tall;

    // Too many rings for the voxel size: the finest allowed count is in the message.
    const std::string rings = errorOf([&] { analyzeBed(dir.file("bed.vdb"), params(41, 5, 5.0), noImages()); });
    EXPECT_NE(rings.find("finest allowed is 40 rings"), std::string::npos) << rings;

    // A box container needs an explicit cylinder.
    auto meta = columnMetadata(20, 30, 5);
    meta["container_kind"] = "box";
    writeChainBed(dir.file("box.vdb"), 0.5, meta);
    EXPECT_NE(errorOf([&] { analyzeBed(dir.file("box.vdb"), params(10, 5, 5.0), noImages()); }).find("--column-diameter"),
              std::string::npos);
}

TEST(AnalyzeBed, ForeignFloatGridWithVoxelSizeOption)
{
    // A CT-like scan: unit transform (index = world), active everywhere, solid > 0.5.
    AnalysisTempDir dir;
    const double h = 0.25, R = 10, a = 3, b = 7;
    writeForeign(dir.file("scan.vdb"), {shellGrid(h, a, b, 40, 0.8f, 0.3f)});
    AnalyzeOptions o = noImages();
    o.geometry.columnDiameter = 2 * R;
    o.geometry.voxelSize = h;
    const VoidageResult res = analyzeBed(dir.file("scan.vdb"), params(10, 4, 10.0), o);
    EXPECT_EQ(res.geometry.voxelSize, h);
    EXPECT_NEAR(res.geometry.centreOffset.x(), 0.0, 1e-12); // centres at integer indices
    EXPECT_FALSE(res.contacts.available);
    const double expected = 1 - (b * b - a * a) / (R * R);
    EXPECT_NEAR(res.bulkVoidage, expected, 2 * (a + b + R) * 0.25 * h / (R * R)); // a quarter voxel on each circle
    EXPECT_NE(res.solidGrid.find("> 0.5"), std::string::npos);

    // The same shell as a bool grid measures the same.
    auto mask = openvdb::BoolGrid::create(false);
    mask->setName("mask");
    auto src = shellGrid(h, a, b, 40, 1.0f, 0.0f);
    for (auto it = src->cbeginValueOn(); it; ++it)
        if (*it > 0.5f) mask->tree().setValueOn(it.getCoord(), true);
    writeForeign(dir.file("mask.vdb"), {mask});
    const VoidageResult m = analyzeBed(dir.file("mask.vdb"), params(10, 4, 10.0), o);
    EXPECT_EQ(m.bulkVoidage, res.bulkVoidage);

    // Two candidate grids: the choice must be made.
    writeForeign(dir.file("two.vdb"), {shellGrid(h, a, b, 4, 0.8f, 0.3f), mask});
    EXPECT_NE(errorOf([&] { analyzeBed(dir.file("two.vdb"), params(10, 4, 1.0), o); }).find("--grid"), std::string::npos);
    o.gridName = "mask";
    EXPECT_NO_THROW(analyzeBed(dir.file("two.vdb"), params(10, 4, 1.0), o));

    // --voxel-size contradicting the file's voxel_size is an error.
    openvdb::MetaMap meta;
    meta.insertMeta("voxel_size", openvdb::DoubleMetadata(1.0));
    writeForeign(dir.file("sized.vdb"), {shellGrid(h, a, b, 4, 0.8f, 0.3f)}, meta);
    o.gridName.clear();
    EXPECT_NE(errorOf([&] { analyzeBed(dir.file("sized.vdb"), params(10, 4, 1.0), o); }).find("--voxel-size"),
              std::string::npos);
}

TEST(AnalyzeBed, ActiveTilesAreSolid)
{
    // A float grid whose solid is stored as active 8^3 tiles, against the same box voxel by voxel.
    AnalysisTempDir dir;
    const double h = 0.5;
    auto grid = openvdb::FloatGrid::create(0);
    grid->setName("density");
    grid->setTransform(latticeTransform(h));
    grid->tree().fill(openvdb::CoordBBox(openvdb::Coord(-16, -16, 0), openvdb::Coord(15, 15, 15)), 1.0f, true);
    ASSERT_GT(grid->tree().activeTileCount(), 0u);
    openvdb::MetaMap meta;
    meta.insertMeta("voxel_size", openvdb::DoubleMetadata(h));
    meta.insertMeta("container_inner_radius_mm", openvdb::StringMetadata("10"));
    writeForeign(dir.file("tiles.vdb"), {grid}, meta);
    const VoidageResult res = analyzeBed(dir.file("tiles.vdb"), params(10, 4, 8.0), noImages());

    LabelVolume v;
    v.min = Ijk{-20, -20, 0};
    v.max = Ijk{20, 20, 15};
    v.hasIds = false;
    v.label = [](int32_t i, int32_t j, int32_t k) { return i >= -16 && i <= 15 && j >= -16 && j <= 15 && k <= 15 ? 1 : 0; };
    const VoidageResult ref = analyzeLabels(v, res.geometry, params(10, 4, 8.0));
    EXPECT_EQ(res.solidVoxels, ref.solidVoxels);
    EXPECT_GT(res.solidVoxels, 0);
    for (size_t n = 0; n < ref.radial.size(); ++n) EXPECT_EQ(res.radial[n].voidage, ref.radial[n].voidage);
}

namespace {

/// A bed file whose one pellet kind is the mesh @a file (as the key gives it).
std::string meshBedText(const std::string& file)
{
    return "[grid]\nvoxel_size = 0.5\n\n[container]\ntype = \"column\"\ninner_diameter = 40\nheight = 30\n\n"
           "[[pellets]]\nname = \"m\"\nshape = \"mesh\"\nfile = \"" + file + "\"\ncount = 3\n\n[analysis]\nrings = 20\n";
}

/// @return the notes of the analysis of the chain bed written with @a bedText stored
std::vector<std::string> notesWithStoredBed(const AnalysisTempDir& dir, const std::string& bedText)
{
    auto meta = columnMetadata(20, 30, 5);
    meta["bed_file"] = bedText;
    writeChainBed(dir.file("bed.vdb"), 0.5, meta);
    return analyzeBed(dir.file("bed.vdb"), params(10, 5, 5.0), noImages()).notes;
}

bool anyNote(const std::vector<std::string>& notes, const std::string& part)
{
    return std::any_of(notes.begin(), notes.end(), [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

} // namespace

TEST(AnalyzeBed, ABedFromElsewhereOpensNoMeshFileOutsideItsFolder)
{
    // The bed text stored in a .vdb names the files of its mesh pellets. A .vdb from
    // elsewhere must not make the analysis open a file outside its folder: by an absolute
    // path, by "..", or through a symbolic link in the folder. A mesh inside the folder
    // is read, and a bed file the user names (--bed) is read wherever it points.
    AnalysisTempDir dir;
    const std::string mesh = std::string(VDBPACK_SOURCE_DIR) + "/data/meshes/cylinder-5x5.stl";
    const std::string outside = "names a file outside";
    EXPECT_TRUE(anyNote(notesWithStoredBed(dir, meshBedText(mesh)), outside));
    EXPECT_TRUE(anyNote(notesWithStoredBed(dir, meshBedText("../x.stl")), outside));
    std::filesystem::create_symlink(mesh, dir.file("link.stl"));
    EXPECT_TRUE(anyNote(notesWithStoredBed(dir, meshBedText("link.stl")), outside));

    std::filesystem::copy_file(mesh, dir.file("inside.stl"));
    const std::vector<std::string> inside = notesWithStoredBed(dir, meshBedText("inside.stl"));
    EXPECT_FALSE(anyNote(inside, "cannot be read")) << (inside.empty() ? "" : inside.front());

    // The stored text is refused only for its mesh: the bed file given by the user is read.
    writeFileAtomic(dir.file("mine.toml"), meshBedText(mesh));
    AnalyzeOptions o = noImages();
    o.bedFile = dir.file("mine.toml");
    auto meta = columnMetadata(20, 30, 5);
    meta["bed_file"] = meshBedText(mesh);
    writeChainBed(dir.file("bed.vdb"), 0.5, meta);
    EXPECT_FALSE(anyNote(analyzeBed(dir.file("bed.vdb"), params(10, 5, 5.0), o).notes, outside));
}
