/// @file tests/shape/MeshVoxelizeTest.cpp
/// @brief Mesh pellets voxelised at poses (MeshShape::latticeColumns()): volumes of a
/// cube, a cylinder and a torus at random rotations, voxel for voxel agreement with
/// contains() and PosedColumns, the analytic Cylinder away from its surface, lines
/// exactly through a cube's faces, edges and vertices, and the same voxels from many
/// threads.
#include "shape/MeshTestUtil.h"

#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/shape/AnalyticShapes.h>
#include <vdbpack/shape/MeshShape.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <gtest/gtest.h>

#include <tbb/parallel_for.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace vdbpack;

namespace {

/// A mesh written as a binary STL into a scratch folder and read back as a pellet.
std::shared_ptr<const MeshShape> meshPellet(const test::ScratchDir& dir, const std::string& name,
                                            const TriangleMesh& mesh)
{
    writeStl(dir.file(name), mesh, true);
    return std::make_shared<MeshShape>(dir.file(name));
}

/// Random poses: COM on a voxel centre (as the engine keeps it) or anywhere.
std::vector<Pose> randomPoses(std::mt19937& rng, int count, double h)
{
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    std::vector<Pose> poses(static_cast<size_t>(count));
    for (int p = 0; p < count; ++p) {
        poses[size_t(p)].rotation = test::randomRotation(rng);
        poses[size_t(p)].com = p % 2 ? Vec3d(u(rng), u(rng), u(rng))
                                     : Vec3d(voxelCentre(3, h), voxelCentre(-7, h), voxelCentre(11, h));
    }
    return poses;
}

/// Visit every voxel (i, j, k) of the bounding box of the posed shape, grown by 2.
template <typename F>
void forBoxVoxels(const Shape& shape, const Pose& pose, double h, F&& f)
{
    const double r = shape.boundingRadius();
    auto lo = [&](double x) { return int32_t(std::floor((x - r) / h)) - 2; };
    auto hi = [&](double x) { return int32_t(std::floor((x + r) / h)) + 2; };
    for (int32_t i = lo(pose.com.x()); i <= hi(pose.com.x()); ++i)
        for (int32_t j = lo(pose.com.y()); j <= hi(pose.com.y()); ++j)
            for (int32_t k = lo(pose.com.z()); k <= hi(pose.com.z()); ++k) f(i, j, k);
}

} // namespace

TEST(MeshVoxelize, VolumeAtRandomRotations)
{
    // The lattice points in a body of surface A at a random pose: each of the A / h^2
    // voxels its surface cuts is in or out at random, so the volume they give scatters
    // about the true one by h^2 sqrt(A / 12); allow 5 of that. The analytic cylinder at
    // the same poses is held to the same bound (a control of the bound itself).
    test::ScratchDir dir("mesh-volume");
    const double h = 0.25;
    struct Case {
        std::string name;
        TriangleMesh mesh;
        double volume;  // of the polyhedron, closed form
    };
    const int sides = 256;
    const double R = 4.0, r = 1.6;
    const std::vector<Case> cases = {
        {"cube", test::boxMesh(Vec3d(-2, -2, -2), Vec3d(2, 2, 2)), 64.0},
        {"cylinder", makeCylinderMesh(5, 5, sides), 0.5 * sides * 6.25 * std::sin(2 * M_PI / sides) * 5},
        {"torus", test::torusMesh(R, r, 96, 48), 0},
    };
    std::mt19937 rng(2024);
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const auto shape = meshPellet(dir, c.name + ".stl", c.mesh);
        // The torus polyhedron has no simple closed form: its volume within the polygons'
        // deficit of the true torus, 2 pi^2 R r^2.
        const double volume = c.volume > 0 ? c.volume : shape->volume();
        if (c.volume > 0) {
            EXPECT_NEAR(shape->volume(), c.volume, 1e-5 * c.volume);
        } else {
            EXPECT_NEAR(shape->volume() / (2 * M_PI * M_PI * R * r * r), 1.0, 0.005);
        }
        const double tol = 5 * h * h * std::sqrt(shape->surfaceArea() / 12);
        const Cylinder exact(5, 5);
        for (const Pose& pose : randomPoses(rng, 12, h)) {
            const double v = double(voxelize(*shape, pose, h).voxelCount()) * h * h * h;
            EXPECT_NEAR(v, volume, tol) << "rotation " << pose.rotation.coeffs().transpose();
            if (c.name == "cylinder") {
                EXPECT_NEAR(double(voxelize(exact, pose, h).voxelCount()) * h * h * h, M_PI / 4 * 125, tol);
            }
        }
    }
}

TEST(MeshVoxelize, ContainsAndPosedColumnsAgreeVoxelForVoxel)
{
    // contains() decides in the body frame, the voxeliser in each pose's own: they agree
    // on every voxel centre. PosedColumns::contains() (the engine's blocker check) agrees
    // exactly: for the first columns asked for, decided alone before any voxelisation,
    // and for all of them after it.
    test::ScratchDir dir("mesh-agree");
    const double h = 0.2;
    const auto shapes = {meshPellet(dir, "torus.stl", test::torusMesh(3.0, 1.2, 48, 16)),
                         meshPellet(dir, "box.stl", test::boxMesh(Vec3d(-1.5, -1, -0.6), Vec3d(1.5, 1, 0.6))),
                         meshPellet(dir, "trilobe.stl", makeTrilobeMesh(1.6, 4, 32))};
    std::mt19937 rng(7);
    for (const auto& shape : shapes) {
        SCOPED_TRACE(shape->path());
        for (const Pose& pose : randomPoses(rng, 6, h)) {
            // Four columns of four strips near the middle, asked for first.
            const PosedColumns posed(*shape, pose, h);
            const int32_t ci = int32_t(std::floor(pose.com.x() / h)), cj = int32_t(std::floor(pose.com.y() / h));
            std::vector<std::vector<Span>> first(4);
            for (int32_t d = 0; d < 4; ++d) posed.column(ci + 2 * d - 3, cj + d - 2, first[size_t(d)]);
            const VoxelSet set = voxelize(*shape, pose, h);
            for (int32_t d = 0; d < 4; ++d) {
                const int32_t a = ci + 2 * d - 3 - set.i0(), b = cj + d - 2 - set.j0();
                EXPECT_EQ(first[size_t(d)], std::vector<Span>(set.columnBegin(a, b), set.columnEnd(a, b))) << d;
            }
            size_t inside = 0;
            forBoxVoxels(*shape, pose, h, [&](int32_t i, int32_t j, int32_t k) {
                const Vec3d centre(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k, h));
                const bool member = set.contains(i, j, k);
                ASSERT_EQ(shape->contains(pose.bodyFromWorld(centre)), member) << i << ' ' << j << ' ' << k;
                ASSERT_EQ(posed.contains(i, j, k), member) << i << ' ' << j << ' ' << k;
                inside += member;
            });
            EXPECT_EQ(inside, set.voxelCount());
            EXPECT_GT(inside, 500u);
        }
    }
}

TEST(MeshVoxelize, AgreesWithTheAnalyticCylinderAwayFromItsSurface)
{
    // A 512-sided prism against Cylinder at the same poses: every voxel where they differ
    // lies within one voxel (plus the polygon's sagitta) of the cylinder's surface.
    test::ScratchDir dir("mesh-cyl");
    const double d = 5, H = 4, h = 0.2;
    const int sides = 512;
    const auto mesh = meshPellet(dir, "cyl.stl", makeCylinderMesh(d, H, sides));
    const Cylinder exact(d, H);
    const double band = h + 0.5 * d * (1 - std::cos(M_PI / sides));
    std::mt19937 rng(31);
    for (const Pose& pose : randomPoses(rng, 8, h)) {
        const VoxelSet a = voxelize(*mesh, pose, h), b = voxelize(exact, pose, h);
        size_t differ = 0;
        forBoxVoxels(exact, pose, h, [&](int32_t i, int32_t j, int32_t k) {
            if (a.contains(i, j, k) == b.contains(i, j, k)) return;
            ++differ;
            const Vec3d p = pose.bodyFromWorld(Vec3d(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k, h)));
            const double radial = std::abs(std::hypot(p.x(), p.y()) - 0.5 * d);
            const double axial = std::abs(std::abs(p.z()) - 0.5 * H);
            const bool nearSide = radial <= band && std::abs(p.z()) <= 0.5 * H + band;
            const bool nearCap = axial <= band && std::hypot(p.x(), p.y()) <= 0.5 * d + band;
            EXPECT_TRUE(nearSide || nearCap) << "voxel " << i << ' ' << j << ' ' << k << " at " << p.transpose();
        });
        // Only centres between the polygon and the circle can differ: the sliver holds
        // about side area x sagitta / 2 / h^3 of them (0.2 here).
        const double sliver = M_PI * d * H * 0.5 * d * (1 - std::cos(M_PI / sides)) / 2 / (h * h * h);
        EXPECT_LE(double(differ), 5 + 10 * sliver);
    }
}

TEST(MeshVoxelize, LinesThroughTheFacesEdgesAndVerticesOfACube)
{
    // The cube [-1, 1]^3 unrotated, its COM on a voxel centre: the lattice lines run
    // along its side faces, its vertical edges, through its corners and along the top and
    // bottom diagonals; the voxel centres on the faces are in on the low side only, so the
    // voxels are exactly those with offsets in [-1, 1)^3 from the centre.
    test::ScratchDir dir("mesh-cube");
    const auto cube = meshPellet(dir, "cube.stl", test::boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)));
    const auto fan = meshPellet(dir, "fan.stl", test::fanBoxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)));
    for (const double h : {0.5, 0.25}) {
        const int n = int(std::lround(2 / h));  // voxels along an edge
        for (const auto& shape : {cube, fan}) {
            SCOPED_TRACE(shape->path() + " h " + std::to_string(h));
            Pose pose;
            pose.com = Vec3d(voxelCentre(4, h), voxelCentre(-3, h), voxelCentre(9, h));
            ASSERT_EQ(shape->fileCentroid(), Vec3d::Zero());  // the vertices stay at exactly +-1
            const VoxelSet set = voxelize(*shape, pose, h);
            EXPECT_EQ(set.voxelCount(), size_t(n * n * n));
            for (int32_t i = 4 - n / 2; i < 4 + n / 2; ++i)
                for (int32_t j = -3 - n / 2; j < -3 + n / 2; ++j) {
                    const Span* first = set.columnBegin(i - set.i0(), j - set.j0());
                    ASSERT_EQ(set.columnEnd(i - set.i0(), j - set.j0()) - first, 1) << i << ' ' << j;
                    EXPECT_EQ(*first, (Span{9 - n / 2, 9 + n / 2 - 1})) << i << ' ' << j;
                }
            // contains() draws the same line: the low faces are in, the high ones out.
            EXPECT_TRUE(shape->contains(Vec3d(-1, -1, -1)));
            EXPECT_FALSE(shape->contains(Vec3d(1, 0, 0)));
            EXPECT_FALSE(shape->contains(Vec3d(0, 1, 0)));
            EXPECT_FALSE(shape->contains(Vec3d(0, 0, 1)));
            EXPECT_TRUE(shape->contains(Vec3d(0, 0, 0)));
        }
    }
}

TEST(MeshVoxelize, OctahedronColumnsThroughItsVertices)
{
    // |x| + |y| + |z| <= 1 at 0.5 mm voxels, COM on a voxel centre: the column through
    // both apexes holds 4 voxels (z in [-1, 1)), the four through edges at distance 0.5
    // two each, and the columns through the equator's edges and vertices none.
    test::ScratchDir dir("mesh-octa");
    const auto octa = meshPellet(dir, "octa.stl", test::octahedronMesh(1.0));
    const double h = 0.5;
    Pose pose;
    pose.com = Vec3d::Constant(voxelCentre(0, h));
    const VoxelSet set = voxelize(*octa, pose, h);
    EXPECT_EQ(set.voxelCount(), 12u);
    auto column = [&](int32_t i, int32_t j) {
        size_t n = 0;
        for (int32_t k = -4; k <= 4; ++k) n += set.contains(i, j, k);
        return n;
    };
    EXPECT_EQ(column(0, 0), 4u);
    using Columns = std::vector<std::pair<int32_t, int32_t>>;
    for (const auto& [i, j] : Columns{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) EXPECT_EQ(column(i, j), 2u) << i << ' ' << j;
    for (const auto& [i, j] : Columns{{1, 1}, {-1, -1}, {1, -1}, {-1, 1}, {2, 0}, {-2, 0}, {0, 2}, {0, -2}})
        EXPECT_EQ(column(i, j), 0u) << i << ' ' << j;
}

TEST(MeshVoxelize, SameVoxelsFromManyThreads)
{
    // Every pose voxelised serially, then again by many threads at once, two meshes
    // interleaved (each thread keeps its last pose: it must never hand one mesh's pose to
    // another or to a different pose).
    test::ScratchDir dir("mesh-threads");
    const auto torus = meshPellet(dir, "torus.stl", test::torusMesh(4.0, 1.6, 48, 16));
    const auto box = meshPellet(dir, "box.stl", test::boxMesh(Vec3d(-2, -1, -1), Vec3d(2, 1, 1)));
    const double h = 0.25;
    std::mt19937 rng(5);
    const std::vector<Pose> poses = randomPoses(rng, 48, h);
    std::vector<VoxelSet> serial;
    for (size_t p = 0; p < poses.size(); ++p) serial.push_back(voxelize(p % 3 ? *torus : *box, poses[p], h));
    for (int round = 0; round < 3; ++round) {
        std::vector<VoxelSet> parallel(poses.size());
        tbb::parallel_for(size_t(0), 4 * poses.size(), [&](size_t n) {
            const size_t p = (n * 7 + size_t(round)) % poses.size();  // each pose several times
            VoxelSet v = voxelize(p % 3 ? *torus : *box, poses[p], h);
            if (n < poses.size()) parallel[p] = std::move(v);
            else EXPECT_TRUE(v == serial[p]) << "pose " << p;
        });
        for (size_t p = 0; p < poses.size(); ++p) EXPECT_TRUE(parallel[p] == serial[p]) << "pose " << p;
    }
}

TEST(MeshVoxelize, PosedColumnsOfTwoPosesInterleaved)
{
    // Two poses' columns alive on one thread and asked in turn, as the engine asks a
    // blocker check and a trial: each answers for its own pose.
    test::ScratchDir dir("mesh-interleave");
    const auto torus = meshPellet(dir, "torus.stl", test::torusMesh(4.0, 1.6, 48, 16));
    const double h = 0.25;
    std::mt19937 rng(9);
    const std::vector<Pose> poses = randomPoses(rng, 2, h);
    const VoxelSet a = voxelize(*torus, poses[0], h), b = voxelize(*torus, poses[1], h);
    const PosedColumns pa(*torus, poses[0], h), pb(*torus, poses[1], h);
    size_t checked = 0;
    forBoxVoxels(*torus, poses[0], h, [&](int32_t i, int32_t j, int32_t k) {
        ASSERT_EQ(pa.contains(i, j, k), a.contains(i, j, k));
        ASSERT_EQ(pb.contains(i, j, k), b.contains(i, j, k));
        if (checked++ % 4096 == 0) {
            ASSERT_TRUE(voxelize(*torus, poses[checked % 2], h) == (checked % 2 ? b : a));
        }
    });
    EXPECT_GT(checked, 10000u);
}
