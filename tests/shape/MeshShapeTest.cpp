/// @file tests/shape/MeshShapeTest.cpp
/// @brief Mesh pellets and mesh vessels: loading (STL binary/ascii, OBJ, PLY) and its
/// errors, integral properties against analytic values, the voxelised volume of a mesh
/// cylinder, insideRuns() against contains(), and a cylinder vessel against a Column.
#include <vdbpack/Error.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/shape/AnalyticShapes.h>
#include <vdbpack/shape/MeshShape.h>
#include <vdbpack/shape/TriangleMesh.h>

#include "shape/MeshTestUtil.h"

#include <gtest/gtest.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

using namespace vdbpack;
namespace fs = std::filesystem;

namespace {

constexpr double PI = M_PI;

/// A scratch directory for the files a test writes, removed at the end of the test.
class TempDir {
public:
    explicit TempDir(const std::string& tag)
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        mPath = fs::temp_directory_path() /
                ("vdbpack-mesh-" + std::string(info ? info->name() : "x") + "-" + tag + "-" +
                 std::to_string(std::random_device{}()));
        fs::create_directories(mPath);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(mPath, ec);
    }
    std::string file(const std::string& name) const { return (mPath / name).string(); }

private:
    fs::path mPath;
};

/// Box [lo, hi], outward oriented.
TriangleMesh makeBoxMesh(const Vec3d& lo, const Vec3d& hi)
{
    TriangleMesh m;
    for (int k = 0; k < 8; ++k)
        m.points.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    // Faces as quads (a, b, c, d), counter-clockwise seen from outside.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        m.triangles.push_back({uint32_t(q[0]), uint32_t(q[1]), uint32_t(q[2])});
        m.triangles.push_back({uint32_t(q[0]), uint32_t(q[2]), uint32_t(q[3])});
    }
    return m;
}

/// L-shaped prism along z over [0, h]: the square [0, a]^2 minus [b, a] x [b, a].
TriangleMesh makeLPrism(double a, double b, double h)
{
    const std::vector<Eigen::Vector2d> outline = {{0, 0}, {a, 0}, {a, b}, {b, b}, {b, a}, {0, a}};
    TriangleMesh m;
    for (const auto& q : outline) m.points.emplace_back(q.x(), q.y(), 0.0);
    for (const auto& q : outline) m.points.emplace_back(q.x(), q.y(), h);
    const uint32_t n = uint32_t(outline.size());
    for (uint32_t k = 0; k < n; ++k) {
        const uint32_t k1 = (k + 1) % n;
        m.triangles.push_back({k, k1, n + k1});
        m.triangles.push_back({k, n + k1, n + k});
    }
    // Caps: the L split into triangles (0,1,2) (0,2,3) (0,3,4) (0,4,5).
    for (uint32_t k = 1; k + 1 < n; ++k) {
        m.triangles.push_back({0, k + 1, k});          // bottom, facing -z
        m.triangles.push_back({n, n + k, n + k + 1});  // top, facing +z
    }
    return m;
}

TriangleMesh translated(TriangleMesh m, const Vec3d& t)
{
    for (Vec3d& p : m.points) p += t;
    return m;
}

void writeObj(const std::string& path, const TriangleMesh& m, const std::string& comment = "test mesh")
{
    std::ofstream os(path);
    char line[128];
    os << "# " << comment << "\no mesh\n";
    for (const Vec3d& p : m.points) {
        std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
        os << line;
    }
    for (const auto& t : m.triangles) os << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

void writePly(const std::string& path, const TriangleMesh& m)
{
    std::ofstream os(path);
    os << "ply\nformat ascii 1.0\nelement vertex " << m.points.size()
       << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
       << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    char line[128];
    for (const Vec3d& p : m.points) {
        std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p.x(), p.y(), p.z());
        os << line;
    }
    for (const auto& t : m.triangles) os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

/// Volume and area of the n-gon prism makeCylinderMesh(d, h, n) builds.
double polygonCylinderVolume(double d, double h, int n)
{
    return 0.5 * n * 0.25 * d * d * std::sin(2 * PI / n) * h;
}
double polygonCylinderArea(double d, double h, int n)
{
    const double r = 0.5 * d, side = 2 * r * std::sin(PI / n);
    return 2 * 0.5 * n * r * r * std::sin(2 * PI / n) + n * side * h;
}

/// Call @a f and return the MeshError message, or fail.
template <typename F>
std::string meshErrorOf(F&& f)
{
    try {
        f();
    } catch (const MeshError& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected MeshError, got: " << e.what();
        return {};
    }
    ADD_FAILURE() << "expected MeshError, nothing thrown";
    return {};
}

Quatd randomRotation(std::mt19937& rng)
{
    std::normal_distribution<double> g(0.0, 1.0);
    Quatd q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    return q;
}

/// Compare insideRuns() with contains() sample by sample over random lines through
/// the bounding sphere; @return the number of samples checked.
size_t checkRandomLines(const Shape& shape, unsigned seed, int lines)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1.0);
    const double R = shape.boundingRadius();
    size_t checked = 0;
    std::vector<Span> runs;
    for (int l = 0; l < lines; ++l) {
        const Vec3d dir = Vec3d(g(rng), g(rng), g(rng)).normalized();
        const Vec3d origin(1.3 * R * u(rng), 1.3 * R * u(rng), 1.3 * R * u(rng));
        const double dt = (l % 4 == 0 ? 0.01 : 0.02 + 0.2 * u01(rng)) * R;
        const double t0 = -1.5 * R + 0.3 * R * u(rng);
        const int n = int(3.0 * R / dt);
        runs.assign(1, Span{-5, -5});  // existing content must be kept
        shape.insideRuns(origin, dir, t0, dt, n, runs);
        EXPECT_EQ(runs.front(), (Span{-5, -5}));
        std::vector<char> inRun(size_t(n), 0);
        int last = -2;
        for (size_t r = 1; r < runs.size(); ++r) {
            EXPECT_LE(runs[r].z0, runs[r].z1);
            EXPECT_GT(runs[r].z0, last + 1) << "runs must be sorted, disjoint, not adjacent";
            last = runs[r].z1;
            for (int k = std::max(runs[r].z0, 0); k <= std::min(runs[r].z1, n - 1); ++k) inRun[size_t(k)] = 1;
            EXPECT_GE(runs[r].z0, 0);
            EXPECT_LT(runs[r].z1, n);
        }
        for (int k = 0; k < n; ++k) {
            const Vec3d p = origin + (t0 + k * dt) * dir;
            if (bool(inRun[size_t(k)]) != shape.contains(p)) {
                ADD_FAILURE() << "line " << l << " sample " << k << ": insideRuns says "
                              << int(inRun[size_t(k)]) << ", contains says " << !inRun[size_t(k)];
                return checked;
            }
            ++checked;
        }
    }
    return checked;
}

/// Compare obstacleRuns() with isObstacle() sample by sample over random vertical lines
/// through the bounds; @return the number of obstacle samples seen.
size_t checkObstacleRuns(const Container& c, unsigned seed, int lines)
{
    std::mt19937 rng(seed);
    const Bounds b = c.bounds();
    std::uniform_real_distribution<double> ux(b.min.x() - 1, b.max.x() + 1),
        uy(b.min.y() - 1, b.max.y() + 1), u01(0.0, 1.0);
    size_t hits = 0;
    std::vector<Span> runs;
    for (int l = 0; l < lines; ++l) {
        const double x = ux(rng), y = uy(rng);
        const double dz = (0.05 + 0.5 * u01(rng)) * (l % 2 ? 1.0 : 0.3);
        const double z0 = b.min.z() - 2 + u01(rng);
        const int n = int((b.max.z() - b.min.z() + 4) / dz);
        runs.assign(1, Span{-5, -5});
        c.obstacleRuns(x, y, z0, dz, n, runs);
        std::vector<char> hit(size_t(n), 0);
        int last = -2;
        for (size_t r = 1; r < runs.size(); ++r) {
            if (runs[r].z0 <= last + 1 || runs[r].z0 > runs[r].z1 || runs[r].z0 < 0 || runs[r].z1 >= n) {
                ADD_FAILURE() << "bad run [" << runs[r].z0 << ", " << runs[r].z1 << "] on line " << l;
                return hits;
            }
            last = runs[r].z1;
            for (int k = runs[r].z0; k <= runs[r].z1; ++k) hit[size_t(k)] = 1;
        }
        for (int k = 0; k < n; ++k) {
            const bool o = c.isObstacle(Vec3d(x, y, z0 + double(k) * dz));
            if (o != bool(hit[size_t(k)])) {
                ADD_FAILURE() << "line " << l << " (" << x << ", " << y << ") sample " << k
                              << ": isObstacle " << o;
                return hits;
            }
            hits += o;
        }
    }
    return hits;
}

std::string exampleMesh(const std::string& name)
{
    return std::string(VDBPACK_SOURCE_DIR) + "/data/meshes/" + name;
}

/// The example meshes of data/meshes, built once for all tests.
const MeshShape& exampleCylinder()
{
    static const MeshShape shape(exampleMesh("cylinder-5x5.stl"));
    return shape;
}
const MeshShape& exampleTrilobe()
{
    static const MeshShape shape(exampleMesh("trilobe-1.6x6.obj"));
    return shape;
}

/// Cross-section area (mm^2) of a trilobe of touching lobes of diameter dl: three
/// 300-degree sectors plus the triangle through the centres (side dl).
double trilobeArea(double dl) { return 3 * (5.0 / 6) * PI * 0.25 * dl * dl + std::sqrt(3.0) / 4 * dl * dl; }

} // namespace

// ---------------------------------------------------------------------------------------
// Integral properties

TEST(MeshProperties, BoxVolumeAreaCentroid)
{
    const Vec3d lo(1.0, -2.0, 0.5), hi(4.0, 3.0, 2.5);  // 3 x 5 x 2
    const MeshProperties p = meshProperties(makeBoxMesh(lo, hi));
    EXPECT_NEAR(p.volume, 30.0, 1e-12);
    EXPECT_NEAR(p.area, 2 * (15.0 + 10.0 + 6.0), 1e-12);
    EXPECT_NEAR((p.centroid - 0.5 * (lo + hi)).norm(), 0.0, 1e-12);
    // Second moments of a box: a^2 / 12 on the diagonal.
    EXPECT_NEAR(p.covariance(0, 0), 9.0 / 12, 1e-12);
    EXPECT_NEAR(p.covariance(1, 1), 25.0 / 12, 1e-12);
    EXPECT_NEAR(p.covariance(2, 2), 4.0 / 12, 1e-12);
    EXPECT_NEAR(p.covariance(0, 1), 0.0, 1e-12);
}

TEST(MeshProperties, LShapedPrismCentroidIsNotTheBoxCentre)
{
    // Square 4 x 4 minus its 2 x 2 corner, 3 mm high: area 12, centroid by parts.
    const double a = 4, b = 2, h = 3;
    const MeshProperties p = meshProperties(makeLPrism(a, b, h));
    const double area2d = a * a - (a - b) * (a - b);
    const double cx = (a * a * 0.5 * a - (a - b) * (a - b) * 0.5 * (a + b)) / area2d;
    EXPECT_NEAR(p.volume, area2d * h, 1e-12);
    EXPECT_NEAR(p.area, 2 * area2d + 4 * a * h, 1e-12);
    EXPECT_NEAR(p.centroid.x(), cx, 1e-12);
    EXPECT_NEAR(p.centroid.y(), cx, 1e-12);
    EXPECT_NEAR(p.centroid.z(), 0.5 * h, 1e-12);
    EXPECT_LT(cx, 0.5 * a - 0.3);  // clearly off the bounding-box centre
}

TEST(MeshProperties, OffCentreCylinderFromFile)
{
    TempDir dir("off");
    const double d = 6, h = 4;
    const int n = 128;
    const Vec3d t(3.0, -2.0, 7.5);
    const std::string path = dir.file("off-centre.stl");
    writeStl(path, translated(makeCylinderMesh(d, h, n), t), true);

    const MeshShape shape(path);
    EXPECT_NEAR(shape.volume(), polygonCylinderVolume(d, h, n), 1e-4);
    EXPECT_NEAR(shape.surfaceArea(), polygonCylinderArea(d, h, n), 1e-4);
    EXPECT_NEAR((shape.fileCentroid() - t).norm(), 0.0, 1e-5);
    EXPECT_NEAR(shape.boundingRadius(), std::hypot(0.5 * d, 0.5 * h), 1e-5);
    EXPECT_NEAR(shape.minWidth(), h, 1e-5);
    EXPECT_EQ(shape.triangleCount(), size_t(4 * n));
    EXPECT_EQ(shape.kind(), "mesh");
    EXPECT_NE(shape.describe().find("off-centre.stl"), std::string::npos) << shape.describe();
    EXPECT_NE(shape.describe().find(std::to_string(4 * n) + " triangles"), std::string::npos);
    // The body frame has the COM at the origin.
    EXPECT_TRUE(shape.contains(Vec3d::Zero()));
    EXPECT_TRUE(shape.contains(Vec3d(0.45 * d, 0, 0.45 * h)));
    EXPECT_FALSE(shape.contains(Vec3d(0.55 * d, 0, 0)));
    EXPECT_FALSE(shape.contains(Vec3d(0, 0, 0.55 * h)));
    EXPECT_FALSE(shape.contains(t));
}

// ---------------------------------------------------------------------------------------
// Loading

TEST(MeshLoad, BinaryAndAsciiStlWeldToTheSameClosedMesh)
{
    TempDir dir("stl");
    const TriangleMesh cyl = makeCylinderMesh(5, 5, 96);
    writeStl(dir.file("b.stl"), cyl, true);
    writeStl(dir.file("a.stl"), cyl, false);
    const TriangleMesh b = loadMesh(dir.file("b.stl"));
    const TriangleMesh a = loadMesh(dir.file("a.stl"));
    EXPECT_EQ(b.points.size(), cyl.points.size());
    EXPECT_EQ(a.points.size(), cyl.points.size());
    EXPECT_EQ(b.triangles.size(), cyl.triangles.size());
    EXPECT_EQ(a.triangles.size(), cyl.triangles.size());
    EXPECT_NEAR(meshProperties(a).volume, meshProperties(b).volume, 1e-9);
    EXPECT_NEAR(meshProperties(b).volume, polygonCylinderVolume(5, 5, 96), 1e-4);
}

TEST(MeshLoad, ObjAndPlyLoadWithUnitScale)
{
    TempDir dir("objply");
    const TriangleMesh l = makeLPrism(4, 2, 3);
    writeObj(dir.file("l.obj"), l);
    writePly(dir.file("l.ply"), l);
    const MeshProperties ref = meshProperties(l);
    for (const std::string name : {"l.obj", "l.ply"}) {
        SCOPED_TRACE(name);
        const TriangleMesh m = loadMesh(dir.file(name));
        EXPECT_EQ(m.triangles.size(), l.triangles.size());
        const MeshProperties p = meshProperties(m);
        EXPECT_NEAR(p.volume, ref.volume, 1e-9);
        EXPECT_NEAR((p.centroid - ref.centroid).norm(), 0.0, 1e-9);
        // A file in metres read with unitScale 1000 (mm): volume scales by 1e9.
        const TriangleMesh mm = loadMesh(dir.file(name), 1000.0);
        EXPECT_NEAR(meshProperties(mm).volume / ref.volume, 1e9, 1e3);
    }
}

TEST(MeshLoad, InsideOutMeshIsTurnedAround)
{
    TempDir dir("flip");
    TriangleMesh m = makeBoxMesh(Vec3d(0, 0, 0), Vec3d(2, 3, 4));
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
    EXPECT_LT(meshProperties(m).volume, 0.0);
    writeStl(dir.file("inside-out.stl"), m, true);
    const TriangleMesh loaded = loadMesh(dir.file("inside-out.stl"));
    EXPECT_NEAR(meshProperties(loaded).volume, 24.0, 1e-9);
}

TEST(MeshLoad, ObjectsOfAFileAreMerged)
{
    TempDir dir("merge");
    const TriangleMesh a = makeBoxMesh(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
    const TriangleMesh b = makeBoxMesh(Vec3d(3, 0, 0), Vec3d(5, 1, 1));
    std::ofstream os(dir.file("two.obj"));
    os << "o first\n";
    for (const Vec3d& p : a.points) os << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (const auto& t : a.triangles) os << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
    os << "o second\n";
    for (const Vec3d& p : b.points) os << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (const auto& t : b.triangles) os << "f " << t[0] + 9 << ' ' << t[1] + 9 << ' ' << t[2] + 9 << '\n';
    os.close();
    const MeshProperties p = meshProperties(loadMesh(dir.file("two.obj")));
    EXPECT_NEAR(p.volume, 3.0, 1e-9);
    EXPECT_NEAR(p.centroid.x(), (0.5 * 1 + 4.0 * 2) / 3, 1e-9);
}

// ---------------------------------------------------------------------------------------
// One body, and its frame

namespace {

/// Write the triangles of @a meshes as one OBJ file, an object each.
void writeObjects(const std::string& path, const std::vector<TriangleMesh>& meshes)
{
    std::ofstream os(path);
    size_t base = 1;
    for (size_t n = 0; n < meshes.size(); ++n) {
        os << "o body" << n << '\n';
        for (const Vec3d& p : meshes[n].points) os << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
        for (const auto& t : meshes[n].triangles)
            os << "f " << t[0] + base << ' ' << t[1] + base << ' ' << t[2] + base << '\n';
        base += meshes[n].points.size();
    }
}

TriangleMesh turned(TriangleMesh m, const Quatd& q)
{
    for (Vec3d& p : m.points) p = q * p;
    return m;
}

} // namespace

TEST(MeshBody, SeparateBodiesAreRefused)
{
    TempDir dir("bodies");
    writeObjects(dir.file("two.obj"), {makeBoxMesh(Vec3d(0, 0, 0), Vec3d(1, 1, 1)),
                                       makeBoxMesh(Vec3d(3, 0, 0), Vec3d(5, 1, 1))});
    try {
        MeshShape shape(dir.file("two.obj"));
        FAIL() << "two separate boxes were taken as one pellet";
    } catch (const MeshError& e) {
        const std::string msg = e.what();
        for (const char* part : {"two.obj", "holds 2 separate bodies, and a pellet must be one body",
                                 "body 1: 12 triangles, 1 x 1 x 1 mm about (0.5, 0.5, 0.5) mm",
                                 "body 2: 12 triangles, 2 x 1 x 1 mm about (4, 0.5, 0.5) mm",
                                 "one [[pellets]] kind per file"})
            EXPECT_NE(msg.find(part), std::string::npos) << part << "\n" << msg;
    }
    // Boxes apart although their bounding boxes overlap: an L of two bars side by side.
    writeObjects(dir.file("apart.obj"), {makeBoxMesh(Vec3d(0, 0, 0), Vec3d(4, 1, 1)),
                                         makeBoxMesh(Vec3d(0, 1.5, 0), Vec3d(1, 4, 1)),
                                         makeBoxMesh(Vec3d(3, 3, 0), Vec3d(4, 4, 1))});
    EXPECT_THROW(MeshShape(dir.file("apart.obj")), MeshError);
}

TEST(MeshBody, AnInnerVoidIsPartOfTheBody)
{
    // A 4 mm cube with a 2 mm cavity (its surface turned inwards): one body of 56 mm^3,
    // and a 1 mm cube inside the cavity is part of it too.
    TempDir dir("void");
    TriangleMesh cavity = makeBoxMesh(Vec3d(1, 1, 1), Vec3d(3, 3, 3));
    for (auto& t : cavity.triangles) std::swap(t[1], t[2]);
    writeObjects(dir.file("hollow.obj"), {makeBoxMesh(Vec3d(0, 0, 0), Vec3d(4, 4, 4)), cavity});
    const MeshShape hollow(dir.file("hollow.obj"));
    EXPECT_NEAR(hollow.volume(), 56.0, 1e-9);
    EXPECT_FALSE(hollow.contains(Vec3d(0, 0, 0)));     // the cavity's centre (the COM)
    EXPECT_TRUE(hollow.contains(Vec3d(1.5, 0, 0)));    // in the wall
    writeObjects(dir.file("nested.obj"), {makeBoxMesh(Vec3d(0, 0, 0), Vec3d(4, 4, 4)), cavity,
                                          makeBoxMesh(Vec3d(1.5, 1.5, 1.5), Vec3d(2.5, 2.5, 2.5))});
    EXPECT_NEAR(MeshShape(dir.file("nested.obj")).volume(), 57.0, 1e-9);
}

TEST(MeshBody, SurfacesThatCrossAreOneBodyTheirUnion)
{
    // Two 2 mm cubes overlapping in a 1 mm cube: 15 mm^3 as their union, not the 16 mm^3
    // the file's triangles enclose counting the overlap twice.
    TempDir dir("cross");
    writeObjects(dir.file("overlap.obj"), {makeBoxMesh(Vec3d(0, 0, 0), Vec3d(2, 2, 2)),
                                           makeBoxMesh(Vec3d(1, 1, 1), Vec3d(3, 3, 3))});
    const MeshShape u(dir.file("overlap.obj"));
    EXPECT_EQ(u.crossingSurfaces(), 2u);
    EXPECT_NEAR(u.volume(), 15.0, 0.005 * 15.0) << u.describe();
    EXPECT_NEAR((u.fileCentroid() - Vec3d(1.5, 1.5, 1.5)).norm(), 0.0, 0.01);
    // Inside the overlap, inside each cube alone, outside both.
    const Vec3d c = u.fileCentroid();
    for (const Vec3d& p : {Vec3d(1.5, 1.5, 1.5), Vec3d(0.5, 0.5, 0.5), Vec3d(2.5, 2.5, 2.5)})
        EXPECT_TRUE(u.contains(u.bodyAxes().transpose() * (p - c))) << p.transpose();
    for (const Vec3d& p : {Vec3d(2.5, 0.5, 0.5), Vec3d(0.5, 2.5, 2.5)})
        EXPECT_FALSE(u.contains(u.bodyAxes().transpose() * (p - c))) << p.transpose();
    EXPECT_NE(u.describe().find("2 surfaces crossed each other: the solid is their union"), std::string::npos)
        << u.describe();
    EXPECT_NE(u.describe().find("counting the overlap twice"), std::string::npos) << u.describe();
    // Crossing shells beside a separate body: still refused as two bodies.
    writeObjects(dir.file("and-one.obj"), {makeBoxMesh(Vec3d(0, 0, 0), Vec3d(2, 2, 2)),
                                           makeBoxMesh(Vec3d(1, 1, 1), Vec3d(3, 3, 3)),
                                           makeBoxMesh(Vec3d(6, 0, 0), Vec3d(7, 1, 1))});
    EXPECT_THROW(MeshShape(dir.file("and-one.obj")), MeshError);
    // A surface inside another crosses nothing: a hollow cube keeps its own triangles.
    TriangleMesh cavity = makeBoxMesh(Vec3d(1, 1, 1), Vec3d(3, 3, 3));
    for (auto& t : cavity.triangles) std::swap(t[1], t[2]);
    writeObjects(dir.file("hollow.obj"), {makeBoxMesh(Vec3d(0, 0, 0), Vec3d(4, 4, 4)), cavity});
    const MeshShape hollow(dir.file("hollow.obj"));
    EXPECT_EQ(hollow.crossingSurfaces(), 0u);
    EXPECT_EQ(hollow.triangleCount(), 24u);
}

TEST(MeshBody, PrincipalAxesPutAPelletsAxisAlongBodyZ)
{
    // Cylinders long and flat, turned at random and moved: body z is their axis, the
    // solid in the body frame is the cylinder about z, and the moments are a cylinder's.
    TempDir dir("axes");
    std::mt19937 rng(7);
    const int n = 192;
    for (const auto& [d, h] : std::vector<std::pair<double, double>>{{6.0, 10.0}, {10.0, 3.0}}) {
        const Quatd q = test::randomRotation(rng);
        const Vec3d t(4.0, -1.0, 2.5);
        const std::string path = dir.file("cylinder.stl");
        writeStl(path, translated(turned(makeCylinderMesh(d, h, n), q), t), true);
        const MeshShape shape(path);
        const Eigen::Matrix3d a = shape.bodyAxes();
        EXPECT_NEAR((a.transpose() * a - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
        EXPECT_NEAR(a.determinant(), 1.0, 1e-12);
        EXPECT_NEAR(std::abs(a.col(2).dot(q * Vec3d::UnitZ())), 1.0, 1e-9) << d << " x " << h;
        EXPECT_NEAR((shape.fileCentroid() - t).norm(), 0.0, 1e-5);  // float STL
        for (const Vec3d& dir : {Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(0.6, 0.8, 0)}) {
            EXPECT_TRUE(shape.contains(0.49 * d * dir)) << d << " x " << h;
            EXPECT_FALSE(shape.contains(0.51 * d * dir)) << d << " x " << h;
        }
        EXPECT_TRUE(shape.contains(Vec3d(0, 0, 0.49 * h)));
        EXPECT_FALSE(shape.contains(Vec3d(0, 0, 0.51 * h)));
        const double r2 = 0.25 * d * d;
        const Vec3d inertia = shape.inertiaPerMass();
        EXPECT_NEAR(inertia.z(), r2 / 2, 2e-3 * r2);
        EXPECT_NEAR(inertia.x(), r2 / 4 + h * h / 12, 2e-3 * r2);
        EXPECT_NEAR(inertia.y(), inertia.x(), 1e-6 * r2);
        // The file's axes when asked: the axis stays where the file has it.
        const MeshShape file(path, 1.0, 0.0, 0.0, MeshAxes::File);
        EXPECT_TRUE(file.bodyAxes() == Eigen::Matrix3d::Identity());
        EXPECT_TRUE(file.contains(q * Vec3d(0, 0, 0.49 * h)));
        EXPECT_FALSE(file.contains(q * Vec3d(0, 0, 0.51 * h)));
    }
}

TEST(MeshBody, AMeshAlongItsAxesKeepsItsCoordinates)
{
    TempDir dir("along");
    // Along z already, and a sphere and a cube (equal moments): exactly the file's axes.
    writeStl(dir.file("cyl.stl"), makeCylinderMesh(6, 10, 64), true);
    writeStl(dir.file("ball.stl"), test::uvSphereMesh(5, 48, 24), true);
    writeStl(dir.file("cube.stl"), makeBoxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)), true);
    for (const char* name : {"cyl.stl", "ball.stl", "cube.stl"})
        EXPECT_TRUE(MeshShape(dir.file(name)).bodyAxes() == Eigen::Matrix3d::Identity()) << name;
    // A 2 x 4 x 3 box: its longest axis (file y) becomes body z and file z body x, an
    // exact permutation, so the box's corners stay on the same numbers.
    writeStl(dir.file("box.stl"), makeBoxMesh(Vec3d(0, 0, 0), Vec3d(2, 4, 3)), true);
    const MeshShape box(dir.file("box.stl"));
    Eigen::Matrix3d expected;
    expected << 0, 1, 0,
                0, 0, 1,
                1, 0, 0;
    EXPECT_TRUE(box.bodyAxes() == expected) << box.bodyAxes();
    EXPECT_TRUE(box.contains(Vec3d(1.49, 0.99, 1.99)));
    EXPECT_FALSE(box.contains(Vec3d(1.51, 0, 0)));
    EXPECT_FALSE(box.contains(Vec3d(0, 1.01, 0)));
    EXPECT_FALSE(box.contains(Vec3d(0, 0, 2.01)));
    // principalAxes() itself: moments equal within the tolerance are one.
    const Eigen::Matrix3d nearlyRound = Eigen::Vector3d(1.0, 1.0 + 1e-9, 1.0 - 1e-9).asDiagonal();
    EXPECT_TRUE(principalAxes(nearlyRound) == Eigen::Matrix3d::Identity());
}

TEST(MeshLoad, NodeTransformsAreApplied)
{
    // glTF: the unit cube as a mesh under a node scaled by 2, under a node translated
    // by (10, 0, 0), so the solid is [10, 12] x [0, 2] x [0, 2].
    const TriangleMesh cube = makeBoxMesh(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
    std::string bytes;
    for (const Vec3d& p : cube.points)
        for (int i = 0; i < 3; ++i) {
            const float f = float(p[i]);
            bytes.append(reinterpret_cast<const char*>(&f), 4);
        }
    for (const auto& t : cube.triangles)
        for (uint32_t v : t) {
            const uint16_t i = uint16_t(v);
            bytes.append(reinterpret_cast<const char*>(&i), 2);
        }
    static const char* B64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string b64;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const size_t n = std::min<size_t>(3, bytes.size() - i);
        uint32_t w = 0;
        for (size_t k = 0; k < 3; ++k) w = (w << 8) | (k < n ? uint8_t(bytes[i + k]) : 0u);
        for (size_t k = 0; k < 4; ++k) b64 += k <= n ? B64[(w >> (18 - 6 * k)) & 63] : '=';
    }
    TempDir dir("gltf");
    std::ofstream os(dir.file("cube.gltf"));
    os << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"children": [1], "translation": [10, 0, 0]}, {"mesh": 0, "scale": [2, 2, 2]}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
 "buffers": [{"byteLength": 168, "uri": "data:application/octet-stream;base64,)"
       << b64 << R"("}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96},
                 {"buffer": 0, "byteOffset": 96, "byteLength": 72}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                "min": [0, 0, 0], "max": [1, 1, 1]},
               {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}]}
)";
    os.close();
    ASSERT_EQ(bytes.size(), 168u);
    const MeshProperties p = meshProperties(loadMesh(dir.file("cube.gltf")));
    EXPECT_NEAR(p.volume, 8.0, 1e-9);
    EXPECT_NEAR((p.centroid - Vec3d(11, 1, 1)).norm(), 0.0, 1e-9);
}

TEST(MeshLoad, MissingFileIsAMeshError)
{
    const std::string msg = meshErrorOf([] { loadMesh("/nonexistent/dir/no-such-pellet.stl"); });
    EXPECT_NE(msg.find("no-such-pellet.stl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
    EXPECT_THROW(MeshShape("/nonexistent/no-such-pellet.stl"), MeshError);
}

TEST(MeshLoad, GarbageBytesAreAMeshError)
{
    TempDir dir("garbage");
    std::mt19937 rng(7);
    for (const std::string name : {"garbage.stl", "garbage.ply", "garbage.bin"}) {
        SCOPED_TRACE(name);
        std::ofstream os(dir.file(name), std::ios::binary);
        for (int i = 0; i < 1000; ++i) os.put(char(rng() & 0xff));
        os.close();
        const std::string msg = meshErrorOf([&] { loadMesh(dir.file(name)); });
        EXPECT_NE(msg.find(name), std::string::npos) << msg;
    }
}

TEST(MeshLoad, PlyHeaderWithoutEndHeaderIsAMeshErrorNotAHang)
{
    // assimp's PLY reader never returns on these (found by tests/fuzz/fuzz_mesh): a header
    // cut short, and one whose end_header has a NUL byte in it; also under an extension
    // assimp does not know, where it picks its reader by the "ply" in the file.
    TempDir dir("plyheader");
    const std::string cut = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n";
    const std::string nul = std::string("ply\nformat ascii 1.0\nelement vertex 0\nend_\0header\n", 50);
    for (const auto& file : {std::pair<std::string, std::string>{"cut.ply", cut}, {"nul.PLY", nul},
                             {"cut.vdbpacktest", cut}}) {
        const std::string& name = file.first;
        const std::string& text = file.second;
        SCOPED_TRACE(name);
        std::ofstream(dir.file(name), std::ios::binary) << text;
        const std::string msg = meshErrorOf([&] { loadMesh(dir.file(name)); });
        EXPECT_NE(msg.find(name), std::string::npos) << msg;
        EXPECT_NE(msg.find("end_header"), std::string::npos) << msg;
    }
    // The same header with its end_header (and a Windows line end) reads as before.
    TriangleMesh tet;
    tet.points = {Vec3d(0, 0, 0), Vec3d(10, 0, 0), Vec3d(0, 10, 0), Vec3d(0, 0, 10)};
    tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    std::ofstream(dir.file("tet.ply"), std::ios::binary)
        << "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
           "element face 4\r\nproperty list uchar int vertex_indices\r\nend_header\r\n0 0 0\r\n10 0 0\r\n0 10 0\r\n"
           "0 0 10\r\n3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n";
    EXPECT_NEAR(meshProperties(loadMesh(dir.file("tet.ply"))).volume, 1000.0 / 6.0, 1e-9);
    // A header line of no PLY keyword, and an element count beyond the file's size,
    // crashed assimp (found by fuzz_mesh in CI): refused first, naming the line.
    const std::string tail = "property list uchar int vertex_indices\nend_header\n0 0 0\n";
    for (const auto& [name, text, part] : std::vector<std::tuple<std::string, std::string, std::string>>{
             {"word.ply", "ply\nformat ascii 1.0\nelement vertex 1\nend_headgr\n" + tail,
              "line 4 of its PLY header starts with 'end_headgr', not a PLY header keyword"},
             {"count.ply", "ply\nformat ascii 1.0\nelement face 1444444444444444444442\n" + tail,
              "line 3 of its PLY header gives element 'face' the count '1444444444444444444442'"},
             {"start.ply", "\x02ply\nformat ascii 1.0\n" + tail, "line 1 of its PLY header is"}}) {
        const std::string path = dir.file(name); // (clang 14 cannot capture a structured binding)
        std::ofstream(path, std::ios::binary) << text;
        const std::string msg = meshErrorOf([&] { loadMesh(path); });
        EXPECT_NE(msg.find(name), std::string::npos) << msg;
        EXPECT_NE(msg.find(part), std::string::npos) << msg;
    }
}

TEST(MeshLoad, FaceIndexBeyondTheVerticesIsAMeshErrorNotACrash)
{
    // A binary PLY tetrahedron whose last face names vertex 1000 of 4: assimp's
    // triangulation read beyond its vertices (found by tests/fuzz/fuzz_mesh) until
    // loadMesh() had assimp validate the scene first.
    TempDir dir("plyindex");
    std::ofstream os(dir.file("index.ply"), std::ios::binary);
    os << "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
          "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    const float points[4][3] = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
    os.write(reinterpret_cast<const char*>(points), sizeof(points));
    const int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 1000}};
    for (const auto& f : faces) {
        os.put(char(3));
        os.write(reinterpret_cast<const char*>(f), sizeof(f));
    }
    os.close();
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("index.ply")); });
    EXPECT_NE(msg.find("index.ply"), std::string::npos) << msg;
}

TEST(MeshLoad, FaceOfNoVerticesIsAMeshErrorNotAnAbort)
{
    // A PLY face of no vertices next to a quad: assimp's triangulation asserted (and
    // aborted the process) on the primitive types its PLY reader left (found by
    // tests/fuzz/fuzz_mesh).
    TempDir dir("plyempty");
    std::ofstream(dir.file("empty-face.ply"), std::ios::binary)
        << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n10 0 0\n10 10 0\n0 10 0\n"
           "4 0 1 2 3\n0\n";
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("empty-face.ply")); });
    EXPECT_NE(msg.find("empty-face.ply"), std::string::npos) << msg;
}

TEST(MeshLoad, EmptyMeshIsAMeshError)
{
    TempDir dir("empty");
    // One triangle whose three corners coincide: nothing is left after welding.
    TriangleMesh m;
    m.points = {Vec3d(1, 1, 1), Vec3d(1, 1, 1), Vec3d(1, 1, 1)};
    m.triangles = {{0, 1, 2}};
    writeStl(dir.file("empty.stl"), m, true);
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("empty.stl")); });
    EXPECT_NE(msg.find("empty.stl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no triangles"), std::string::npos) << msg;
    // An empty file.
    std::ofstream(dir.file("zero-bytes.stl")).close();
    const std::string msg2 = meshErrorOf([&] { loadMesh(dir.file("zero-bytes.stl")); });
    EXPECT_NE(msg2.find("zero-bytes.stl"), std::string::npos) << msg2;
}

TEST(MeshLoad, OpenMeshIsAMeshError)
{
    TempDir dir("open");
    TriangleMesh cube = makeBoxMesh(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
    cube.triangles.pop_back();
    writeStl(dir.file("open-cube.stl"), cube, true);
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("open-cube.stl")); });
    EXPECT_NE(msg.find("mesh '" + dir.file("open-cube.stl") + "' is not closed: 3 edges belong to "
                       "only one triangle; vdbpack needs a closed (watertight) surface"),
              std::string::npos)
        << msg;
    EXPECT_THROW(MeshShape{dir.file("open-cube.stl")}, MeshError);
    EXPECT_THROW((MeshVessel{dir.file("open-cube.stl"), 1.0, 1.0}), MeshError);
}

static TriangleMesh seamSphere(double r, int nu, int nv, double seamShift)
{
    return vdbpack::test::uvSphereMesh(r, nu, nv, true, seamShift);
}

TEST(MeshLoad, SeamARoundingErrorApartIsWeldedAndCounted)
{
    TempDir dir("seam");
    const double r = 5.0;
    const int nu = 64, nv = 32;
    // The seam column at 2 pi differs from the one at 0 by sin(2 pi) only: not exactly
    // equal (the exact weld leaves it open), within the weld tolerance.
    const TriangleMesh seam = seamSphere(r, nu, nv, 0.0);
    size_t differ = 0;
    for (int j = 1; j < nv; ++j)
        differ += seam.points[size_t(1 + (j - 1) * (nu + 1))] != seam.points[size_t(1 + (j - 1) * (nu + 1) + nu)];
    ASSERT_GT(differ, 0u) << "the test mesh's seam is exactly welded already";
    TriangleMesh exact = seam;
    EXPECT_EQ(weldVertices(exact), 0u);
    EXPECT_THROW(validateMesh(exact, "seam"), MeshError);

    writeStl(dir.file("seam.stl"), seam, true);
    const TriangleMesh loaded = loadMesh(dir.file("seam.stl"));
    EXPECT_EQ(loaded.weldedNear, differ);
    EXPECT_EQ(loaded.points.size(), size_t(2 + (nv - 1) * nu));
    EXPECT_EQ(loaded.triangles.size(), size_t(2 * nu * (nv - 1)));
    // The divergence-theorem volume needs no connectivity: the unwelded file's is the truth.
    const double volume = meshProperties(seam).volume;
    EXPECT_NEAR(meshProperties(loaded).volume, volume, 1e-6 * volume);

    const MeshShape shape(dir.file("seam.stl"));
    EXPECT_EQ(shape.weldedNearCount(), differ);
    EXPECT_NE(shape.describe().find(std::to_string(differ) + " vertices welded to a neighbour within 1e-06 of its size"),
              std::string::npos)
        << shape.describe();
}

TEST(MeshLoad, SeamFartherApartThanTheToleranceIsStillOpen)
{
    // 1e-4 of the sphere's 17 mm diagonal is not a rounding error: the file is refused.
    TempDir dir("seam-gap");
    writeStl(dir.file("gap.stl"), seamSphere(5.0, 32, 16, 1e-3), true);
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("gap.stl")); });
    EXPECT_NE(msg.find("is not closed"), std::string::npos) << msg;
}

TEST(MeshLoad, WeldWithinToleranceJoinsTheFirstKeptVertex)
{
    // Three vertices in a row, 0.6 tolerance apart: the middle joins the first, the last
    // is 1.2 tolerances from the first and stays (no chaining).
    TriangleMesh m;
    const double tol = 1e-3;  // relative to the diagonal of the points' box, sqrt(2)
    m.points = {Vec3d(0, 0, 0), Vec3d(0.6 * tol * std::sqrt(2.0), 0, 0), Vec3d(1.2 * tol * std::sqrt(2.0), 0, 0),
                Vec3d(1, 1, 0), Vec3d(0, 1, 0)};
    m.triangles = {{0, 3, 4}, {1, 3, 4}, {2, 3, 4}};
    EXPECT_EQ(weldVertices(m, tol), 1u);
    EXPECT_EQ(m.points.size(), 4u);
    EXPECT_EQ(m.weldedNear, 1u);
    EXPECT_EQ(m.triangles.size(), 3u);
    EXPECT_EQ(m.triangles[0], m.triangles[1]);
    EXPECT_NE(m.triangles[0], m.triangles[2]);
}

TEST(MeshLoad, OpenMeshNamesItsLargestHole)
{
    TempDir dir("open-hole");
    TriangleMesh cube = makeBoxMesh(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
    cube.triangles.pop_back();
    writeStl(dir.file("open-cube.stl"), cube, true);
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("open-cube.stl")); });
    // The missing triangle is half a face: its diagonal, sqrt 2, across.
    EXPECT_NE(msg.find("(1 hole, the largest 1.41421 mm across (3 edges) at ("), std::string::npos) << msg;
    EXPECT_NE(msg.find("close_holes"), std::string::npos) << msg;
}

TEST(MeshLoad, HolesUpToCloseHolesAreClosedToTheSolidsVolume)
{
    TempDir dir("close");
    const TriangleMesh full = makeBoxMesh(Vec3d(0, 0, 0), Vec3d(2, 1, 1));
    const double volume = meshProperties(full).volume;
    ASSERT_NEAR(volume, 2.0, 1e-12);

    // One triangle missing: patched by that triangle.
    TriangleMesh one = full;
    one.triangles.pop_back();
    writeStl(dir.file("one.stl"), one, true);
    const TriangleMesh a = loadMesh(dir.file("one.stl"), 1.0, 3.0);
    EXPECT_EQ(a.holesClosed, 1u);
    EXPECT_EQ(a.triangles.size(), full.triangles.size());
    EXPECT_NEAR(meshProperties(a).volume, volume, 1e-9 * volume);

    // A whole face missing (a loop of four edges): a fan about its centre.
    TriangleMesh face = full;
    face.triangles.pop_back();
    face.triangles.pop_back();
    writeStl(dir.file("face.stl"), face, true);
    const TriangleMesh b = loadMesh(dir.file("face.stl"), 1.0, 3.0);
    EXPECT_EQ(b.holesClosed, 1u);
    EXPECT_EQ(b.triangles.size(), face.triangles.size() + 4);
    EXPECT_NEAR(meshProperties(b).volume, volume, 1e-9 * volume);
    const double missingArea = meshProperties(full).area - meshProperties(face).area;
    EXPECT_NEAR(b.holePatchArea, missingArea, 1e-12);

    const MeshShape shape(dir.file("face.stl"), 1.0, 0.1, 3.0);
    EXPECT_EQ(shape.holesClosed(), 1u);
    EXPECT_NEAR(shape.volume(), volume, 1e-9 * volume);
    EXPECT_NE(shape.describe().find("1 hole closed with patches of"), std::string::npos) << shape.describe();

    // A hole larger than close_holes: refused with its size and place, nothing closed.
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("face.stl"), 1.0, 1.0); });
    EXPECT_NE(msg.find("has 1 hole and the largest, 1.41421 mm across (4 edges) at ("), std::string::npos) << msg;
    EXPECT_NE(msg.find("is larger than close_holes = 1 mm"), std::string::npos) << msg;
    // A closed mesh is left as it is.
    writeStl(dir.file("full.stl"), full, true);
    const TriangleMesh c = loadMesh(dir.file("full.stl"), 1.0, 3.0);
    EXPECT_EQ(c.holesClosed, 0u);
    EXPECT_EQ(c.triangles.size(), full.triangles.size());
}

TEST(MeshLoad, InconsistentOrientationIsAMeshError)
{
    TempDir dir("orient");
    TriangleMesh cube = makeBoxMesh(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
    std::swap(cube.triangles[3][1], cube.triangles[3][2]);
    writeStl(dir.file("flipped-face.stl"), cube, false);
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("flipped-face.stl")); });
    EXPECT_NE(msg.find("flipped-face.stl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not consistently oriented"), std::string::npos) << msg;
}

TEST(MeshLoad, ZeroVolumeIsAMeshError)
{
    // Two copies of one triangle facing away from each other: closed, no volume.
    TempDir dir("flat");
    TriangleMesh m;
    m.points = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(0, 1, 0)};
    m.triangles = {{0, 1, 2}, {0, 2, 1}};
    writeStl(dir.file("flat.stl"), m, true);
    const std::string msg = meshErrorOf([&] { loadMesh(dir.file("flat.stl")); });
    EXPECT_NE(msg.find("flat.stl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("zero volume"), std::string::npos) << msg;
}

// ---------------------------------------------------------------------------------------
// The pellet shape

TEST(MeshShape, VoxelisedCylinderMatchesAnalyticVolume)
{
    // A 5 x 5 mm cylinder at 64 voxels per diameter, written as binary and ascii STL.
    TempDir dir("vox");
    const double d = 5, h = 5, vox = d / 64;
    const int n = 256;
    writeStl(dir.file("cyl-b.stl"), makeCylinderMesh(d, h, n), true);
    writeStl(dir.file("cyl-a.stl"), makeCylinderMesh(d, h, n), false);
    const double analytic = PI / 4 * d * d * h / (vox * vox * vox);

    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    for (const std::string name : {"cyl-b.stl", "cyl-a.stl"}) {
        SCOPED_TRACE(name);
        const MeshShape shape(dir.file(name));
        // Axis-aligned at an arbitrary position: count the analytic cylinder's lattice
        // points exactly as well.
        Pose pose;
        pose.com = Vec3d(u(rng), u(rng), u(rng));
        const VoxelSet set = voxelize(shape, pose, vox);
        size_t expected = 0;
        for (int i = int(std::floor((pose.com.x() - d) / vox)); i <= int((pose.com.x() + d) / vox); ++i)
            for (int j = int(std::floor((pose.com.y() - d) / vox)); j <= int((pose.com.y() + d) / vox); ++j)
                for (int k = int(std::floor((pose.com.z() - h) / vox)); k <= int((pose.com.z() + h) / vox); ++k) {
                    const Vec3d p = Vec3d(voxelCentre(i, vox), voxelCentre(j, vox), voxelCentre(k, vox)) - pose.com;
                    expected += (p.x() * p.x() + p.y() * p.y() < 0.25 * d * d && std::abs(p.z()) < 0.5 * h);
                }
        EXPECT_NEAR(double(set.voxelCount()) / double(expected), 1.0, 0.01);
        EXPECT_NEAR(double(set.voxelCount()) / analytic, 1.0, 0.01);
        // Rotated: against the formula and voxel by voxel against the analytic shape.
        const Cylinder exact(d, h);
        pose.rotation = randomRotation(rng);
        const VoxelSet rotated = voxelize(shape, pose, vox);
        const VoxelSet reference = voxelize(exact, pose, vox);
        EXPECT_NEAR(double(rotated.voxelCount()) / analytic, 1.0, 0.01);
        EXPECT_NEAR(double(rotated.voxelCount()) / double(reference.voxelCount()), 1.0, 0.01);
        EXPECT_GT(double(rotated.overlapCount(reference)) / double(reference.voxelCount()), 0.99);
    }
}

TEST(MeshShape, InsideRunsAgreeWithContains)
{
    EXPECT_GT(checkRandomLines(exampleCylinder(), 2024u, 1500), 100000u);
    EXPECT_GT(checkRandomLines(exampleTrilobe(), 2025u, 1500), 100000u);
    // A non-convex prism with sharp re-entrant edges.
    TempDir dir("runs");
    writeStl(dir.file("l.stl"), makeLPrism(4, 2, 3), true);
    EXPECT_GT(checkRandomLines(MeshShape(dir.file("l.stl")), 2026u, 1500), 100000u);
}

TEST(MeshShape, InsideRunsAgreeWithContainsThroughVoxelize)
{
    // Every voxel centre of a rotated, voxelised mesh pellet is classified by contains().
    const MeshShape& shape = exampleTrilobe();
    std::mt19937 rng(5);
    const double vox = 0.06;
    for (int trial = 0; trial < 3; ++trial) {
        Pose pose;
        pose.com = Vec3d(0.37, -1.1, 2.05 + trial);
        pose.rotation = randomRotation(rng);
        const VoxelSet set = voxelize(shape, pose, vox);
        const int32_t r = int32_t(std::ceil(shape.boundingRadius() / vox)) + 2;
        const int32_t ci = int32_t(pose.com.x() / vox), cj = int32_t(pose.com.y() / vox),
                      ck = int32_t(pose.com.z() / vox);
        size_t inside = 0;
        for (int32_t i = ci - r; i <= ci + r; i += 3)  // every third column keeps it quick
            for (int32_t j = cj - r; j <= cj + r; ++j)
                for (int32_t k = ck - r; k <= ck + r; ++k) {
                    const Vec3d w(voxelCentre(i, vox), voxelCentre(j, vox), voxelCentre(k, vox));
                    const bool c = shape.contains(pose.bodyFromWorld(w));
                    inside += c;
                    ASSERT_EQ(set.contains(i, j, k), c) << i << ' ' << j << ' ' << k;
                }
        EXPECT_GT(inside, 1000u);
    }
}

TEST(MeshShape, ContainsIsThreadSafe)
{
    const MeshShape& shape = exampleTrilobe();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-3.5, 3.5);
    std::vector<Vec3d> points(200000);
    for (Vec3d& p : points) p = Vec3d(u(rng) * 0.5, u(rng) * 0.5, u(rng));
    std::vector<char> serial(points.size()), parallel(points.size());
    for (size_t i = 0; i < points.size(); ++i) serial[i] = shape.contains(points[i]);
    tbb::parallel_for(size_t(0), points.size(), [&](size_t i) { parallel[i] = shape.contains(points[i]); });
    EXPECT_EQ(serial, parallel);
}

// ---------------------------------------------------------------------------------------
// Mesh vessels

TEST(MeshVessel, CylinderMeshAgreesWithAColumn)
{
    TempDir dir("vessel");
    const double D = 40, H = 60, wall = 2;
    const int n = 256;
    // File coordinates off the axis and below zero: the vessel places itself.
    writeStl(dir.file("vessel.stl"), translated(makeCylinderMesh(D, H, n), Vec3d(5, -7, -3)), true);
    const MeshVessel vessel(dir.file("vessel.stl"), 1.0, wall, 0.25);
    const Column column(D, H, wall, wall);

    EXPECT_EQ(vessel.kind(), "mesh");
    EXPECT_NE(vessel.describe().find("vessel.stl"), std::string::npos);
    EXPECT_NEAR(vessel.height(), H, 1e-5);
    const Bounds b = vessel.bounds();
    EXPECT_NEAR(b.min.z(), -wall, 1e-9);
    EXPECT_NEAR(b.max.z(), H, 1e-5);
    EXPECT_NEAR(b.min.x(), -0.5 * D - wall, 1e-5);
    EXPECT_NEAR(b.max.y(), 0.5 * D * std::sin(PI / 2) + wall, 1e-4);  // a vertex at 90 degrees

    // The polygon's inscribed circle is the largest circle about the axis.
    EXPECT_NEAR(vessel.innerRadius(), 0.5 * D * std::cos(PI / n), 1e-3);
    for (double z : {1.0, 0.5 * H, H - 1}) {
        EXPECT_NEAR(vessel.freeArea(z) / (PI / 4 * D * D), 1.0, 0.01) << z;
        EXPECT_NEAR(vessel.wettedPerimeter(z) / (PI * D), 1.0, 0.01) << z;
        EXPECT_NEAR(vessel.hydraulicDiameter(z), D, 0.01 * D);
    }
    EXPECT_EQ(vessel.freeArea(-1.0), 0.0);
    EXPECT_EQ(vessel.freeArea(H + 1.0), 0.0);

    // Random points of the column's region, away from the surfaces by more than the
    // polygon's deviation from the circle plus a level-set voxel.
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(-1.0, 1.0), uz(-wall - 1, H + 3);
    const double tol = 0.5 * D * (1 - std::cos(PI / n)) + 0.25;
    int interior = 0, obstacle = 0, compared = 0;
    for (int s = 0; s < 40000; ++s) {
        const Vec3d p((0.5 * D + wall) * u(rng), (0.5 * D + wall) * u(rng), uz(rng));
        const double r = std::hypot(p.x(), p.y());
        if (r > 0.5 * D + wall) continue;  // the column has no obstacle beyond its wall
        if (std::abs(r - 0.5 * D) < tol || std::abs(p.z()) < tol || std::abs(p.z() - H) < tol ||
            std::abs(p.z() + wall) < 1e-9)
            continue;
        ++compared;
        ASSERT_EQ(vessel.isInterior(p), column.isInterior(p)) << p.transpose();
        ASSERT_EQ(vessel.isObstacle(p), column.isObstacle(p)) << p.transpose();
        interior += vessel.isInterior(p);
        obstacle += vessel.isObstacle(p);
    }
    EXPECT_GT(compared, 20000);
    EXPECT_GT(interior, 10000);
    EXPECT_GT(obstacle, 1000);
    // Corners of the footprint outside the wall are solid too; above the rim is free.
    EXPECT_TRUE(vessel.isObstacle(Vec3d(0.5 * D + 0.9 * wall, 0.5 * D + 0.9 * wall, 0.5 * H)));
    EXPECT_FALSE(vessel.isObstacle(Vec3d(0, 0, H + 0.1)));
    EXPECT_FALSE(vessel.isInterior(Vec3d(0, 0, H + 0.1)));
    EXPECT_FALSE(vessel.isObstacle(Vec3d(0.5 * D + 1.5 * wall, 0, 0.5 * H)));
    EXPECT_GT(checkObstacleRuns(vessel, 17u, 300), 10000u);
}

TEST(MeshVessel, ConicalBottomDoesNotLeak)
{
    // A cylinder whose bottom centre is pulled down into a cone: outside the cone but
    // inside the footprint is obstacle, so nothing can get under the vessel's floor.
    TempDir dir("cone");
    const double D = 30, H = 20, cone = 10;
    const int n = 128;
    TriangleMesh m = makeCylinderMesh(D, H, n);
    m.points[size_t(2 * n)].z() -= cone;  // bottom centre vertex
    writeStl(dir.file("cone.stl"), m, true);
    const MeshVessel vessel(dir.file("cone.stl"), 1.0, 1.5, 0.2);
    EXPECT_NEAR(vessel.height(), H + cone, 1e-5);
    EXPECT_TRUE(vessel.isInterior(Vec3d(0, 0, 1.0)));       // near the tip
    EXPECT_TRUE(vessel.isObstacle(Vec3d(0, 0, -1.0)));      // under the tip
    EXPECT_TRUE(vessel.isObstacle(Vec3d(0.4 * D, 0, 1.0)));  // beside the cone
    EXPECT_FALSE(vessel.isInterior(Vec3d(0.4 * D, 0, 1.0)));
    EXPECT_TRUE(vessel.isInterior(Vec3d(0.4 * D, 0, cone + 1.0)));
    // Free area grows along the cone as (z / cone)^2 of the full disc.
    const double full = 0.5 * n * 0.25 * D * D * std::sin(2 * PI / n);
    EXPECT_NEAR(vessel.freeArea(0.5 * cone) / (0.25 * full), 1.0, 0.01);
    EXPECT_NEAR(vessel.freeArea(cone + 0.5 * H) / full, 1.0, 0.005);
    // Every point of the bounds is exactly one of obstacle, interior, or above the rim.
    std::mt19937 rng(4);
    const Bounds b = vessel.bounds();
    std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y()),
        uz(b.min.z(), b.max.z());
    for (int s = 0; s < 20000; ++s) {
        const Vec3d p(ux(rng), uy(rng), uz(rng));
        ASSERT_NE(vessel.isObstacle(p), vessel.isInterior(p)) << p.transpose();
    }
    EXPECT_GT(checkObstacleRuns(vessel, 18u, 300), 10000u);
}

TEST(MeshVessel, RejectsBadWallThickness)
{
    TempDir dir("wall");
    writeStl(dir.file("v.stl"), makeCylinderMesh(10, 10, 32), true);
    EXPECT_THROW(MeshVessel(dir.file("v.stl"), 1.0, 0.0), GeometryError);
    EXPECT_THROW(MeshVessel(dir.file("v.stl"), 1.0, -1.0), GeometryError);
}

// ---------------------------------------------------------------------------------------
// Example data

TEST(MeshData, ExampleMeshesLoad)
{
    for (const char* f : {"cylinder-5x5.stl", "trilobe-1.6x6.obj"})
        EXPECT_LT(fs::file_size(exampleMesh(f)), 300u * 1024u) << f;
    const MeshShape& c = exampleCylinder();
    EXPECT_EQ(c.triangleCount(), 4u * 96u);
    EXPECT_NEAR(c.volume(), polygonCylinderVolume(5, 5, 96), 1e-4);
    EXPECT_NEAR(c.surfaceArea(), polygonCylinderArea(5, 5, 96), 1e-4);
    EXPECT_NEAR(c.minWidth(), 5.0, 1e-3);
    EXPECT_NEAR(c.boundingRadius(), std::hypot(2.5, 2.5), 1e-5);
}

TEST(MeshData, TrilobeFiguresMatchTheOutline)
{
    const double dl = 1.6, L = 6;
    const MeshShape& t = exampleTrilobe();
    EXPECT_EQ(t.triangleCount(), 4u * 3u * 64u);
    EXPECT_NEAR(t.volume() / (trilobeArea(dl) * L), 1.0, 2e-3);
    EXPECT_NEAR(t.fileCentroid().norm(), 0.0, 1e-6);
    // The lobe tips reach r_c + r = dl (1 / sqrt 3 + 1 / 2) from the axis.
    const double tip = dl * (1 / std::sqrt(3.0) + 0.5);
    EXPECT_NEAR(t.boundingRadius(), std::hypot(tip, 0.5 * L), 1e-5);
    // The smallest width is across the cross-section: the box width along x is
    // 1.5 r_c + 2 r (a tip on +x, two lobes at +-120 degrees).
    EXPECT_NEAR(t.minWidth(), 1.5 * dl / std::sqrt(3.0) + dl, 1e-3);
}

/// Regenerates data/meshes (see data/meshes/README.md):
///   vdbpack_tests --gtest_also_run_disabled_tests --gtest_filter='MeshData.DISABLED_*'
TEST(MeshData, DISABLED_RegenerateExampleMeshes)
{
    writeStl(exampleMesh("cylinder-5x5.stl"), makeCylinderMesh(5, 5, 96), true);
    writeObj(exampleMesh("trilobe-1.6x6.obj"), makeTrilobeMesh(1.6, 6, 64),
             "trilobe extrudate: three touching 1.6 mm lobes, 6 mm long, mm; "
             "vdbpack::makeTrilobeMesh(1.6, 6, 64)");
}
