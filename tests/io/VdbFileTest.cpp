/// @file io/VdbFileTest.cpp
/// @brief The bed .vdb file: round trip, errors, and the file read by Debian's vdb_print
/// and by pyopenvdb (the grids themselves: tests/grid/GridBuildTest.cpp).
#include <vdbpack/Error.h>
#include <vdbpack/Version.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/VdbFile.h>

#include "grid/GridTestUtil.h"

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
using namespace vdbpack::test;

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

TEST(VdbFile, HeaderListsTheGridsWithoutTheirTreesAndOneGridReadsWhole)
{
    TempDir dir;
    std::vector<VoxelSet> sets;
    const BedVdb bed = makeBed(sets);
    const std::string path = dir.file("bed.vdb");
    writeBedVdb(path, bed);

    const VdbHeader hdr = readVdbHeader(path);
    std::vector<std::string> names;
    for (const auto& g : hdr.grids) names.push_back(g->getName());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"container", "density", "pellet_id"}));
    ASSERT_NE(hdr.grid("pellet_id"), nullptr);
    EXPECT_EQ(hdr.grid("pellet_id")->valueType(), "int32");
    EXPECT_EQ(hdr.grid("pellet_id")->activeVoxelCount(), 0u); // no tree read
    EXPECT_EQ(hdr.grid("porosity"), nullptr);
    ASSERT_TRUE((*hdr.metadata)["seed"]);
    EXPECT_EQ(metadataText(*(*hdr.metadata)["seed"]), "42");
    EXPECT_EQ(metadataText(*(*hdr.metadata)["voxel_size"]), "0.25");

    const openvdb::GridBase::Ptr ids = readVdbGrid(path, "pellet_id");
    ASSERT_TRUE(ids);
    EXPECT_EQ(ids->activeVoxelCount(), bed.pelletId->activeVoxelCount());

    // Missing files and folders are named, as for readBedVdb().
    for (const std::string& bad : {dir.file("missing.vdb"), dir.file("")}) {
        try {
            readVdbHeader(bad);
            ADD_FAILURE() << bad << " was read";
        } catch (const IoError& e) {
            EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos) << e.what();
        }
    }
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

TEST(VdbFile, LengthsAndOffsetsBeyondTheFileAreRefusedBeforeOpenVdbTrustsThem)
{
    // OpenVDB allocates what a length in the file says and seeks where an offset says
    // (found by tests/fuzz/fuzz_vdb_header: a 3 kB file had it allocate 2 GB).
    TempDir dir;
    std::vector<VoxelSet> sets;
    const std::string good = dir.file("good.vdb");
    writeBedVdb(good, makeBed(sets));
    const std::string bytes = readFile(good);
    auto corrupt = [&](const std::string& name, const std::string& after, size_t offset, const std::string& value) {
        std::string b = bytes;
        const size_t at = b.find(after);
        EXPECT_NE(at, std::string::npos) << after;
        b.replace(at + after.size() + offset, value.size(), value);
        writeFileAtomic(dir.file(name), b);
        return dir.file(name);
    };
    // The value size of the metadata "seed" (a string "42"): 2 GB.
    const std::string seedType = std::string("seed\x06\0\0\0string", 14);
    const std::string bigValue = corrupt("big-value.vdb", seedType, 0, std::string("\xf0\xff\xff\x7f", 4));
    for (auto read : {+[](const std::string& p) { readVdbHeader(p); }, +[](const std::string& p) { readVdbGrid(p, "pellet_id"); }}) {
        const std::string msg = ioErrorOf([&] { read(bigValue); });
        EXPECT_NE(msg.find(bigValue), std::string::npos) << msg;
        EXPECT_NE(msg.find("metadata value of 2147483632 bytes, more than the file has left"), std::string::npos) << msg;
    }
    // A double that says it has 12 bytes: OpenVDB would read 8 and the rest out of step.
    const std::string voxelType = std::string("voxel_size\x06\0\0\0double", 20);
    const std::string outOfStep = corrupt("out-of-step.vdb", voxelType, 0, std::string("\x0c\0\0\0", 4));
    const std::string stepMsg = ioErrorOf([&] { readVdbHeader(outOfStep); });
    EXPECT_NE(stepMsg.find("a double metadata value of 12 bytes, not 8"), std::string::npos) << stepMsg;
    // A bool metadata value that is neither 0 nor 1.
    {
        openvdb::MetaMap meta;
        meta.insertMeta("flag", openvdb::BoolMetadata(true));
        openvdb::GridPtrVec grids{openvdb::FloatGrid::create()};
        openvdb::io::File(dir.file("bool.vdb")).write(grids, meta);
        std::string b = readFile(dir.file("bool.vdb"));
        const std::string flag = std::string("flag\x04\0\0\0bool\x01\0\0\0", 16);
        const size_t at = b.find(flag);
        ASSERT_NE(at, std::string::npos);
        b[at + flag.size()] = char(41);
        writeFileAtomic(dir.file("bad-bool.vdb"), b);
        const std::string boolMsg = ioErrorOf([&] { readVdbHeader(dir.file("bad-bool.vdb")); });
        EXPECT_NE(boolMsg.find("a bool metadata value 41, not 0 or 1"), std::string::npos) << boolMsg;
    }
    // The first grid's offset (after its type name and an empty instance parent) beyond the end.
    const std::string far = std::string("\xff\xff\xff\x00\0\0\0\0", 8);
    const std::string badOffset = corrupt("bad-offset.vdb", "_5_4_3", 4, far);
    const std::string msg = ioErrorOf([&] { readVdbHeader(badOffset); });
    EXPECT_NE(msg.find(badOffset), std::string::npos) << msg;
    EXPECT_NE(msg.find("grid 1's offsets 16777215"), std::string::npos) << msg;
    // The file itself reads.
    EXPECT_EQ(readVdbHeader(good).grids.size(), 3u);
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
