/// @file tests/grid/VoxelSetTest.cpp
/// @brief VoxelSet and voxelize(): exact agreement with a brute-force voxel-centre test,
/// membership, overlap counts and equality.
#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/shape/AnalyticShapes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace vdbpack;

namespace {

Quatd randomRotation(std::mt19937& rng)
{
    std::normal_distribution<double> g(0.0, 1.0);
    Quatd q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    return q;
}

/// The set of voxels of edge h whose centres the posed shape contains, found by testing
/// every voxel centre of the bounding sphere's box grown by @a margin voxels.
VoxelSet bruteForce(const Shape& shape, const Pose& pose, double h, int margin = 2)
{
    const double r = shape.boundingRadius();
    const Vec3d lo = pose.com - Vec3d::Constant(r), hi = pose.com + Vec3d::Constant(r);
    auto first = [&](double x) { return int32_t(std::floor(x / h)) - margin; };
    auto last = [&](double x) { return int32_t(std::floor(x / h)) + margin; };
    const int32_t i0 = first(lo.x()), i1 = last(hi.x()), j0 = first(lo.y()), j1 = last(hi.y());
    const int32_t k0 = first(lo.z()), k1 = last(hi.z());
    VoxelSet set;
    set.reset(i0, j0, i1 - i0 + 1, j1 - j0 + 1);
    std::vector<Span> runs;
    for (int32_t i = i0; i <= i1; ++i) {
        for (int32_t j = j0; j <= j1; ++j) {
            runs.clear();
            for (int32_t k = k0; k <= k1; ++k) {
                const Vec3d c(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k, h));
                if (!shape.contains(pose.bodyFromWorld(c))) continue;
                if (!runs.empty() && runs.back().z1 == k - 1) runs.back().z1 = k;
                else runs.push_back({k, k});
            }
            set.addColumn(runs.data(), runs.data() + runs.size());
        }
    }
    set.finish();
    return set;
}

struct Case {
    std::string name;
    ShapePtr shape;
    double h;
};

std::vector<Case> cases()
{
    return {
        {"sphere", std::make_shared<Sphere>(5.0), 0.25},
        {"cylinder", std::make_shared<Cylinder>(5.3, 3.6), 0.2},
        {"ring", makeRing(6.0, 6.0, 3.0), 0.2},
        {"multihole", makeMultiHole(6.0, 5.0, 4, 1.0, 1.6), 0.15},
        {"trilobe", std::make_shared<LobedExtrudate>(3, 2.0, 5.0), 0.15},
        {"quadrilobe", std::make_shared<LobedExtrudate>(4, 1.5, 4.0, 1.6), 0.15},
    };
}

/// Poses: random, axis-aligned (identity, quarter turns about x and y), all with the COM
/// off the lattice planes, some at negative coordinates.
std::vector<Pose> poses(std::mt19937& rng)
{
    std::uniform_real_distribution<double> u(-20.0, 20.0);
    std::vector<Pose> out;
    const Quatd axisAligned[] = {Quatd::Identity(),
                                 Quatd(Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitX())),
                                 Quatd(Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitY())),
                                 Quatd(Eigen::AngleAxisd(0.3, Vec3d::UnitZ()))};
    for (const Quatd& q : axisAligned) {
        Pose p;
        p.com = Vec3d(u(rng), u(rng), u(rng));
        p.rotation = q;
        out.push_back(p);
    }
    for (int n = 0; n < 4; ++n) {
        Pose p;
        p.com = Vec3d(u(rng), u(rng), u(rng));
        p.rotation = randomRotation(rng);
        out.push_back(p);
    }
    return out;
}

size_t bruteOverlap(const VoxelSet& a, const VoxelSet& b, int32_t di, int32_t dj, int32_t dk)
{
    size_t n = 0;
    a.forEachRun([&](int32_t i, int32_t j, int32_t z0, int32_t z1) {
        for (int32_t k = z0; k <= z1; ++k) n += b.contains(i + di, j + dj, k + dk);
    });
    return n;
}

} // namespace

TEST(VoxelSet, VoxelizeEqualsBruteForceVoxelCentres)
{
    // Exact equality, voxel for voxel, over the whole bounding box.
    std::mt19937 rng(31);
    for (const Case& c : cases()) {
        int q = 0;
        for (const Pose& pose : poses(rng)) {
            SCOPED_TRACE(c.name + " pose " + std::to_string(q++));
            const VoxelSet fast = voxelize(*c.shape, pose, c.h);
            const VoxelSet slow = bruteForce(*c.shape, pose, c.h);
            ASSERT_FALSE(slow.empty());
            EXPECT_EQ(fast.voxelCount(), slow.voxelCount());
            EXPECT_EQ(fast.kMin(), slow.kMin());
            EXPECT_EQ(fast.kMax(), slow.kMax());
            EXPECT_TRUE(fast == slow);
            EXPECT_TRUE(slow == fast);
        }
    }
}

TEST(VoxelSet, ContainsMatchesShape)
{
    std::mt19937 rng(8);
    const auto ring = makeRing(6.0, 4.0, 3.0);
    Pose pose;
    pose.com = Vec3d(-3.13, 7.71, 2.05);
    pose.rotation = randomRotation(rng);
    const double h = 0.2;
    const VoxelSet set = voxelize(*ring, pose, h);
    size_t inside = 0;
    // Every voxel of the box and a margin of 3 outside it (where contains() is false).
    for (int32_t i = set.i0() - 3; i < set.i0() + set.ni() + 3; ++i)
        for (int32_t j = set.j0() - 3; j < set.j0() + set.nj() + 3; ++j)
            for (int32_t k = set.kMin() - 3; k <= set.kMax() + 3; ++k) {
                const Vec3d c(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k, h));
                const bool want = ring->contains(pose.bodyFromWorld(c));
                ASSERT_EQ(set.contains(i, j, k), want) << i << " " << j << " " << k;
                inside += want;
            }
    EXPECT_EQ(inside, set.voxelCount());
    size_t runVoxels = 0;
    set.forEachRun([&](int32_t, int32_t, int32_t z0, int32_t z1) { runVoxels += size_t(z1 - z0 + 1); });
    EXPECT_EQ(runVoxels, set.voxelCount());
    EXPECT_GT(set.runCount(), 0u);
}

TEST(VoxelSet, OverlapCountMatchesBruteForce)
{
    std::mt19937 rng(12);
    const double h = 0.25;
    const auto ring = makeRing(6.0, 6.0, 2.5);
    const auto tri = std::make_shared<LobedExtrudate>(3, 2.5, 6.0);
    Pose pa, pb;
    pa.com = Vec3d(1.1, 2.3, 3.7);
    pa.rotation = randomRotation(rng);
    pb.com = Vec3d(3.2, 1.9, 5.1);  // overlapping the first
    pb.rotation = randomRotation(rng);
    const VoxelSet a = voxelize(*ring, pa, h), b = voxelize(*tri, pb, h);
    ASSERT_GT(bruteOverlap(a, b, 0, 0, 0), 0u);
    EXPECT_EQ(a.overlapCount(b), bruteOverlap(a, b, 0, 0, 0));
    EXPECT_EQ(b.overlapCount(a), bruteOverlap(a, b, 0, 0, 0));
    EXPECT_EQ(a.overlapCount(a), a.voxelCount());
    // Shifted copies, including shifts that separate the bodies completely.
    std::uniform_int_distribution<int32_t> shift(-14, 14);
    for (int q = 0; q < 40; ++q) {
        const int32_t di = shift(rng), dj = shift(rng), dk = shift(rng);
        EXPECT_EQ(a.overlapCount(b, di, dj, dk), bruteOverlap(a, b, di, dj, dk)) << di << " " << dj << " " << dk;
        EXPECT_EQ(a.overlapCount(a, di, dj, dk), bruteOverlap(a, a, di, dj, dk)) << di << " " << dj << " " << dk;
    }
    EXPECT_EQ(a.overlapCount(b, 1000, 0, 0), 0u);
    EXPECT_EQ(a.overlapCount(b, 0, 0, -1000), 0u);
    EXPECT_EQ(a.overlapCount(VoxelSet()), 0u);
}

TEST(VoxelSet, WholeVoxelTranslationShiftsIndices)
{
    // Moving the COM by whole voxels re-voxelises to exactly the same set shifted in
    // index space (voxelize() promises this; the engine relies on it), for a COM off the
    // lattice and one on a voxel centre.
    std::mt19937 rng(3);
    const double h = 0.2;
    const auto mh = makeMultiHole(6.0, 5.0, 4, 1.0, 1.6);
    const Vec3d coms[] = {Vec3d(0.537, -1.219, 4.481), Vec3d(voxelCentre(3, h), voxelCentre(-8, h), voxelCentre(21, h))};
    for (const Vec3d& com : coms) {
        Pose p;
        p.com = com;
        p.rotation = randomRotation(rng);
        Pose moved = p;
        moved.com += Vec3d(7 * h, -3 * h, 11 * h);
        VoxelSet a = voxelize(*mh, p, h);
        const VoxelSet b = voxelize(*mh, moved, h);
        EXPECT_EQ(a.voxelCount(), b.voxelCount());
        EXPECT_EQ(a.overlapCount(b, 7, -3, 11), a.voxelCount());
        EXPECT_FALSE(a == b);
        a.shift(7, -3, 11);
        EXPECT_TRUE(a == b);
        EXPECT_EQ(a.kMin(), b.kMin());
        EXPECT_EQ(a.i0(), b.i0());
    }
}

TEST(VoxelSet, VoxelizeIntoReusesTheSet)
{
    std::mt19937 rng(17);
    const double h = 0.2;
    const ShapePtr shapes[] = {makeRing(6.0, 6.0, 3.0), std::make_shared<Sphere>(2.0),
                               std::make_shared<LobedExtrudate>(4, 1.5, 4.0)};
    VoxelSet set;
    for (int q = 0; q < 6; ++q) {
        const Shape& shape = *shapes[q % 3];
        Pose p;
        p.com = Vec3d(0.1 * q, -0.37, 2.9);
        p.rotation = randomRotation(rng);
        voxelizeInto(set, shape, p, h);
        EXPECT_TRUE(set == voxelize(shape, p, h)) << q;
        EXPECT_TRUE(set == bruteForce(shape, p, h)) << q;
    }
}

TEST(VoxelSet, PosedColumnsContainsExactlyTheVoxelisedVoxels)
{
    // The engine rejects rotation trials on one voxel through PosedColumns::contains();
    // it must answer exactly what voxelize() builds, inside and outside the column box.
    std::mt19937 rng(29);
    const double h = 0.25;
    const ShapePtr shapes[] = {makeRing(6.0, 6.0, 3.0), std::make_shared<Cylinder>(4.0, 3.0),
                               std::make_shared<LobedExtrudate>(3, 1.5, 4.0)};
    for (int q = 0; q < 6; ++q) {
        const Shape& shape = *shapes[q % 3];
        Pose p;
        p.com = Vec3d(0.13 * q, -0.41, 1.7 + 0.05 * q);
        p.rotation = randomRotation(rng);
        const VoxelSet set = voxelize(shape, p, h);
        // Brute force agrees with voxelize (tested above), so it names the members here.
        const VoxelSet ref = bruteForce(shape, p, h);
        ASSERT_TRUE(set == ref) << q;
        const PosedColumns cols(shape, p, h);
        size_t inside = 0;
        const int32_t m = 3; // beyond the box on every side
        for (int32_t i = set.i0() - m; i < set.i0() + set.ni() + m; ++i)
            for (int32_t j = set.j0() - m; j < set.j0() + set.nj() + m; ++j)
                for (int32_t k = set.kMin() - m; k <= set.kMax() + m; ++k) {
                    const Vec3d c(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k, h));
                    const bool member = shape.contains(p.bodyFromWorld(c));
                    ASSERT_EQ(cols.contains(i, j, k), member) << q << " at " << i << " " << j << " " << k;
                    inside += member;
                }
        EXPECT_EQ(inside, set.voxelCount()) << q;
    }
}

TEST(VoxelSet, EqualityOperator)
{
    std::mt19937 rng(21);
    const double h = 0.2;
    const auto cyl = std::make_shared<Cylinder>(4.0, 3.0);
    Pose p;
    p.com = Vec3d(0.31, 0.47, 0.93);
    p.rotation = randomRotation(rng);
    const VoxelSet a = voxelize(*cyl, p, h);
    const VoxelSet copy = a;
    EXPECT_TRUE(a == a);
    EXPECT_TRUE(a == copy);
    EXPECT_TRUE(a == voxelize(*cyl, p, h));
    // Same voxels in a larger box of columns.
    EXPECT_TRUE(a == bruteForce(*cyl, p, h, 6));
    // Same count, shifted by one voxel: different sets.
    Pose shifted = p;
    shifted.com.x() += h;
    const VoxelSet b = voxelize(*cyl, shifted, h);
    ASSERT_EQ(a.voxelCount(), b.voxelCount());
    EXPECT_FALSE(a == b);
    // Another orientation.
    Pose turned = p;
    turned.rotation = randomRotation(rng);
    EXPECT_FALSE(a == voxelize(*cyl, turned, h));
    // Empty sets are equal whatever their boxes.
    VoxelSet e1, e2;
    e2.reset(5, 5, 3, 3);
    e2.finish();
    EXPECT_TRUE(e1 == e2);
    EXPECT_FALSE(e1 == a);
    EXPECT_TRUE(e2.empty());
}

TEST(VoxelSet, ResetAddColumnAndQueries)
{
    VoxelSet s;
    s.reset(-2, 3, 2, 2);
    const Span c0[] = {{-5, -3}, {4, 4}};
    const Span c1[] = {{0, 2}};
    s.addColumn(c0, c0 + 2);  // (-2, 3)
    s.addColumn(c1, c1 + 1);  // (-2, 4)
    s.addColumn(nullptr, nullptr);  // (-1, 3)
    s.finish();                     // (-1, 4) empty
    EXPECT_EQ(s.voxelCount(), 7u);
    EXPECT_EQ(s.runCount(), 3u);
    EXPECT_EQ(s.kMin(), -5);
    EXPECT_EQ(s.kMax(), 4);
    EXPECT_TRUE(s.contains(-2, 3, -4));
    EXPECT_TRUE(s.contains(-2, 3, 4));
    EXPECT_FALSE(s.contains(-2, 3, 0));
    EXPECT_TRUE(s.contains(-2, 4, 1));
    EXPECT_FALSE(s.contains(-1, 4, 1));
    EXPECT_FALSE(s.contains(-3, 3, -4));
    EXPECT_EQ(s.columnEnd(1, 1) - s.columnBegin(1, 1), 0);
}
