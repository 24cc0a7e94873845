/// @file tests/packing/DescentTest.cpp
/// @brief The descent move's geometry: gravity projected onto the motions that contacts
/// allow (against the motion of a frictionless rigid sphere), and contact patches.
#include "packing/Descent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace vdbpack;
using namespace vdbpack::detail;

namespace {

Vec3d unit(double x, double y, double z) { return Vec3d(x, y, z).normalized(); }

void expectNear(const Vec3d& a, const Vec3d& b, const char* what)
{
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-9) << what << ": got (" << a.transpose() << "), expected (" << b.transpose() << ")";
}

} // namespace

TEST(DescentDirection, FreeFallsAndAWallDoesNotHold)
{
    expectNear(descentDirection({}), Vec3d(0, 0, -1), "no contact");
    // A wall's normal is horizontal: gravity slides the pellet down along it.
    expectNear(descentDirection({Vec3d(-1, 0, 0)}), Vec3d(0, 0, -1), "a wall");
}

TEST(DescentDirection, AFloorHoldsAndASlopeIsRolledDownAtSineOfItsAngle)
{
    expectNear(descentDirection({Vec3d(0, 0, 1)}), Vec3d::Zero(), "a floor");
    // On a slope of 30 degrees (normal tilted towards +x) a frictionless body accelerates
    // at g sin 30 along the slope, down towards +x.
    const double a = M_PI / 6;
    const Vec3d v = descentDirection({Vec3d(std::sin(a), 0, std::cos(a))});
    EXPECT_NEAR(v.norm(), std::sin(a), 1e-12);
    expectNear(v.normalized(), Vec3d(std::cos(a), 0, -std::sin(a)), "down the slope");
}

TEST(DescentDirection, TwoSupportsMakeAGrooveAndThreeCradle)
{
    // A sphere resting on two spheres side by side along y (contact normals tilted 40
    // degrees off the vertical towards -y and +y) and shifted towards +x: it rolls down
    // the groove, a direction with no y part.
    const double t = 40 * M_PI / 180;
    const Vec3d n1 = unit(0.3, -std::sin(t), std::cos(t)), n2 = unit(0.3, std::sin(t), std::cos(t));
    const Vec3d v = descentDirection({n1, n2});
    ASSERT_GT(v.norm(), 0.05);
    EXPECT_NEAR(v.y(), 0.0, 1e-12);
    EXPECT_GT(v.x(), 0.0);
    EXPECT_LT(v.z(), 0.0);
    EXPECT_NEAR(v.dot(n1), 0.0, 1e-12) << "it keeps touching both";
    EXPECT_NEAR(v.dot(n2), 0.0, 1e-12);
    // A third support on the +x side, under the centre's reach: the pocket holds it.
    expectNear(descentDirection({n1, n2, unit(-0.8, 0, 0.6)}), Vec3d::Zero(), "a pocket of three");
}

TEST(DescentDirection, ASphereOnASphereAgainstAWallRollsAlongTheWall)
{
    // The case that left spheres hanging at the wall: a support below on the -x side
    // (it would roll towards +x) and the wall at +x. It goes down and along the wall's
    // tangent (y), touching both.
    const Vec3d support = unit(0.6, 0.3, 0.74), wall = Vec3d(-1, 0, 0);
    const Vec3d v = descentDirection({support, wall});
    ASSERT_GT(v.norm(), 0.05);
    EXPECT_NEAR(v.x(), 0.0, 1e-12);
    EXPECT_GT(v.y(), 0.0);
    EXPECT_LT(v.z(), 0.0);
    EXPECT_GE(v.dot(support), -1e-12);
}

TEST(ContactNormals, OneNormalPerPatchThroughItsCentroid)
{
    // A 3 x 3 patch right below the COM, each voxel given twice (two probes saw it), and a
    // single voxel to the side: two contacts, the patch pushing straight up.
    std::vector<Contact> c;
    for (int rep = 0; rep < 2; ++rep)
        for (int x = -1; x <= 1; ++x)
            for (int y = -1; y <= 1; ++y) c.push_back({Vec3d(x, y, -5), Vec3d::UnitZ()});
    c.push_back({Vec3d(6, 0, 0), Vec3d(-1, 0, 0)});
    std::vector<Vec3d> n;
    contactNormals(c, n);
    ASSERT_EQ(n.size(), 2u);
    expectNear(n[0].z() > 0.5 ? n[0] : n[1], Vec3d(0, 0, 1), "the patch below");
    expectNear(n[0].z() > 0.5 ? n[1] : n[0], Vec3d(-1, 0, 0), "the voxel to the side");
    // A diagonal step (corner neighbours) still joins one patch.
    n.clear();
    contactNormals({{Vec3d(0, 0, -5), Vec3d::UnitZ()}, {Vec3d(1, 1, -4), Vec3d::UnitZ()}}, n);
    EXPECT_EQ(n.size(), 1u);
}
