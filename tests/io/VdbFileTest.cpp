/// @file io/VdbFileTest.cpp
/// @brief The pellet_id, container and density grids, and the bed .vdb file: round trip,
/// errors, and the file read by Debian's vdb_print and by pyopenvdb.
#include <vdbpack/Error.h>
#include <vdbpack/Version.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/VdbFile.h>

#include <openvdb/io/File.h>

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace vdbpack;

namespace {

/// A fresh folder under the system temp folder, removed with everything in it.
class TempDir {
public:
    TempDir()
    {
        static int counter = 0;
        mPath = fs::temp_directory_path() /
                ("vdbpack-vdb-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(mPath);
        fs::create_directories(mPath);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(mPath, ec);
    }
    std::string file(const std::string& name) const { return (mPath / name).string(); }
    size_t entryCount() const { return size_t(std::distance(fs::directory_iterator(mPath), fs::directory_iterator())); }

private:
    fs::path mPath;
};

/// Box [i0, i0+ni) x [j0, j0+nj) x [k0, k0+nk) of voxels.
VoxelSet makeBox(int32_t i0, int32_t j0, int32_t k0, int32_t ni, int32_t nj, int32_t nk)
{
    VoxelSet s;
    s.reset(i0, j0, ni, nj);
    const Span run{k0, k0 + nk - 1};
    for (int32_t n = 0; n < ni * nj; ++n) s.addColumn(&run, &run + 1);
    s.finish();
    return s;
}

/// Voxels within @a r (index units) of voxel (ci, cj, ck).
VoxelSet makeBall(int32_t ci, int32_t cj, int32_t ck, int32_t r)
{
    VoxelSet s;
    s.reset(ci - r, cj - r, 2 * r + 1, 2 * r + 1);
    for (int32_t i = ci - r; i <= ci + r; ++i) {
        for (int32_t j = cj - r; j <= cj + r; ++j) {
            const int32_t d2 = (i - ci) * (i - ci) + (j - cj) * (j - cj);
            if (d2 > r * r) {
                s.addColumn(nullptr, nullptr);
                continue;
            }
            const int32_t half = int32_t(std::floor(std::sqrt(double(r * r - d2))));
            const Span run{ck - half, ck + half};
            s.addColumn(&run, &run + 1);
        }
    }
    s.finish();
    return s;
}

/// A tube along z with a floor and a gap: two runs in the wall columns, one in the
/// floor-only columns, nothing inside; long runs cross several leaves and z < 0.
VoxelSet makeHollow(int32_t i0, int32_t j0)
{
    VoxelSet s;
    s.reset(i0, j0, 7, 6);
    for (int32_t a = 0; a < 7; ++a) {
        for (int32_t b = 0; b < 6; ++b) {
            const bool wall = a == 0 || a == 6 || b == 0 || b == 5;
            const Span wallRuns[2] = {{-21, 3}, {6, 30}};
            const Span floorRun{-21, -19};
            if (wall) s.addColumn(wallRuns, wallRuns + 2);
            else if (a == 3 && b == 2) s.addColumn(nullptr, nullptr);
            else s.addColumn(&floorRun, &floorRun + 1);
        }
    }
    s.finish();
    return s;
}

/// Expect equal trees (topology and every active value), names and transforms.
template <typename GridT>
void expectSameGrid(const GridT& a, const GridT& b)
{
    EXPECT_EQ(a.getName(), b.getName());
    EXPECT_EQ(a.activeVoxelCount(), b.activeVoxelCount());
    EXPECT_TRUE(a.tree().hasSameTopology(b.tree()));
    EXPECT_EQ(a.background(), b.background());
    EXPECT_EQ(a.transform(), b.transform());
    EXPECT_EQ(a.getGridClass(), b.getGridClass());
    auto acc = b.getConstAccessor();
    size_t mismatches = 0;
    for (auto it = a.cbeginValueOn(); it; ++it) {
        if (!it.isVoxelValue()) {
            // Tiles: compare their value at the tile origin.
            if (acc.getValue(it.getCoord()) != *it || !acc.isValueOn(it.getCoord())) ++mismatches;
            continue;
        }
        if (acc.getValue(it.getCoord()) != *it || !acc.isValueOn(it.getCoord())) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0u);
}

/// Run a shell command; @return its standard output and error, and its exit status.
std::pair<std::string, int> runCommand(const std::string& cmd)
{
    std::string out;
    std::FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
    if (!p) return {"popen failed", -1};
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int status = ::pclose(p);
    return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

template <typename F>
std::string ioErrorOf(F&& f)
{
    try {
        f();
    } catch (const IoError& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected an IoError, got: " << e.what();
        return e.what();
    }
    ADD_FAILURE() << "expected an IoError";
    return {};
}

constexpr double H = 0.25; // mm

/// A small bed: four pellets (one empty), a small column and the density grid.
BedVdb makeBed(std::vector<VoxelSet>& sets)
{
    sets = {makeBox(-3, -2, 0, 4, 3, 5), makeBall(10, 10, 12, 5), VoxelSet{}, makeHollow(-20, 5)};
    std::vector<const VoxelSet*> solids;
    for (const auto& s : sets) solids.push_back(&s);
    BedVdb bed;
    bed.voxelSize = H;
    bed.pelletId = buildPelletIdGrid(solids, H);
    bed.container = buildObstacleGrid(Column(12, 8, 1, 1), H);
    bed.density = buildDensityGrid(*bed.pelletId);
    bed.metadata = {{"bed_file", "# bed\n[container]\nkind = \"column\"\ndiameter = 12 # mm, µ\n"},
                    {"seed", "42"},
                    {"container_kind", "column"},
                    {"container_diameter", "12"}};
    return bed;
}

} // namespace

TEST(VdbFile, PelletIdGridMatchesVoxelSets)
{
    const std::vector<VoxelSet> sets = {makeBox(-3, -2, -9, 4, 3, 5), makeBall(10, 10, 12, 5), VoxelSet{},
                                        makeHollow(-20, 5), makeBall(-8, -9, -10, 2)};
    std::vector<const VoxelSet*> solids;
    size_t total = 0;
    for (const auto& s : sets) {
        solids.push_back(&s);
        total += s.voxelCount();
    }
    auto grid = buildPelletIdGrid(solids, H);

    EXPECT_EQ(grid->getName(), "pellet_id");
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_UNKNOWN);
    EXPECT_EQ(grid->background(), 0);
    EXPECT_EQ(grid->voxelSize(), openvdb::Vec3d(H));
    EXPECT_TRUE(grid->indexToWorld(openvdb::Coord(2, -3, 7)).eq(openvdb::Vec3d(2.5 * H, -2.5 * H, 7.5 * H)));
    EXPECT_EQ(grid->activeVoxelCount(), total);

    // Every active voxel belongs to the solid its value names...
    std::vector<size_t> perId(sets.size() + 1, 0);
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        ASSERT_TRUE(it.isVoxelValue());
        const int32_t id = *it;
        ASSERT_GE(id, 1);
        ASSERT_LE(id, int32_t(sets.size()));
        const openvdb::Coord c = it.getCoord();
        EXPECT_TRUE(sets[id - 1].contains(c.x(), c.y(), c.z())) << id << " " << c;
        ++perId[id];
    }
    // ...and every solid is complete (ids stay n + 1 even after an empty set).
    for (size_t n = 0; n < sets.size(); ++n) EXPECT_EQ(perId[n + 1], sets[n].voxelCount()) << n;
    EXPECT_EQ(grid->tree().getValue(openvdb::Coord(-20 + 3, 5 + 2, 0)), 0); // the hole of the hollow set
    EXPECT_EQ(grid->tree().getValue(openvdb::Coord(-20, 5, -21)), 4);
}

TEST(VdbFile, PelletIdGridIsDeterministic)
{
    // Many touching pellets that share leaves, built with one thread and with all.
    std::vector<VoxelSet> sets;
    for (int32_t a = 0; a < 12; ++a)
        for (int32_t b = 0; b < 12; ++b)
            for (int32_t c = 0; c < 3; ++c) sets.push_back(makeBall(7 * a, 7 * b + (a % 2) * 3, 7 * c, 3));
    std::vector<const VoxelSet*> solids;
    for (const auto& s : sets) solids.push_back(&s);
    openvdb::Int32Grid::Ptr serial;
    tbb::task_arena one(1);
    one.execute([&] { serial = buildPelletIdGrid(solids, H); });
    auto parallel = buildPelletIdGrid(solids, H);
    expectSameGrid(*serial, *parallel);
}

TEST(VdbFile, OverlapThrowsNamingBothIds)
{
    // Sets 1 and 3 (ids 2 and 4) share one voxel; 0 and 2 have overlapping boxes only.
    const std::vector<VoxelSet> sets = {makeBall(0, 0, 0, 4), makeBox(20, 20, 20, 3, 3, 3),
                                        makeBall(7, 7, 0, 4), makeBox(22, 22, 22, 5, 1, 1),
                                        makeBox(40, 40, 40, 2, 2, 2)};
    ASSERT_EQ(sets[0].overlapCount(sets[2]), 0u);
    std::vector<const VoxelSet*> solids;
    for (const auto& s : sets) solids.push_back(&s);
    try {
        buildPelletIdGrid(solids, H);
        FAIL() << "expected an Error";
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("pellets 2 and 4"), std::string::npos) << msg;
        EXPECT_NE(msg.find("1 voxel"), std::string::npos) << msg;
    }

    // Without the intruder the same solids build.
    solids.erase(solids.begin() + 3);
    EXPECT_NO_THROW(buildPelletIdGrid(solids, H));
}

TEST(VdbFile, ObstacleGridOfColumnMatchesObstacleRuns)
{
    const double h = 0.5;
    const Column column(20, 10, 2, 1.5, {Tube{4, 0, 3}});
    auto grid = buildObstacleGrid(column, h);
    EXPECT_EQ(grid->getName(), "container");
    EXPECT_EQ(grid->transform(), *latticeTransform(h));

    // Sum of the runs over a box a few voxels wider than the bounds.
    const Bounds b = column.bounds();
    const int32_t i0 = int32_t(std::floor(b.min.x() / h)) - 3, i1 = int32_t(std::ceil(b.max.x() / h)) + 3;
    const int32_t k0 = int32_t(std::floor(b.min.z() / h)) - 3, k1 = int32_t(std::ceil(b.max.z() / h)) + 3;
    std::vector<Span> runs;
    size_t total = 0;
    auto acc = grid->getConstAccessor();
    size_t wrong = 0;
    for (int32_t i = i0; i <= i1; ++i) {
        for (int32_t j = i0; j <= i1; ++j) {
            runs.clear();
            column.obstacleRuns(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k0, h), h, k1 - k0 + 1, runs);
            for (const Span& s : runs) {
                total += size_t(s.length());
                for (int32_t k = s.z0; k <= s.z1; ++k)
                    if (!acc.isValueOn(openvdb::Coord(i, j, k0 + k))) ++wrong;
            }
        }
    }
    EXPECT_GT(total, 0u);
    EXPECT_EQ(grid->activeVoxelCount(), total);
    EXPECT_EQ(wrong, 0u);
    // Spot checks: base, wall, tube, free interior.
    auto at = [&](double x, double y, double z) {
        return acc.isValueOn(openvdb::Coord::floor(grid->worldToIndex(openvdb::Vec3d(x, y, z)) + openvdb::Vec3d(0.5)));
    };
    EXPECT_TRUE(at(0.25, 0.25, -0.75));
    EXPECT_TRUE(at(10.75, 0.25, 5.25));
    EXPECT_TRUE(at(4.25, 0.25, 5.25));
    EXPECT_FALSE(at(-4.25, 0.25, 5.25));
}

TEST(VdbFile, ObstacleGridOfFullSizeColumn)
{
    // 103 mm column at 0.2 mm: 521 x 521 x 600 voxels of bounds.
    const double h = 0.2;
    const Column column(103, 115, 0.6, 5);
    const auto start = std::chrono::steady_clock::now();
    auto grid = buildObstacleGrid(column, h);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const Bounds b = column.bounds();
    const int32_t i0 = int32_t(std::floor(b.min.x() / h)) - 2, i1 = int32_t(std::ceil(b.max.x() / h)) + 2;
    const int32_t k0 = int32_t(std::floor(b.min.z() / h)) - 2, k1 = int32_t(std::ceil(b.max.z() / h)) + 2;
    std::vector<Span> runs;
    size_t total = 0;
    for (int32_t i = i0; i <= i1; ++i)
        for (int32_t j = i0; j <= i1; ++j) {
            runs.clear();
            column.obstacleRuns(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k0, h), h, k1 - k0 + 1, runs);
            for (const Span& s : runs) total += size_t(s.length());
        }
    EXPECT_EQ(grid->activeVoxelCount(), total);
    const auto bbox = grid->evalActiveVoxelBoundingBox();
    std::cout << "[ info     ] obstacle grid of a 103 mm column at 0.2 mm: " << bbox.dim() << " voxels box, "
              << grid->activeVoxelCount() << " active, " << grid->tree().leafCount() << " leaves, "
              << grid->tree().activeTileCount() << " tiles, " << grid->memUsage() / 1e6 << " MB, built in "
              << seconds << " s\n";
    RecordProperty("build_seconds", std::to_string(seconds));
    EXPECT_LT(seconds, 10.0);
}

TEST(VdbFile, DensityGridMatchesPelletIdTopology)
{
    const std::vector<VoxelSet> sets = {makeBall(3, 3, 3, 4), makeHollow(-20, 5)};
    auto ids = buildPelletIdGrid({&sets[0], &sets[1]}, H);
    auto density = buildDensityGrid(*ids);
    EXPECT_EQ(density->getName(), "density");
    EXPECT_EQ(density->getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(density->background(), 0.0f);
    EXPECT_EQ(density->transform(), ids->transform());
    EXPECT_TRUE(density->tree().hasSameTopology(ids->tree()));
    EXPECT_EQ(density->activeVoxelCount(), ids->activeVoxelCount());
    for (auto it = density->cbeginValueOn(); it; ++it) ASSERT_EQ(*it, 1.0f);
    EXPECT_EQ(density->tree().getValue(openvdb::Coord(100, 100, 100)), 0.0f);
}

TEST(VdbFile, WriteThenReadGivesIdenticalGridsAndMetadata)
{
    TempDir dir;
    std::vector<VoxelSet> sets;
    BedVdb bed = makeBed(sets);
    bed.pelletId->setName("my ids"); // written under the canonical name anyway
    const std::string path = dir.file("bed.vdb");
    writeBedVdb(path, bed);
    EXPECT_EQ(dir.entryCount(), 1u); // no temporary left
    EXPECT_EQ(bed.pelletId->getName(), "my ids"); // the caller's grid is untouched
    EXPECT_FALSE((*bed.pelletId)["voxel_size_mm"]);
    bed.pelletId->setName("pellet_id");

    const BedVdb back = readBedVdb(path);
    EXPECT_EQ(back.voxelSize, H);
    ASSERT_TRUE(back.pelletId && back.container && back.density);
    expectSameGrid(*bed.pelletId, *back.pelletId);
    expectSameGrid(*bed.container, *back.container);
    expectSameGrid(*bed.density, *back.density);
    EXPECT_EQ(back.pelletId->metaValue<double>("voxel_size_mm"), H);
    EXPECT_EQ(back.density->metaValue<std::string>("vdbpack_version"), version());

    auto expected = bed.metadata;
    expected["vdbpack_version"] = version();
    EXPECT_EQ(back.metadata, expected);

    // Write what was read: the same bytes, but for the random UUID OpenVDB puts in
    // every file header (36 characters after the 21-byte preamble).
    const std::string again = dir.file("again.vdb");
    writeBedVdb(again, back);
    auto withoutUuid = [](std::string bytes) { return bytes.size() > 57 ? bytes.replace(21, 36, 36, '-') : bytes; };
    const std::string first = readFile(path), second = readFile(again);
    EXPECT_EQ(first.size(), second.size());
    EXPECT_TRUE(withoutUuid(first) == withoutUuid(second));
    std::cout << "[ info     ] small bed .vdb: " << fs::file_size(path) << " bytes\n";
}

TEST(VdbFile, WritesOnlyTheGridsThatAreSet)
{
    TempDir dir;
    BedVdb bed;
    bed.voxelSize = 0.5;
    bed.container = buildObstacleGrid(Column(6, 4, 1, 1), 0.5);
    const std::string path = dir.file("container-only.vdb");
    writeBedVdb(path, bed);
    const BedVdb back = readBedVdb(path);
    EXPECT_FALSE(back.pelletId);
    EXPECT_FALSE(back.density);
    ASSERT_TRUE(back.container);
    expectSameGrid(*bed.container, *back.container);
    EXPECT_EQ(back.voxelSize, 0.5);
    EXPECT_EQ(back.metadata.size(), 1u); // vdbpack_version only

    bed.voxelSize = 0;
    const std::string msg = ioErrorOf([&] { writeBedVdb(path, bed); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

TEST(VdbFile, VdbPrintListsTheGrids)
{
    const char* tool = "/usr/bin/vdb_print";
    ASSERT_TRUE(fs::exists(tool)) << tool << " is missing: install the Debian package libopenvdb-tools";
    TempDir dir;
    std::vector<VoxelSet> sets;
    const std::string path = dir.file("bed.vdb");
    writeBedVdb(path, makeBed(sets));
    const auto [out, status] = runCommand(std::string(tool) + " -l -m '" + path + "'");
    EXPECT_EQ(status, 0) << out;
    for (const char* word : {"pellet_id", "container", "density", "int32", "bool", "float", "voxel_size",
                             "vdbpack_version", "fog volume"})
        EXPECT_NE(out.find(word), std::string::npos) << word << " missing in:\n" << out;
}

TEST(VdbFile, PyOpenVdbReadsTheFile)
{
    const std::string python = "/usr/bin/python3";
    ASSERT_TRUE(fs::exists(python)) << python << " is missing: install the Debian package python3";
    const auto [probe, probeStatus] = runCommand(python + " -c 'import pyopenvdb'");
    ASSERT_EQ(probeStatus, 0) << "pyopenvdb does not import with " << python
                              << ": install the Debian package python3-openvdb\n" << probe;

    TempDir dir;
    std::vector<VoxelSet> sets;
    const std::string path = dir.file("bed.vdb");
    writeBedVdb(path, makeBed(sets));

    // Debian's pyopenvdb wraps only Bool, Float and Vec3S grids: it reads density and
    // container by name, and refuses pellet_id (and so readAll) with a TypeError.
    // Voxel (10, 10, 12) is the centre of the ball, pellet 2; (0, 0, -2) is in the base.
    const std::string script = "import sys, pyopenvdb as vdb\n"
                               "p = sys.argv[1]\n"
                               "d = vdb.read(p, 'density')\n"
                               "c = vdb.read(p, 'container')\n"
                               "print('grids', d.name, c.name)\n"
                               "print('density', d.getConstAccessor().getValue((10, 10, 12)), d.activeVoxelCount())\n"
                               "print('container', c.getConstAccessor().getValue((0, 0, -2)))\n"
                               "m = vdb.readMetadata(p)\n"
                               "print('voxel_size', m['voxel_size'], 'seed', m['seed'])\n"
                               "try:\n"
                               "    g = vdb.read(p, 'pellet_id')\n"
                               "    print('pellet_id', g.name, g.getConstAccessor().getValue((10, 10, 12)))\n"
                               "except TypeError as e:\n"
                               "    print('pellet_id unsupported:', e)\n";
    const std::string scriptPath = dir.file("read.py");
    writeFileAtomic(scriptPath, script);
    const auto [out, status] = runCommand(python + " '" + scriptPath + "' '" + path + "'");
    ASSERT_EQ(status, 0) << out;
    size_t active = 0;
    for (const auto& s : sets) active += s.voxelCount();
    EXPECT_NE(out.find("grids density container"), std::string::npos) << out;
    EXPECT_NE(out.find("density 1.0 " + std::to_string(active)), std::string::npos) << out;
    EXPECT_NE(out.find("container True"), std::string::npos) << out;
    EXPECT_NE(out.find("voxel_size 0.25 seed 42"), std::string::npos) << out;
    const bool idsRead = out.find("pellet_id pellet_id 2") != std::string::npos;
    const bool idsRefused = out.find("Tree_int32_5_4_3 is not a supported") != std::string::npos;
    EXPECT_TRUE(idsRead || idsRefused) << out;
}

TEST(VdbFile, ReadMissingFileNamesIt)
{
    TempDir dir;
    const std::string path = dir.file("missing.vdb");
    const std::string msg = ioErrorOf([&] { readBedVdb(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
}

TEST(VdbFile, ReadTextFileNamedVdbFails)
{
    TempDir dir;
    const std::string path = dir.file("text.vdb");
    writeFileAtomic(path, "this is not a volume\n");
    const std::string msg = ioErrorOf([&] { readBedVdb(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("OpenVDB"), std::string::npos) << msg;
}

TEST(VdbFile, ReadFileWithOnlyAnUnrelatedGridFails)
{
    TempDir dir;
    const std::string path = dir.file("other.vdb");
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("surface");
    grid->setTransform(latticeTransform(H));
    grid->tree().setValue(openvdb::Coord(1, 2, 3), 1.0f);
    openvdb::io::File(path).write({grid});
    const std::string msg = ioErrorOf([&] { readBedVdb(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("none of the grids"), std::string::npos) << msg;
}

TEST(VdbFile, ReadNonUniformVoxelSizeFails)
{
    TempDir dir;
    const std::string path = dir.file("scaled.vdb");
    auto grid = openvdb::Int32Grid::create(0);
    grid->setName("pellet_id");
    auto xform = latticeTransform(H);
    xform->preScale(openvdb::Vec3d(1.0, 2.0, 1.0));
    grid->setTransform(xform);
    grid->tree().setValue(openvdb::Coord(1, 2, 3), 1);
    openvdb::io::File(path).write({grid});
    const std::string msg = ioErrorOf([&] { readBedVdb(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("non-uniform"), std::string::npos) << msg;
}

TEST(VdbFile, ReadDifferentVoxelSizesOrWrongTypeFails)
{
    TempDir dir;
    const std::string path = dir.file("mixed.vdb");
    auto ids = openvdb::Int32Grid::create(0);
    ids->setName("pellet_id");
    ids->setTransform(latticeTransform(0.2));
    auto walls = openvdb::BoolGrid::create(false);
    walls->setName("container");
    walls->setTransform(latticeTransform(0.25));
    openvdb::io::File(path).write({ids, walls});
    std::string msg = ioErrorOf([&] { readBedVdb(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("voxel size"), std::string::npos) << msg;

    auto floats = openvdb::FloatGrid::create(0.0f);
    floats->setName("pellet_id");
    floats->setTransform(latticeTransform(0.2));
    openvdb::io::File(path).write({floats});
    msg = ioErrorOf([&] { readBedVdb(path); });
    EXPECT_NE(msg.find("pellet_id"), std::string::npos) << msg;
    EXPECT_NE(msg.find("int32"), std::string::npos) << msg;
}

TEST(VdbFile, WriteIntoMissingFolderNamesFile)
{
    TempDir dir;
    std::vector<VoxelSet> sets;
    const std::string path = dir.file("no-such-folder/bed.vdb");
    const std::string msg = ioErrorOf([&] { writeBedVdb(path, makeBed(sets)); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::strerror(ENOENT)), std::string::npos) << msg;
}
