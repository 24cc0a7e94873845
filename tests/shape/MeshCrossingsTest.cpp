/// @file tests/shape/MeshCrossingsTest.cpp
/// @brief The exact crossings of lines along z with closed meshes (src/shape/MeshCrossings.h,
/// src/shape/PosedMesh.h): even counts through every vertex and edge, the tie rule on the
/// faces, edges and vertices of an axis-aligned box and an octahedron, the posed lattice
/// against the body frame, and a column decided alone against the whole pose.
#include "shape/MeshCrossings.h"
#include "shape/MeshTestUtil.h"
#include "shape/PosedMesh.h"

#include <vdbpack/shape/TriangleMesh.h>

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

using namespace vdbpack;
using vdbpack::detail::BodyCrossings;
using vdbpack::detail::BodyMesh;
using vdbpack::detail::PosedMesh;

namespace {

double reachOf(const TriangleMesh& m)
{
    double r = 0;
    for (const Vec3d& p : m.points) r = std::max({r, std::abs(p.x()), std::abs(p.y())});
    return r;
}

std::vector<double> crossingsAt(const BodyCrossings& c, double x, double y)
{
    std::vector<double> out;
    c.crossings(x, y, out);
    return out;
}

struct Named {
    std::string name;
    TriangleMesh mesh;
};

std::vector<Named> meshes()
{
    std::vector<Named> out = {
        {"box", test::boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1))},
        {"fan box", test::fanBoxMesh(Vec3d(-1, -2, -0.5), Vec3d(1.5, 2, 0.5))},
        {"octahedron", test::octahedronMesh(1.0)},
        {"torus", test::torusMesh(4.0, 1.6, 48, 16)},
        {"cylinder", makeCylinderMesh(5, 5, 96)},
        {"trilobe", makeTrilobeMesh(1.6, 6, 64)},
    };
    for (Named& n : out) validateMesh(n.mesh, n.name);  // closed and consistently oriented
    return out;
}

} // namespace

TEST(MeshCrossings, LinesThroughVerticesAndEdgesCrossAnEvenNumberOfTimes)
{
    // Every vertex and points along every edge, for meshes standing as built (vertical
    // faces, edges and lines through shared vertices) and turned about x.
    for (const Named& n : meshes()) {
        for (double tilt : {0.0, 0.7}) {
            SCOPED_TRACE(n.name + " tilted " + std::to_string(tilt));
            TriangleMesh m = n.mesh;
            const Eigen::Matrix3d turn = Eigen::AngleAxisd(tilt, Vec3d::UnitX()).toRotationMatrix();
            for (Vec3d& p : m.points) p = turn * p;
            const BodyCrossings c(m.points, m.triangles, reachOf(m));
            size_t crossed = 0;
            for (const Vec3d& p : m.points) {
                const size_t k = crossingsAt(c, p.x(), p.y()).size();
                ASSERT_EQ(k % 2, 0u) << "vertex " << p.transpose();
                crossed += k;
            }
            for (const auto& t : m.triangles)
                for (int e = 0; e < 3; ++e) {
                    const Vec3d& a = m.points[t[size_t(e)]];
                    const Vec3d& b = m.points[t[size_t((e + 1) % 3)]];
                    for (double f : {0.5, 0.25, 1.0 / 3.0}) {
                        const Vec3d p = a + f * (b - a);
                        ASSERT_EQ(crossingsAt(c, p.x(), p.y()).size() % 2, 0u) << "edge point " << p.transpose();
                    }
                }
            EXPECT_GT(crossed, 0u);
        }
    }
}

TEST(MeshCrossings, BoxFacesEdgesAndVerticesAreHalfOpen)
{
    // Lines on the side faces, the vertical edges, the corners and the faces' diagonals of
    // [-1, 1]^3: inside for -1 <= x < 1 and -1 <= y < 1 (a line through (x + e, y + e^2)).
    for (const TriangleMesh& m : {test::boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)),
                                  test::fanBoxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1))}) {
        const BodyCrossings c(m.points, m.triangles, 1.0);
        for (double x = -1.5; x <= 1.5; x += 0.25)
            for (double y = -1.5; y <= 1.5; y += 0.25) {
                const bool in = x >= -1 && x < 1 && y >= -1 && y < 1;
                EXPECT_EQ(crossingsAt(c, x, y), (in ? std::vector<double>{-1.0, 1.0} : std::vector<double>{}))
                    << x << ' ' << y;
            }
        EXPECT_TRUE(c.inside(Vec3d(-1, -1, -1)));   // the low corner is in ...
        EXPECT_FALSE(c.inside(Vec3d(0, 0, 1)));     // ... the top face is not
        EXPECT_FALSE(c.inside(Vec3d(1, 0, 0)));     // nor the +x face
        EXPECT_TRUE(c.inside(Vec3d(0.5, 0.5, 0.999999)));
    }
}

TEST(MeshCrossings, OctahedronThroughItsVerticesAndEdges)
{
    const TriangleMesh m = test::octahedronMesh(1.0);
    const BodyCrossings c(m.points, m.triangles, 1.0);
    using V = std::vector<double>;
    EXPECT_EQ(crossingsAt(c, 0, 0), (V{-1, 1}));        // both apexes, four triangles each
    EXPECT_EQ(crossingsAt(c, 0.5, 0), (V{-0.5, 0.5}));  // on edges from (1, 0, 0) to the apexes
    EXPECT_EQ(crossingsAt(c, 0, -0.5), (V{-0.5, 0.5}));
    EXPECT_EQ(crossingsAt(c, 0.5, 0.5), V{});           // on the equator edge, moved out
    EXPECT_EQ(crossingsAt(c, -0.5, -0.5), (V{0, 0}));   // on the equator edge, moved in
    EXPECT_EQ(crossingsAt(c, 1, 0), V{});               // the equator vertex, moved out
    EXPECT_EQ(crossingsAt(c, -1, 0), (V{0, 0}));        // ... moved in
    EXPECT_TRUE(c.inside(Vec3d(0, 0, -1)));
    EXPECT_FALSE(c.inside(Vec3d(0, 0, 1)));
    EXPECT_FALSE(c.inside(Vec3d(-0.5, -0.5, 0)));       // a zero-length run
}

TEST(MeshCrossings, PosedIdentityLatticeMatchesTheBodyFrame)
{
    // Unrotated, with the COM on a voxel centre of a 0.25 mm lattice, the columns pass
    // through the box's edges and vertices: both frames decide them alike.
    const TriangleMesh m = test::fanBoxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1));
    const BodyCrossings body(m.points, m.triangles, 1.0);
    PosedLattice l;
    l.h = 0.25;
    l.a0 = l.b0 = l.c0 = -6;
    l.a1 = l.b1 = 6;
    l.n = 13;
    const BodyMesh mesh(m.points, m.triangles, std::sqrt(3.0));
    PosedMesh posed;
    posed.build(mesh, l, 1);
    EXPECT_TRUE(posed.matches(1, l));
    EXPECT_FALSE(posed.matches(2, l));
    for (int32_t a = l.a0; a <= l.a1; ++a)
        for (int32_t b = l.b0; b <= l.b1; ++b) {
            const double *first, *last;
            posed.crossings(a, b, first, last);
            EXPECT_EQ(std::vector<double>(first, last), crossingsAt(body, l.x(a), l.y(b))) << a << ' ' << b;
        }
}

TEST(MeshCrossings, PosedColumnsCrossEvenlyAloneAndWithThePose)
{
    // Every column of random poses: an even number of crossings, sorted, and the same
    // heights, bit for bit, whether the column is decided alone or with the whole pose.
    std::mt19937 rng(11);
    for (const Named& n : meshes()) {
        SCOPED_TRACE(n.name);
        double radius = 0;
        for (const Vec3d& p : n.mesh.points) radius = std::max(radius, p.norm());
        const BodyMesh mesh(n.mesh.points, n.mesh.triangles, radius);
        PosedMesh alone, whole;
        std::vector<double> line;
        for (int pose = 0; pose < 10; ++pose) {
            PosedLattice l;
            l.bodyFromWorld = test::randomRotation(rng).conjugate().toRotationMatrix();
            l.h = radius / 20;
            l.frac = Vec3d(0.3, -0.1, 0.45) * l.h * (pose % 2);
            l.a0 = l.b0 = l.c0 = -22;
            l.a1 = l.b1 = 22;
            l.n = 45;
            alone.build(mesh, l, 1);
            whole.build(mesh, l, 1);
            size_t crossings = 0;
            for (int32_t a = l.a0; a <= l.a1; ++a)
                for (int32_t b = l.b0; b <= l.b1; ++b) {
                    const double *first, *last;
                    whole.poseCrossings(a, b, first, last);
                    ASSERT_EQ((last - first) % 2, 0) << a << ' ' << b;
                    ASSERT_TRUE(std::is_sorted(first, last));
                    alone.lineCrossings(a, b, line);
                    ASSERT_EQ(line, std::vector<double>(first, last)) << a << ' ' << b;
                    crossings += size_t(last - first);
                }
            EXPECT_GT(crossings, 200u);
        }
    }
}
