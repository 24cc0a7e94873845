/// @file io/PelletsCsvTest.cpp
/// @brief pellets.csv round trip and errors, and the atomic file writer it relies on.
#include <vdbpack/Error.h>
#include <vdbpack/Files.h>
#include <vdbpack/io/PelletsCsv.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>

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
                ("vdbpack-csv-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(mPath);
        fs::create_directories(mPath);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(mPath, ec);
    }
    std::string file(const std::string& name) const { return (mPath / name).string(); }
    /// @return the names of the files in the folder
    std::vector<std::string> entries() const
    {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(mPath)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    fs::path mPath;
};

uint64_t bits(double v)
{
    uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

/// @return the message of the IoError @a f throws (fails the test when it throws nothing)
template <typename F>
std::string ioErrorOf(F&& f)
{
    try {
        f();
    } catch (const IoError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an IoError";
    return {};
}

std::string csvWithRow(const std::string& row)
{
    return "id,kind,shape,x_mm,y_mm,z_mm,qw,qx,qy,qz\n"
           "1,ring,ring,1,2,3,1,0,0,0\n" +
           row + "\n";
}

} // namespace

TEST(AtomicFile, WritesAndReadsBack)
{
    TempDir dir;
    const std::string path = dir.file("a.txt");
    writeFileAtomic(path, "first");
    writeFileAtomic(path, std::string("second\0with nul", 15));
    EXPECT_EQ(readFile(path), std::string("second\0with nul", 15));
    writeFileAtomic(path, "");
    EXPECT_EQ(readFile(path), "");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"}); // no temporary left
}

TEST(AtomicFile, ExistingTargetUntouchedWhenWriterThrows)
{
    TempDir dir;
    const std::string path = dir.file("bed.vdb");
    writeFileAtomic(path, "old contents");
    std::string tmpSeen;
    EXPECT_THROW(writeAtomic(path,
                             [&](const std::string& tmp) {
                                 tmpSeen = tmp;
                                 std::FILE* f = std::fopen(tmp.c_str(), "wb");
                                 ASSERT_NE(f, nullptr);
                                 std::fputs("half writ", f);
                                 std::fclose(f);
                                 throw std::runtime_error("writer failed");
                             }),
                 std::runtime_error);
    EXPECT_EQ(readFile(path), "old contents");
    EXPECT_EQ(fs::path(tmpSeen).parent_path(), fs::path(path).parent_path());
    EXPECT_NE(tmpSeen.find("bed.vdb.tmp-" + std::to_string(::getpid()) + "-"), std::string::npos) << tmpSeen;
    EXPECT_FALSE(fs::exists(tmpSeen));
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"bed.vdb"});
}

TEST(AtomicFile, ErrorsNameFileAndReason)
{
    TempDir dir;
    const std::string missing = dir.file("no-such-file.txt");
    std::string msg = ioErrorOf([&] { readFile(missing); });
    EXPECT_NE(msg.find(missing), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::strerror(ENOENT)), std::string::npos) << msg;

    const std::string inMissingFolder = dir.file("no-such-folder/out.txt");
    msg = ioErrorOf([&] { writeFileAtomic(inMissingFolder, "x"); });
    EXPECT_NE(msg.find(inMissingFolder), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::strerror(ENOENT)), std::string::npos) << msg;

    msg = ioErrorOf([&] { writeAtomic(dir.file("never.txt"), [](const std::string&) {}); });
    EXPECT_NE(msg.find("never.txt"), std::string::npos) << msg;
    EXPECT_TRUE(dir.entries().empty());
}

TEST(PelletsCsv, HeaderAndFormat)
{
    TempDir dir;
    const std::string path = dir.file("pellets.csv");
    PelletRecord p;
    p.id = 1;
    p.kind = "ring";
    p.shape = "ring";
    p.pose.com = Vec3d(0.1, -2, 3.5);
    p.pose.rotation = Quatd(1, 0, 0, 0);
    writePelletsCsv(path, {p});
    EXPECT_EQ(readFile(path), "id,kind,shape,x_mm,y_mm,z_mm,qw,qx,qy,qz\n"
                              "1,ring,ring,0.10000000000000001,-2,3.5,1,0,0,0\n");
    writePelletsCsv(path, {});
    EXPECT_EQ(readFile(path), "id,kind,shape,x_mm,y_mm,z_mm,qw,qx,qy,qz\n");
    EXPECT_TRUE(readPelletsCsv(path).empty());
}

TEST(PelletsCsv, RoundTripIsBitwiseExact)
{
    TempDir dir;
    const std::string path = dir.file("pellets.csv");
    std::vector<double> values = {0.1, 1.0 / 3.0, -0.0, 0.0, 5e-324, DBL_MIN, DBL_MAX, -DBL_MAX,
                                  std::nextafter(1.0, 2.0), 123456789.123456789, -1e-300};
    std::mt19937_64 rng(12345);
    while (values.size() < 7 * 40) {
        const uint64_t b = rng();
        double v;
        std::memcpy(&v, &b, sizeof v);
        if (std::isfinite(v)) values.push_back(v);
    }
    std::vector<PelletRecord> pellets;
    for (size_t n = 0; n * 7 < values.size(); ++n) {
        PelletRecord p;
        p.id = int(n + 1);
        p.kind = n % 3 == 0 ? "ring, large" : n % 3 == 1 ? "say \"cyl\"" : "sphere";
        p.shape = n % 2 ? "ring" : "mesh";
        p.pose.com = Vec3d(values[7 * n], values[7 * n + 1], values[7 * n + 2]);
        p.pose.rotation = Quatd(values[7 * n + 3], values[7 * n + 4], values[7 * n + 5], values[7 * n + 6]);
        pellets.push_back(p);
    }
    writePelletsCsv(path, pellets);
    const auto back = readPelletsCsv(path);
    ASSERT_EQ(back.size(), pellets.size());
    for (size_t n = 0; n < pellets.size(); ++n) {
        EXPECT_EQ(back[n].id, pellets[n].id);
        EXPECT_EQ(back[n].kind, pellets[n].kind);
        EXPECT_EQ(back[n].shape, pellets[n].shape);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(bits(back[n].pose.com[c]), bits(pellets[n].pose.com[c])) << n;
        EXPECT_EQ(bits(back[n].pose.rotation.w()), bits(pellets[n].pose.rotation.w())) << n;
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(bits(back[n].pose.rotation.vec()[c]), bits(pellets[n].pose.rotation.vec()[c])) << n;
    }
}

TEST(PelletsCsv, MalformedRowsNameFileAndLine)
{
    TempDir dir;
    const std::string path = dir.file("pellets.csv");
    struct Case {
        std::string row, expect;
    };
    const std::vector<Case> cases = {
        {"2,ring,ring,1,2,3,1,0,0", "expected 10"},
        {"2,ring,ring,1,2,3,1,0,0,0,7", "expected 10"},
        {"2,ring,ring,1,2,abc,1,0,0,0", "z_mm must be a number"},
        {"2,ring,ring,1,2,3,1,0,0,", "qz must be a number"},
        {"2,ring,ring,1,2,3 ,1,0,0,0", "z_mm must be a number"},
        {"x,ring,ring,1,2,3,1,0,0,0", "id must be a positive integer"},
        {"0,ring,ring,1,2,3,1,0,0,0", "id must be a positive integer"},
        {"1,ring,ring,1,2,3,1,0,0,0", "appears twice"},
        {"2,\"ring,ring,1,2,3,1,0,0,0", "quoted"},
    };
    for (const Case& c : cases) {
        writeFileAtomic(path, csvWithRow(c.row));
        const std::string msg = ioErrorOf([&] { readPelletsCsv(path); });
        EXPECT_NE(msg.find(path + ":3:"), std::string::npos) << c.row << " -> " << msg;
        EXPECT_NE(msg.find(c.expect), std::string::npos) << c.row << " -> " << msg;
    }

    writeFileAtomic(path, "id,kind,shape,x,y,z,qw,qx,qy,qz\n");
    std::string msg = ioErrorOf([&] { readPelletsCsv(path); });
    EXPECT_NE(msg.find(path + ":1:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("header"), std::string::npos) << msg;

    writeFileAtomic(path, "");
    msg = ioErrorOf([&] { readPelletsCsv(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;

    msg = ioErrorOf([&] { readPelletsCsv(dir.file("missing.csv")); });
    EXPECT_NE(msg.find("missing.csv"), std::string::npos) << msg;
}

TEST(PelletsCsv, AcceptsCrLfAndBlankLines)
{
    TempDir dir;
    const std::string path = dir.file("pellets.csv");
    writeFileAtomic(path, "id,kind,shape,x_mm,y_mm,z_mm,qw,qx,qy,qz\r\n"
                          "3,\"a \"\"b\"\", c\",ring,1,2,3,0.5,0.5,0.5,0.5\r\n"
                          "\r\n");
    const auto back = readPelletsCsv(path);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].id, 3);
    EXPECT_EQ(back[0].kind, "a \"b\", c");
    EXPECT_EQ(back[0].pose.com, Vec3d(1, 2, 3));
    EXPECT_EQ(back[0].pose.rotation.w(), 0.5);
}

TEST(PelletsCsv, RefusesLineBreakInNames)
{
    TempDir dir;
    const std::string path = dir.file("pellets.csv");
    writeFileAtomic(path, "untouched");
    PelletRecord p;
    p.id = 1;
    p.kind = "two\nlines";
    const std::string msg = ioErrorOf([&] { writePelletsCsv(path, {p}); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_EQ(readFile(path), "untouched");
}

TEST(PoseTable, ReadsPelletsCsvAndOtherToolsTables)
{
    TempDir dir;
    // Our own pellets.csv reads as a pose table with kinds.
    const std::string ours = dir.file("pellets.csv");
    PelletRecord p;
    p.id = 1;
    p.kind = "HC4";
    p.shape = "ring";
    p.pose.com = Vec3d(1, 2, 3);
    p.pose.rotation = Quatd(0.5, 0.5, 0.5, 0.5);
    writePelletsCsv(ours, {p});
    PoseTable t = readPoseTable(ours);
    ASSERT_EQ(t.pellets.size(), 1u);
    EXPECT_TRUE(t.hasKind);
    EXPECT_EQ(t.pellets[0].kind, "HC4");
    EXPECT_EQ(t.pellets[0].shape, "ring");
    EXPECT_EQ(t.pellets[0].pose.com, Vec3d(1, 2, 3));
    EXPECT_EQ(t.lines[0], 2u);

    // Another tool's table: ids from 0, columns in another order, an extra column,
    // spaces after the commas, a quaternion that is not quite unit.
    const std::string other = dir.file("poses.csv");
    writeFileAtomic(other, "x_mm,id,y_mm,z_mm,radius,qw,qx,qy,qz\n"
                           "1.5, 0, -2, 6.35, 6.35, 2, 0, 0, 0\n"
                           "\n"
                           "3,7,4,5,6.35,0,0,0.6,0.8\n");
    t = readPoseTable(other);
    ASSERT_EQ(t.pellets.size(), 2u);
    EXPECT_FALSE(t.hasKind);
    EXPECT_EQ(t.pellets[0].id, 0);
    EXPECT_EQ(t.pellets[1].id, 7);
    EXPECT_EQ(t.pellets[0].kind, "");
    EXPECT_EQ(t.pellets[0].pose.com, Vec3d(1.5, -2, 6.35));
    EXPECT_DOUBLE_EQ(t.pellets[0].pose.rotation.w(), 1.0); // normalised
    EXPECT_DOUBLE_EQ(t.pellets[1].pose.rotation.z(), 0.8);
    EXPECT_EQ(t.lines[1], 4u);
}

TEST(PoseTable, ErrorsNameFileLineAndColumn)
{
    TempDir dir;
    const std::string path = dir.file("poses.csv");
    const std::string header = "id,x_mm,y_mm,z_mm,qw,qx,qy,qz\n";
    struct Case {
        std::string text, expect;
    };
    const std::vector<Case> cases = {
        {"id,x_mm,y_mm,z_mm,qw,qx,qy\n0,1,2,3,1,0,0\n", ":1: the header has no column qz"},
        {"id,x,y,z,qw,qx,qy,qz\n", ":1: the header has no column x_mm"},
        {header + "0,1,2,3,1,0,0\n", ":2: expected 8 comma-separated fields"},
        {header + "0,1,2,3,1,0,0,0\n1,1,abc,3,1,0,0,0\n", ":3: column y_mm (field 3) must be a finite number, found \"abc\""},
        {header + "0,1,2,nan,1,0,0,0\n", ":2: column z_mm (field 4) must be a finite number"},
        {header + "0,1,2,3,1,0,0,\n", ":2: column qz (field 8) must be a finite number"},
        {header + "0.5,1,2,3,1,0,0,0\n", ":2: column id (field 1) must be an integer"},
        {header + "4,1,2,3,1,0,0,0\n4,1,2,3,1,0,0,0\n", ":3: pellet id 4 appears twice"},
        {header + "4,1,2,3,0,0,0,0\n", ":2: columns qw,qx,qy,qz: the quaternion (0, 0, 0, 0) has zero length"},
        {header, ": the table has a header but no pellets"},
        {"", ": empty file"},
    };
    for (const Case& c : cases) {
        writeFileAtomic(path, c.text);
        const std::string msg = ioErrorOf([&] { readPoseTable(path); });
        EXPECT_NE(msg.find(path + c.expect), std::string::npos) << c.text << " -> " << msg;
    }
    const std::string msg = ioErrorOf([&] { readPoseTable(dir.file("missing.csv")); });
    EXPECT_NE(msg.find("missing.csv"), std::string::npos) << msg;
}
