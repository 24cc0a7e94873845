/// @file tests/shape/MeshResampleTest.cpp
/// @brief Mesh pellets made for a lattice (MeshShape(path, unitScale, voxelSize)): the
/// resampled mesh the poses use, its volume, its size against the file's triangle count,
/// its voxels against the file's mesh at rotations, its sameness on any number of
/// threads, and the meshes it keeps (too few triangles, or too thin to resample).
#include "shape/MeshTestUtil.h"

#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/shape/MeshShape.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

using namespace vdbpack;

namespace {

constexpr double H = 0.4;  // mm per voxel: 25 voxels across the 10 mm spheres
constexpr double R = 5.0;  // sphere radius (mm)

std::string writeMesh(const test::ScratchDir& dir, const std::string& name, const TriangleMesh& mesh)
{
    writeStl(dir.file(name), mesh, true);
    return dir.file(name);
}

/// @return the voxels in one set and not the other, both ways
size_t symmetricDifference(const VoxelSet& a, const VoxelSet& b)
{
    return a.voxelCount() + b.voxelCount() - 2 * a.overlapCount(b);
}

} // namespace

TEST(MeshResample, FineUvSphereKeepsItsVolume)
{
    // 31,680 triangles, far more than 25 voxels across resolve: resampled, to a solid
    // within 0.2 % of the true sphere (the polyhedron itself is 0.05 % short of it), and
    // its volume error against the file's mesh as reported.
    test::ScratchDir dir("mesh-resample-volume");
    const std::string file = writeMesh(dir, "sphere.stl", test::uvSphereMesh(R, 160, 100));
    const MeshShape exact(file);
    const MeshShape shape(file, 1.0, H);
    ASSERT_TRUE(shape.resampled()) << shape.describe();
    EXPECT_EQ(shape.triangleCount(), 31680u);
    EXPECT_LT(shape.poseTriangleCount(), 3000u);
    const double sphere = 4.0 / 3.0 * M_PI * R * R * R;
    EXPECT_NEAR(exact.volume() / sphere, 1.0, 1e-3);
    // volume() stays the file mesh's; the resampled solid's volume follows from its error.
    EXPECT_EQ(shape.volume(), exact.volume());
    const double resampled = exact.volume() * (1.0 + shape.resampleVolumeError());
    EXPECT_NEAR(resampled / sphere, 1.0, 2e-3);
    EXPECT_LE(std::abs(shape.resampleVolumeError()), MeshShape::RESAMPLE_MAX_VOLUME_ERROR);
    EXPECT_NE(shape.describe().find("resampled mesh of"), std::string::npos) << shape.describe();
    EXPECT_NE(shape.describe().find("volume error"), std::string::npos) << shape.describe();

    // The resampled solid at a pose: its voxels give the sphere's volume within the
    // scatter of the surface voxels (5 h^2 sqrt(A / 12), as in MeshVoxelizeTest).
    Pose pose;
    pose.com = Vec3d(0.5 * H, 0.5 * H, 0.5 * H);
    const double v = double(voxelize(shape, pose, H).voxelCount()) * H * H * H;
    EXPECT_NEAR(v, sphere, 5 * H * H * std::sqrt(4 * M_PI * R * R / 12));
}

TEST(MeshResample, TenTimesTheTrianglesGiveAboutTheSameMesh)
{
    // The property that makes a pose's cost independent of the file: 9,800 and 99,224
    // triangles of the same sphere resample to meshes within 10 % of each other in size.
    test::ScratchDir dir("mesh-resample-size");
    const MeshShape coarse(writeMesh(dir, "coarse.stl", test::uvSphereMesh(R, 100, 50)), 1.0, H);
    const MeshShape fine(writeMesh(dir, "fine.stl", test::uvSphereMesh(R, 316, 158)), 1.0, H);
    ASSERT_TRUE(coarse.resampled()) << coarse.describe();
    ASSERT_TRUE(fine.resampled()) << fine.describe();
    EXPECT_EQ(coarse.triangleCount(), 9800u);
    EXPECT_EQ(fine.triangleCount(), 99224u);
    const double ratio = double(fine.poseTriangleCount()) / double(coarse.poseTriangleCount());
    EXPECT_NEAR(ratio, 1.0, 0.1) << coarse.poseTriangleCount() << " and " << fine.poseTriangleCount();
    EXPECT_LT(fine.poseTriangleCount(), fine.triangleCount() / 20);
}

TEST(MeshResample, VoxelsAtRotationsAgreeWithTheFileMesh)
{
    // The resampled sphere and the file's own mesh at the same poses: they differ only
    // where the surfaces differ (within about h / 10 of each other), at most 1.5 % of
    // the sphere's voxels (about 8,200; 0.6-0.7 % when written), and the resampled one
    // is neither fuller nor emptier by more than 0.5 % (0.25 %).
    test::ScratchDir dir("mesh-resample-voxels");
    const std::string file = writeMesh(dir, "sphere.stl", test::uvSphereMesh(R, 160, 100));
    const MeshShape exact(file);
    const MeshShape shape(file, 1.0, H);
    ASSERT_TRUE(shape.resampled());
    std::mt19937 rng(30);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int p = 0; p < 6; ++p) {
        Pose pose;
        pose.rotation = test::randomRotation(rng);
        pose.com = Vec3d(u(rng), u(rng), u(rng));
        SCOPED_TRACE("pose " + std::to_string(p));
        const VoxelSet a = voxelize(exact, pose, H), b = voxelize(shape, pose, H);
        const double n = double(a.voxelCount());
        EXPECT_GT(n, 7000.0);
        EXPECT_LT(double(symmetricDifference(a, b)), 0.015 * n);
        EXPECT_NEAR(double(b.voxelCount()) / n, 1.0, 0.005);
    }
}

TEST(MeshResample, SameMeshOnAnyNumberOfThreads)
{
    // The resampling runs on TBB threads; the mesh it gives, and so every pose, must not
    // depend on their number (a bed and its seed give the same pellets on any threads).
    test::ScratchDir dir("mesh-resample-threads");
    const std::string file = writeMesh(dir, "sphere.stl", test::uvSphereMesh(R, 160, 100));
    std::unique_ptr<MeshShape> one;
    {
        tbb::global_control only(tbb::global_control::max_allowed_parallelism, 1);
        one = std::make_unique<MeshShape>(file, 1.0, H);
    }
    const MeshShape many(file, 1.0, H);
    ASSERT_TRUE(one->resampled());
    EXPECT_EQ(one->poseTriangleCount(), many.poseTriangleCount());
    EXPECT_EQ(one->resampleVolumeError(), many.resampleVolumeError());
    EXPECT_EQ(one->boundingRadius(), many.boundingRadius());
    std::mt19937 rng(31);
    for (int p = 0; p < 4; ++p) {
        Pose pose;
        pose.rotation = test::randomRotation(rng);
        pose.com = Vec3d(0.1 * p, -0.2 * p, 0.3);
        const VoxelSet a = voxelize(*one, pose, H), b = voxelize(many, pose, H);
        EXPECT_EQ(a.voxelCount(), b.voxelCount());
        EXPECT_EQ(symmetricDifference(a, b), 0u);
    }
}

TEST(MeshResample, MeshesTheLatticeResolvesAreKept)
{
    // A 2-triangle-a-face cube and a 192-triangle cylinder have fewer triangles than the
    // resampling would give: their poses use the file's mesh, voxel for voxel, and
    // describe() says why. Without a voxel size there is no resampling to speak of.
    test::ScratchDir dir("mesh-resample-kept");
    for (const auto& [name, mesh] : {std::pair<std::string, TriangleMesh>{"cube.stl", test::boxMesh(Vec3d(-2, -2, -2), Vec3d(2, 2, 2))},
                                     {"cylinder.stl", makeCylinderMesh(6, 5, 48)}}) {
        SCOPED_TRACE(name);
        const std::string file = writeMesh(dir, name, mesh);
        const MeshShape exact(file), shape(file, 1.0, H);
        EXPECT_FALSE(shape.resampled());
        EXPECT_FALSE(exact.resampled());
        EXPECT_TRUE(exact.resampleNote().empty());
        EXPECT_FALSE(shape.resampleNote().empty());
        EXPECT_EQ(shape.poseTriangleCount(), shape.triangleCount());
        EXPECT_NE(shape.describe().find("poses from the file's mesh"), std::string::npos) << shape.describe();
        EXPECT_EQ(exact.describe().find("poses from"), std::string::npos) << exact.describe();
        Pose pose;
        pose.rotation = Quatd(0.9, 0.3, -0.2, 0.1).normalized();
        EXPECT_EQ(symmetricDifference(voxelize(exact, pose, H), voxelize(shape, pose, H)), 0u);
    }
}

TEST(MeshResample, NeedleThinnerThanTheFineVoxelsIsRefused)
{
    // A rod of 0.02 mm diameter and 10 mm length, of 8,000 triangles, so that the
    // resampling is tried: the level set at h / 3 = 0.133 mm cannot hold it (it either
    // loses it or makes it many times too fat), and the poses keep the file's mesh
    // rather than a solid off by more than the bound.
    test::ScratchDir dir("mesh-resample-needle");
    const MeshShape shape(writeMesh(dir, "needle.stl", makeCylinderMesh(0.02, 10, 2000)), 1.0, H);
    EXPECT_FALSE(shape.resampled()) << shape.describe();
    EXPECT_EQ(shape.poseTriangleCount(), shape.triangleCount());
    const std::string& why = shape.resampleNote();
    EXPECT_TRUE(why.find("the resampling failed") != std::string::npos || why.find("% off") != std::string::npos)
        << why;
}
