/// @file tests/shape/AnalyticShapesTest.cpp
/// @brief Analytic shapes: figures against independent formulas, the line classifier
/// against contains(), voxel volume and hole connectivity, the paper's d_pv, errors.
#include <vdbpack/Error.h>
#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/shape/AnalyticShapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace vdbpack;

namespace {

constexpr double PI = M_PI;

/// Uniformly distributed random rotation.
Quatd randomRotation(std::mt19937& rng)
{
    std::normal_distribution<double> g(0.0, 1.0);
    Quatd q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    return q;
}

Vec3d randomUnit(std::mt19937& rng)
{
    std::normal_distribution<double> g(0.0, 1.0);
    return Vec3d(g(rng), g(rng), g(rng)).normalized();
}

/// A named shape with its "diameter" for resolution purposes (mm): outer diameter for
/// spheres and cylinders, circumscribed diameter for lobed extrudates.
struct ShapeCase {
    std::string name;
    std::function<ShapePtr()> make;
    double diameter;
};

const std::vector<ShapeCase>& shapeCases()
{
    static const std::vector<ShapeCase> cases = {
        {"Sphere", [] { return std::make_shared<Sphere>(10.0); }, 10.0},
        {"EquilateralCylinder", [] { return std::make_shared<Cylinder>(12.7, 12.7); }, 12.7},
        {"FlatCylinder", [] { return std::make_shared<Cylinder>(5.3, 3.6); }, 5.3},
        {"LongCylinder", [] { return std::make_shared<Cylinder>(3.0, 9.0); }, 3.0},
        {"Ring", [] { return makeRing(12.7, 12.7, 6.0); }, 12.7},
        {"ThinHoleRing", [] { return makeRing(12.7, 12.7, 2.0); }, 12.7},
        {"MultiHole", [] { return makeMultiHole(12.7, 12.7, 4, 2.0, 3.2); }, 12.7},
        {"SevenHole", [] {
             std::vector<Cylinder::Hole> holes{{0.0, 0.0, 1.5}};
             for (int k = 0; k < 6; ++k)
                 holes.push_back({3.5 * std::cos(PI * k / 3), 3.5 * std::sin(PI * k / 3), 1.5});
             return std::make_shared<Cylinder>(12.0, 8.0, holes);
         }, 12.0},
        {"Trilobe", [] { return std::make_shared<LobedExtrudate>(3, 4.0, 10.0); },
         2.0 * (4.0 / std::sqrt(3.0)) + 4.0},
        {"Quadrilobe", [] { return std::make_shared<LobedExtrudate>(4, 3.0, 8.0); },
         2.0 * (3.0 / std::sqrt(2.0)) + 3.0},
        {"OverlappingTrilobe", [] { return std::make_shared<LobedExtrudate>(3, 4.0, 6.0, 1.8); },
         2.0 * 1.8 + 4.0},
        {"SeparatedQuadrilobe", [] { return std::make_shared<LobedExtrudate>(4, 3.0, 8.0, 3.0); },
         2.0 * 3.0 + 3.0},
    };
    return cases;
}

std::vector<std::string> shapeCaseNames()
{
    std::vector<std::string> names;
    for (const ShapeCase& c : shapeCases()) names.push_back(c.name);
    return names;
}

const ShapeCase& shapeCase(const std::string& name)
{
    for (const ShapeCase& c : shapeCases())
        if (c.name == name) return c;
    throw std::runtime_error("no shape case " + name);
}

// -------------------------------------------------------------------------------------
// Independent outline of a lobed section: boundary vertices in counter-clockwise order,
// each followed by either a straight edge or a lobe arc. Area = shoelace of the vertices
// plus the circular segments of the arcs; perimeter = sum of edge and arc lengths.

struct Outline {
    double area = 0, perimeter = 0;
};

Outline lobeOutline(int n, double dl, double rc)
{
    const double rho = 0.5 * dl;
    std::vector<Eigen::Vector2d> c(n);
    for (int k = 0; k < n; ++k) c[k] = rc * Eigen::Vector2d(std::cos(2 * PI * k / n), std::sin(2 * PI * k / n));
    const double s = (c[1] - c[0]).norm();

    struct Piece {
        Eigen::Vector2d start;
        bool arc;          // arc on lobe `lobe` from start to the next piece's start
        int lobe;
    };
    std::vector<Piece> pieces;
    for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d a = c[k], b = c[(k + 1) % n], e = (b - a).normalized();
        // Within rounding of touching (the default r_c) take the lobes as touching: the
        // perimeter has a square-root singularity there.
        if (2 * rho > s * (1 + 1e-14)) {
            // Outer intersection point of lobes k and k + 1, then the arc of lobe k + 1.
            const Eigen::Vector2d m = 0.5 * (a + b);
            const Eigen::Vector2d x = m + std::sqrt(rho * rho - 0.25 * s * s) * m.normalized();
            pieces.push_back({x, true, (k + 1) % n});
        } else {
            // Leave lobe k along the polygon edge, enter lobe k + 1.
            pieces.push_back({a + rho * e, false, -1});
            pieces.push_back({b - rho * e, true, (k + 1) % n});
        }
    }
    Outline o;
    const size_t m = pieces.size();
    for (size_t q = 0; q < m; ++q) {
        const Eigen::Vector2d p0 = pieces[q].start, p1 = pieces[(q + 1) % m].start;
        o.area += 0.5 * (p0.x() * p1.y() - p1.x() * p0.y());
        if (pieces[q].arc) {
            const Eigen::Vector2d cc = c[pieces[q].lobe];
            double phi = std::atan2((p1 - cc).y(), (p1 - cc).x()) - std::atan2((p0 - cc).y(), (p0 - cc).x());
            while (phi <= 0) phi += 2 * PI;
            while (phi > 2 * PI) phi -= 2 * PI;
            o.area += 0.5 * rho * rho * (phi - std::sin(phi));
            o.perimeter += rho * phi;
        } else {
            o.perimeter += (p1 - p0).norm();
        }
    }
    return o;
}

/// Section area (mm^2) at z = 0 by the midpoint rule on an N x N grid over [-R, R]^2.
double sectionAreaByGrid(const Shape& shape, double R, int N)
{
    const double h = 2 * R / N;
    long inside = 0;
    for (int a = 0; a < N; ++a)
        for (int b = 0; b < N; ++b)
            inside += shape.contains(Vec3d(-R + (a + 0.5) * h, -R + (b + 0.5) * h, 0.0));
    return double(inside) * h * h;
}

/// Sample points on the body's outer surface, from the test's own description of each
/// shape: sphere; mantle, rims and end faces of cylinders; lobe mantles and rims. Points
/// that are not on the boundary (inside a neighbouring lobe or a hole) are dropped by
/// probing contains() just inside and just outside along the outward normal.
std::vector<Vec3d> surfaceSamples(const Shape& shape, std::mt19937& rng, int count)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vec3d> pts;
    auto keep = [&](const Vec3d& p, const Vec3d& normal) {
        const double eps = 1e-7;
        if (shape.contains(p - eps * normal) && !shape.contains(p + eps * normal)) pts.push_back(p);
    };
    if (auto* s = dynamic_cast<const Sphere*>(&shape)) {
        for (int q = 0; q < count; ++q) {
            const Vec3d n = randomUnit(rng);
            keep(0.5 * s->diameter() * n, n);
        }
    } else if (auto* c = dynamic_cast<const Cylinder*>(&shape)) {
        const double R = 0.5 * c->diameter(), H = c->height();
        for (int q = 0; q < count; ++q) {
            const double phi = 2 * PI * u(rng);
            const Vec3d radial(std::cos(phi), std::sin(phi), 0.0);
            // Mantle (a quarter of the samples exactly on the rims), then end faces.
            const double z = q % 4 == 0 ? (q % 8 == 0 ? 0.5 * H : -0.5 * H) : H * (u(rng) - 0.5);
            keep(Vec3d(R * radial.x(), R * radial.y(), z), radial);
            const double r = R * std::sqrt(u(rng));
            keep(Vec3d(r * radial.x(), r * radial.y(), 0.5 * H), Vec3d::UnitZ());
        }
    } else {
        const auto& lobed = dynamic_cast<const LobedExtrudate&>(shape);
        const int n = lobed.lobes();
        const double dl = lobed.lobeDiameter(), rc = lobed.centreRadius(), L = lobed.length();
        for (int q = 0; q < count; ++q) {
            const int k = q % n;
            const Vec3d centre(rc * std::cos(2 * PI * k / n), rc * std::sin(2 * PI * k / n), 0.0);
            const double phi = 2 * PI * u(rng);
            const Vec3d radial(std::cos(phi), std::sin(phi), 0.0);
            const double z = q % 4 == 0 ? (q % 8 == 0 ? 0.5 * L : -0.5 * L) : L * (u(rng) - 0.5);
            keep(centre + 0.5 * dl * radial + Vec3d(0, 0, z), radial);
        }
    }
    return pts;
}

/// Ratio of two numbers as a relative error.
double relErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

} // namespace

// ---------------------------------------------------------------------------------------
// Figures against independent formulas (tolerance: 1e-12 relative unless stated).

TEST(AnalyticShapes, SphereFigures)
{
    const Sphere s(10.0);
    EXPECT_EQ(s.kind(), "sphere");
    EXPECT_NEAR(s.volume(), 4.0 / 3.0 * PI * 125.0, 1e-9);
    EXPECT_NEAR(s.surfaceArea(), 4.0 * PI * 25.0, 1e-9);
    EXPECT_DOUBLE_EQ(s.boundingRadius(), 5.0);
    EXPECT_DOUBLE_EQ(s.minWidth(), 10.0);
    EXPECT_NEAR(s.dpv(), 10.0, 1e-12);
    EXPECT_NEAR(s.dps(), 10.0, 1e-12);
    EXPECT_TRUE(s.contains(Vec3d(4.99, 0, 0)));
    EXPECT_FALSE(s.contains(Vec3d(3.6, 3.6, 0)));
}

TEST(AnalyticShapes, SolidCylinderFigures)
{
    const Cylinder c(12.7, 12.7);
    EXPECT_EQ(c.kind(), "cylinder");
    EXPECT_NEAR(c.volume(), PI * 6.35 * 6.35 * 12.7, 1e-9);
    EXPECT_NEAR(c.surfaceArea(), 2 * PI * 6.35 * 6.35 + 2 * PI * 6.35 * 12.7, 1e-9);
    EXPECT_NEAR(c.boundingRadius(), 6.35 * std::sqrt(2.0), 1e-12);
    EXPECT_DOUBLE_EQ(c.minWidth(), 12.7);
    // Equilateral solid cylinder: d_ps = d exactly; d_pv = (3/2)^(1/3) d (Table 1: 14.5 mm).
    EXPECT_NEAR(c.dps(), 12.7, 1e-12);
    EXPECT_NEAR(c.dpv(), std::cbrt(1.5) * 12.7, 1e-12);

    // Table 2 of the paper: 5.3 x 3.6 mm -> d_ps 4.6 mm (to the paper's 0.05 mm rounding).
    const Cylinder flat(5.3, 3.6);
    EXPECT_NEAR(flat.dps(), 6 * (PI / 4 * 5.3 * 5.3 * 3.6) / (PI / 2 * 5.3 * 5.3 + PI * 5.3 * 3.6), 1e-12);
    EXPECT_NEAR(flat.dps(), 4.6, 0.05);
    EXPECT_DOUBLE_EQ(flat.minWidth(), 3.6);
    EXPECT_NEAR(flat.boundingRadius(), std::sqrt(2.65 * 2.65 + 1.8 * 1.8), 1e-12);
}

TEST(AnalyticShapes, RingFigures)
{
    const double d = 12.7, h = 12.7, dh = 6.0;
    auto ring = makeRing(d, h, dh);
    EXPECT_EQ(ring->kind(), "ring");
    ASSERT_EQ(ring->holes().size(), 1u);
    EXPECT_NEAR(ring->volume(), PI / 4 * (d * d - dh * dh) * h, 1e-9);
    // Two annular end faces, outer and inner mantles.
    EXPECT_NEAR(ring->surfaceArea(), PI / 2 * (d * d - dh * dh) + PI * (d + dh) * h, 1e-9);
    EXPECT_NEAR(ring->boundingRadius(), std::hypot(d / 2, h / 2), 1e-12);
    EXPECT_DOUBLE_EQ(ring->minWidth(), 12.7);
    EXPECT_FALSE(ring->contains(Vec3d(0, 0, 0)));
    EXPECT_FALSE(ring->contains(Vec3d(2.99, 0, 0)));
    EXPECT_TRUE(ring->contains(Vec3d(3.01, 0, 6.3)));
    EXPECT_NE(ring->describe().find("hole 6 mm"), std::string::npos) << ring->describe();
}

TEST(AnalyticShapes, MultiHoleFigures)
{
    const double d = 12.7, h = 12.7, dh = 2.0, rp = 3.2;
    auto mh = makeMultiHole(d, h, 4, dh, rp);
    EXPECT_EQ(mh->kind(), "multihole");
    ASSERT_EQ(mh->holes().size(), 4u);
    // Equally spaced, the first on +x.
    for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(mh->holes()[k].x, rp * std::cos(k * PI / 2), 1e-12);
        EXPECT_NEAR(mh->holes()[k].y, rp * std::sin(k * PI / 2), 1e-12);
        EXPECT_EQ(mh->holes()[k].diameter, dh);
    }
    EXPECT_NEAR(mh->volume(), PI / 4 * (d * d - 4 * dh * dh) * h, 1e-9);
    EXPECT_NEAR(mh->surfaceArea(), PI / 2 * (d * d - 4 * dh * dh) + PI * (d + 4 * dh) * h, 1e-9);
    EXPECT_FALSE(mh->contains(Vec3d(3.2, 0, 0)));
    EXPECT_FALSE(mh->contains(Vec3d(0, -3.2, 1)));
    EXPECT_TRUE(mh->contains(Vec3d(0, 0, 0)));

    // One off-centre hole is a multi-hole cylinder, not a ring.
    EXPECT_EQ(Cylinder(10, 5, {{1.0, 0.0, 2.0}}).kind(), "multihole");
    EXPECT_EQ(makeMultiHole(10, 5, 1, 2.0, 0.0)->kind(), "ring");
}

TEST(AnalyticShapes, EnvelopeFillsTheHoles)
{
    // The envelope of a ring or multi-hole cylinder is its outer cylinder, pi d^2 h / 4:
    // the HC4 ring (12.7 x 12.7 mm, 6 mm hole) is 1 - 6^2 / 12.7^2 = 0.7768 of it.
    auto ring = makeRing(12.7, 12.7, 6.0);
    const ShapePtr outer = ring->envelope();
    ASSERT_TRUE(outer);
    EXPECT_EQ(outer->kind(), "cylinder");
    EXPECT_NEAR(ring->envelopeVolume(), PI / 4 * 12.7 * 12.7 * 12.7, 1e-9);
    EXPECT_NEAR(ring->volume() / ring->envelopeVolume(), 1 - 36 / (12.7 * 12.7), 1e-12);
    EXPECT_NEAR(ring->volume() / ring->envelopeVolume(), 0.777, 5e-4);
    EXPECT_TRUE(outer->contains(Vec3d(0, 0, 0)));  // the hole is inside the envelope
    EXPECT_FALSE(outer->contains(Vec3d(6.4, 0, 0)));
    auto mh = makeMultiHole(12.7, 12.7, 4, 2.0, 3.2);
    EXPECT_NEAR(mh->envelopeVolume(), PI / 4 * 12.7 * 12.7 * 12.7, 1e-9);
    EXPECT_TRUE(mh->envelope()->contains(Vec3d(3.2, 0, 0)));

    // Solid shapes are their own envelope.
    EXPECT_FALSE(Cylinder(12.7, 12.7).envelope());
    EXPECT_DOUBLE_EQ(Cylinder(12.7, 12.7).envelopeVolume(), Cylinder(12.7, 12.7).volume());
    EXPECT_DOUBLE_EQ(Sphere(3).envelopeVolume(), Sphere(3).volume());
    EXPECT_DOUBLE_EQ(LobedExtrudate(3, 1.6, 6).envelopeVolume(), LobedExtrudate(3, 1.6, 6).volume());
}

TEST(AnalyticShapes, TouchingLobesFigures)
{
    // Trilobe with touching lobes: core = equilateral triangle of side d_l, each lobe
    // adds a 300-degree sector: A = sqrt(3) rho^2 + 5/2 pi rho^2, P = 5 pi rho.
    const double dl = 4.0, L = 10.0, rho = dl / 2;
    const LobedExtrudate tri(3, dl, L);
    EXPECT_EQ(tri.kind(), "trilobe");
    const double aTri = std::sqrt(3.0) * rho * rho + 2.5 * PI * rho * rho;
    EXPECT_NEAR(tri.volume(), aTri * L, 1e-9);
    EXPECT_NEAR(tri.surfaceArea(), 2 * aTri + 5 * PI * rho * L, 1e-9);
    const double rcTri = dl / std::sqrt(3.0);
    EXPECT_NEAR(tri.boundingRadius(), std::hypot(rcTri + rho, L / 2), 1e-12);
    EXPECT_NEAR(tri.minWidth(), dl + 1.5 * rcTri, 1e-12);  // lobe diameter + triangle height
    EXPECT_TRUE(tri.contains(Vec3d(0, 0, 4.9)));
    EXPECT_TRUE(tri.contains(Vec3d(rcTri + rho - 1e-9, 0, 0)));
    EXPECT_FALSE(tri.contains(Vec3d(rcTri + rho + 1e-9, 0, 0)));
    EXPECT_FALSE(tri.contains(Vec3d(0, 0, 5.01)));

    // Quadrilobe: core = square of side d_l, each lobe a 270-degree sector:
    // A = 4 rho^2 + 3 pi rho^2, P = 6 pi rho.
    const double dq = 3.0, Lq = 8.0, rq = dq / 2;
    const LobedExtrudate quad(4, dq, Lq);
    EXPECT_EQ(quad.kind(), "quadrilobe");
    const double aQuad = 4 * rq * rq + 3 * PI * rq * rq;
    EXPECT_NEAR(quad.volume(), aQuad * Lq, 1e-9);
    EXPECT_NEAR(quad.surfaceArea(), 2 * aQuad + 6 * PI * rq * Lq, 1e-9);
    EXPECT_NEAR(quad.boundingRadius(), std::hypot(dq / std::sqrt(2.0) + rq, Lq / 2), 1e-12);
    EXPECT_NEAR(quad.minWidth(), std::min(dq + dq, Lq), 1e-12);  // lobe diameter + square side
    // Short extrudate: the length is the smallest extent.
    EXPECT_DOUBLE_EQ(LobedExtrudate(4, 3.0, 2.0).minWidth(), 2.0);
}

TEST(AnalyticShapes, GeneralLobesFiguresMatchOutline)
{
    // Overlapping, touching and separated lobes, against the explicit outline (relative
    // 1e-12) and a 1500 x 1500 midpoint-rule integration of contains() (relative 1e-3).
    struct Case { int n; double dl, rc; };
    const Case cases[] = {{3, 4.0, 1.8}, {3, 4.0, 1.4}, {3, 4.0, 4.0 / std::sqrt(3.0)}, {3, 2.0, 2.5},
                          {4, 3.0, 1.2}, {4, 3.0, 3.0 / std::sqrt(2.0)}, {4, 3.0, 3.0}};
    for (const Case& c : cases) {
        SCOPED_TRACE("n " + std::to_string(c.n) + " d_l " + std::to_string(c.dl) + " r_c " + std::to_string(c.rc));
        const double L = 7.0;
        const LobedExtrudate shape(c.n, c.dl, L, c.rc);
        const Outline o = lobeOutline(c.n, c.dl, c.rc);
        EXPECT_LT(relErr(shape.volume(), o.area * L), 1e-12);
        EXPECT_LT(relErr(shape.surfaceArea(), 2 * o.area + o.perimeter * L), 1e-12);
        const double R = c.rc + 0.5 * c.dl;
        EXPECT_LT(relErr(shape.volume() / L, sectionAreaByGrid(shape, R * 1.01, 1500)), 1e-3);
    }
}

TEST(AnalyticShapes, DescribeNamesDimensions)
{
    EXPECT_EQ(Sphere(10).describe(), "sphere d 10 mm");
    EXPECT_EQ(Cylinder(12.7, 12.7).describe(), "solid cylinder d 12.7 mm x h 12.7 mm");
    EXPECT_EQ(makeMultiHole(12.7, 12.7, 4, 2, 3.2)->describe(),
              "multi-hole cylinder d 12.7 mm x h 12.7 mm, 4 holes of 2 mm");
    EXPECT_EQ(LobedExtrudate(3, 1.2, 4.0, 0.8).describe(),
              "trilobe lobe d 1.2 mm, centre radius 0.8 mm, length 4 mm");
}

// ---------------------------------------------------------------------------------------
// Per-shape properties.

class AnalyticShapeCase : public ::testing::TestWithParam<std::string> {};

/// The bounding radius is the largest distance of a surface point (20,000 samples; the
/// maximum sits on a rim, which the samples include, so it is found to 1e-4 relative)
/// and no inside point of 200,000 random ones lies beyond it.
TEST_P(AnalyticShapeCase, BoundingRadiusIsMaxSurfaceDistance)
{
    const ShapeCase& sc = shapeCase(GetParam());
    const ShapePtr shape = sc.make();
    std::mt19937 rng(11);
    const std::vector<Vec3d> pts = surfaceSamples(*shape, rng, 20000);
    ASSERT_GT(pts.size(), 5000u);
    double maxDist = 0;
    for (const Vec3d& p : pts) maxDist = std::max(maxDist, p.norm());
    const double R = shape->boundingRadius();
    EXPECT_LE(maxDist, R * (1 + 1e-12));
    EXPECT_GT(maxDist, R * (1 - 1e-4));

    std::uniform_real_distribution<double> u(-1.2 * R, 1.2 * R);
    for (int q = 0; q < 200000; ++q) {
        const Vec3d p(u(rng), u(rng), u(rng));
        if (shape->contains(p)) {
            ASSERT_LE(p.norm(), R) << p.transpose();
        }
    }
}

/// worldHalfExtents() holds the turned body: no surface sample (20,000) and no inside
/// point (of 2,500 random ones per rotation) lies beyond it along a world axis, for 20
/// random rotations and two axis-aligned ones. For the cylinder family it is the exact
/// box (the largest sample, which sits on a rim, reaches it to 1e-3 relative); for
/// extrudates it is the box of the lobes' circumscribed cylinder, so only an upper bound,
/// within the bounding sphere's box.
TEST_P(AnalyticShapeCase, WorldHalfExtentsHoldTheTurnedBody)
{
    const ShapeCase& sc = shapeCase(GetParam());
    const ShapePtr shape = sc.make();
    std::mt19937 rng(23);
    const std::vector<Vec3d> pts = surfaceSamples(*shape, rng, 20000);
    ASSERT_GT(pts.size(), 5000u);
    const bool exact = dynamic_cast<const LobedExtrudate*>(shape.get()) == nullptr;
    const double R = shape->boundingRadius();
    std::uniform_real_distribution<double> u(-R, R);
    std::vector<Quatd> rotations{Quatd::Identity(), Quatd(Eigen::AngleAxisd(0.5 * PI, Vec3d::UnitX()))};
    for (int q = 0; q < 20; ++q) rotations.push_back(randomRotation(rng));
    for (size_t q = 0; q < rotations.size(); ++q) {
        const Eigen::Matrix3d worldFromBody = rotations[q].toRotationMatrix();
        const Vec3d e = shape->worldHalfExtents(worldFromBody);
        Vec3d reached = Vec3d::Zero();
        for (const Vec3d& p : pts) reached = reached.cwiseMax((worldFromBody * p).cwiseAbs());
        for (int w = 0; w < 3; ++w) {
            EXPECT_LE(reached[w], e[w] * (1 + 1e-12) + 1e-12) << "rotation " << q << " axis " << w;
            EXPECT_LE(e[w], R * (1 + 1e-12)) << "rotation " << q << " axis " << w;
            if (exact) {
                EXPECT_GT(reached[w], e[w] * (1 - 1e-3)) << "rotation " << q << " axis " << w;
            }
        }
        for (int n = 0; n < 2500; ++n) {
            const Vec3d p(u(rng), u(rng), u(rng));
            if (!shape->contains(p)) continue;
            const Vec3d w = (worldFromBody * p).cwiseAbs();
            ASSERT_TRUE((w.array() <= e.array() * (1 + 1e-12) + 1e-12).all()) << p.transpose() << " rotation " << q;
        }
    }
}

/// insideRuns() equals contains() at every sample, for random lines, lines parallel to
/// the body axis (exactly and nearly) and lines perpendicular to it. Exact equality.
TEST_P(AnalyticShapeCase, InsideRunsAgreeWithContains)
{
    const ShapeCase& sc = shapeCase(GetParam());
    const ShapePtr shape = sc.make();
    const double R = shape->boundingRadius();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Span> runs;
    long samples = 0, insideSamples = 0;
    for (int line = 0; line < 6000; ++line) {
        Vec3d dir;
        switch (line % 6) {
        case 0: dir = Vec3d(0, 0, line % 12 ? 1 : -1); break;                   // axial
        case 1: {                                                               // nearly axial
            const double tilt = line % 12 == 1 ? 1e-9 : 1e-13;
            dir = Vec3d(tilt * u(rng), tilt * u(rng), 1).normalized();
            break;
        }
        case 2: { const double a = PI * u(rng); dir = Vec3d(std::cos(a), std::sin(a), 0); break; }
        case 3: dir = Vec3d(u(rng) > 0 ? 1 : -1, 0, 0); break;                  // along x
        default: dir = randomUnit(rng); break;
        }
        const double dt = 0.05 + 0.3 * (u(rng) + 1);
        // The line passes within R of the COM. Mostly the window covers the whole body;
        // every seventh line starts and ends inside it (runs cut at 0 and n - 1).
        const bool cut = line % 7 == 3;
        const int n = cut ? int(0.6 * R / dt) + 1 : int(2.4 * R / dt) + 2;
        const Vec3d origin = 0.5 * Vec3d(R * u(rng), R * u(rng), R * u(rng)) - (cut ? 0.2 : 1.2) * R * dir;
        const double t0 = 0.1 * u(rng);
        runs.clear();
        shape->insideRuns(origin, dir, t0, dt, n, runs);
        size_t r = 0;
        for (int k = 0; k < n; ++k) {
            const bool want = shape->contains(origin + (t0 + k * dt) * dir);
            while (r < runs.size() && runs[r].z1 < k) ++r;
            const bool got = r < runs.size() && runs[r].z0 <= k;
            ASSERT_EQ(got, want) << "line " << line << " sample " << k;
            ++samples;
            insideSamples += want;
        }
        // Runs sorted, disjoint, not adjacent, inside [0, n).
        for (size_t q = 0; q < runs.size(); ++q) {
            ASSERT_GE(runs[q].z0, 0);
            ASSERT_LE(runs[q].z0, runs[q].z1);
            ASSERT_LT(runs[q].z1, n);
            if (q > 0) {
                ASSERT_GT(runs[q].z0, runs[q - 1].z1 + 1);
            }
        }
    }
    EXPECT_GT(insideSamples, samples / 20);
    // Degenerate calls append nothing.
    runs.clear();
    shape->insideRuns(Vec3d::Zero(), Vec3d::UnitZ(), -R, 0.1, 0, runs);
    shape->insideRuns(Vec3d(0, 0, 3 * R), Vec3d::UnitX(), -R, 0.1, 100, runs);
    EXPECT_TRUE(runs.empty());
}

/// Voxel volume (voxel count h^3) within 1% of the analytic volume at 40 voxels per
/// diameter, 20 random orientations, COM at a random sub-voxel offset.
TEST_P(AnalyticShapeCase, VoxelVolumeWithinOnePercent)
{
    const ShapeCase& sc = shapeCase(GetParam());
    const ShapePtr shape = sc.make();
    const double h = sc.diameter / 40.0;
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double maxErr = 0;
    for (int q = 0; q < 20; ++q) {
        Pose pose;
        pose.com = Vec3d(50 * h + u(rng) * h, -30 * h + u(rng) * h, 20 * h + u(rng) * h);
        pose.rotation = randomRotation(rng);
        const VoxelSet set = voxelize(*shape, pose, h);
        const double v = double(set.voxelCount()) * h * h * h;
        const double err = (v - shape->volume()) / shape->volume();
        maxErr = std::max(maxErr, std::abs(err));
        EXPECT_LT(std::abs(err), 0.01) << "orientation " << q;
    }
    RecordProperty("max_volume_error_percent", std::to_string(100 * maxErr));
    std::printf("[ volume   ] %-20s h %.4f mm: max |error| %.3f %% over 20 orientations\n",
                sc.name.c_str(), h, 100 * maxErr);
}

INSTANTIATE_TEST_SUITE_P(AnalyticShapes, AnalyticShapeCase, ::testing::ValuesIn(shapeCaseNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// ---------------------------------------------------------------------------------------
// Connectivity of holes after voxelisation.

namespace {

/// Flood-fill (6-connected) the empty voxels of the set's box grown by one voxel, from
/// the box faces. @return whether voxel @a target (absolute index) was reached.
bool emptyReachable(const VoxelSet& set, const Ijk& target)
{
    const int i0 = set.i0() - 1, j0 = set.j0() - 1, k0 = set.kMin() - 1;
    const int ni = set.ni() + 2, nj = set.nj() + 2, nk = set.kMax() - set.kMin() + 3;
    auto index = [&](int a, int b, int c) { return (size_t(a) * nj + b) * nk + c; };
    std::vector<uint8_t> state(size_t(ni) * nj * nk, 0);  // 0 empty, 1 solid, 2 reached
    set.forEachRun([&](int32_t i, int32_t j, int32_t z0, int32_t z1) {
        for (int32_t k = z0; k <= z1; ++k) state[index(i - i0, j - j0, k - k0)] = 1;
    });
    std::vector<size_t> stack;
    auto push = [&](int a, int b, int c) {
        if (a < 0 || b < 0 || c < 0 || a >= ni || b >= nj || c >= nk) return;
        const size_t x = index(a, b, c);
        if (state[x] != 0) return;
        state[x] = 2;
        stack.push_back(x);
    };
    for (int a = 0; a < ni; ++a)
        for (int b = 0; b < nj; ++b)
            for (int c = 0; c < nk; ++c)
                if (a == 0 || b == 0 || c == 0 || a == ni - 1 || b == nj - 1 || c == nk - 1) push(a, b, c);
    while (!stack.empty()) {
        const size_t x = stack.back();
        stack.pop_back();
        const int c = int(x % nk), b = int((x / nk) % nj), a = int(x / (size_t(nk) * nj));
        push(a - 1, b, c); push(a + 1, b, c);
        push(a, b - 1, c); push(a, b + 1, c);
        push(a, b, c - 1); push(a, b, c + 1);
    }
    const int a = target.i - i0, b = target.j - j0, c = target.k - k0;
    if (a < 0 || b < 0 || c < 0 || a >= ni || b >= nj || c >= nk) return true;
    return state[index(a, b, c)] == 2;
}

/// Index of the voxel whose centre is nearest to world point p (mm).
Ijk nearestVoxel(const Vec3d& p, double h)
{
    return {int32_t(std::lround(p.x() / h - 0.5)), int32_t(std::lround(p.y() / h - 0.5)),
            int32_t(std::lround(p.z() / h - 0.5))};
}

} // namespace

TEST(AnalyticShapes, RingHoleStaysOpenAtRandomOrientations)
{
    struct Case { double d, height, hole, h; };
    // 12.7 x 12.7 mm ring with 6 mm hole at 0.3 mm voxels (20 voxels across the hole) and
    // a thin-hole ring, 2 mm hole at 0.2 mm voxels (10 voxels across).
    const Case cases[] = {{12.7, 12.7, 6.0, 0.3}, {12.7, 12.7, 2.0, 0.2}};
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const Case& c : cases) {
        const auto ring = makeRing(c.d, c.height, c.hole);
        for (int q = 0; q < 8; ++q) {
            Pose pose;
            pose.com = Vec3d(u(rng), u(rng), u(rng)) * c.h + Vec3d(10, 20, 30);
            pose.rotation = randomRotation(rng);
            const VoxelSet set = voxelize(*ring, pose, c.h);
            const Ijk centre = nearestVoxel(pose.com, c.h);
            ASSERT_FALSE(set.contains(centre.i, centre.j, centre.k));
            EXPECT_TRUE(emptyReachable(set, centre)) << "hole " << c.hole << " orientation " << q;
        }
    }
}

TEST(AnalyticShapes, SolidCylinderCentreIsEnclosed)
{
    // The counter-check of the hole test: a solid pellet's centre voxel is solid, and a
    // closed cavity is not reached by the flood fill.
    const Cylinder solid(12.7, 12.7);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int q = 0; q < 4; ++q) {
        Pose pose;
        pose.com = Vec3d(u(rng), u(rng), u(rng)) * 0.3;
        pose.rotation = randomRotation(rng);
        const VoxelSet set = voxelize(solid, pose, 0.3);
        const Ijk centre = nearestVoxel(pose.com, 0.3);
        EXPECT_TRUE(set.contains(centre.i, centre.j, centre.k));
        EXPECT_FALSE(emptyReachable(set, centre));
    }
    // A multi-hole pellet at 0.2 mm: each of the four 2 mm holes is open.
    const auto mh = makeMultiHole(12.7, 12.7, 4, 2.0, 3.2);
    for (int q = 0; q < 3; ++q) {
        Pose pose;
        pose.com = Vec3d(u(rng), u(rng), u(rng)) * 0.2;
        pose.rotation = randomRotation(rng);
        const VoxelSet set = voxelize(*mh, pose, 0.2);
        for (const Cylinder::Hole& hole : mh->holes()) {
            const Ijk v = nearestVoxel(pose.worldFromBody(Vec3d(hole.x, hole.y, 0)), 0.2);
            EXPECT_TRUE(emptyReachable(set, v)) << "orientation " << q;
        }
    }
}

// ---------------------------------------------------------------------------------------
// The paper's Table 1.

TEST(AnalyticShapes, CaulkinTable1EquivalentDiameters)
{
    std::ifstream in(VDBPACK_SOURCE_DIR "/data/reference/caulkin2009-table1.csv");
    ASSERT_TRUE(in) << "cannot read the reference table";
    auto split = [](const std::string& line) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) cells.push_back(cell);
        return cells;
    };
    std::string line;
    std::getline(in, line);
    std::map<std::string, size_t> col;
    const std::vector<std::string> header = split(line);
    for (size_t q = 0; q < header.size(); ++q) col[header[q]] = q;
    for (const char* key : {"bed", "shape", "pellet_diameter_mm", "pellet_height_mm", "hole_count",
                            "hole_diameter_mm", "d_pv_mm"})
        ASSERT_TRUE(col.count(key)) << key;
    int rows = 0;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const std::vector<std::string> c = split(line);
        const double d = std::stod(c[col["pellet_diameter_mm"]]), h = std::stod(c[col["pellet_height_mm"]]);
        const int holes = std::stoi(c[col["hole_count"]]);
        const double dh = std::stod(c[col["hole_diameter_mm"]]);
        ShapePtr shape;
        if (holes == 0) shape = std::make_shared<Cylinder>(d, h);
        else if (holes == 1) shape = makeRing(d, h, dh);
        else shape = makeMultiHole(d, h, holes, dh, 3.2);  // HC5: our pitch radius 3.2 mm
        // The table rounds to 0.1 mm: agree to half of that.
        EXPECT_NEAR(shape->dpv(), std::stod(c[col["d_pv_mm"]]), 0.05) << c[col["bed"]];
        ++rows;
    }
    EXPECT_EQ(rows, 5);
}

// ---------------------------------------------------------------------------------------
// Invalid parameters.

namespace {

/// Expect GeometryError whose message contains every one of @a parts.
template <typename F>
void expectGeometryError(F&& f, std::initializer_list<const char*> parts)
{
    try {
        f();
        ADD_FAILURE() << "no GeometryError thrown (expected '" << *parts.begin() << "')";
    } catch (const GeometryError& e) {
        for (const char* p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception: " << e.what();
    }
}

} // namespace

TEST(AnalyticShapes, InvalidParametersThrowGeometryError)
{
    const double nan = std::nan("");
    expectGeometryError([] { (void)Sphere(0); }, {"sphere", "diameter 0 mm"});
    expectGeometryError([] { (void)Sphere(-2); }, {"diameter -2 mm"});
    expectGeometryError([&] { (void)Sphere(nan); }, {"diameter nan"});
    expectGeometryError([] { (void)Cylinder(0, 5); }, {"cylinder", "diameter 0"});
    expectGeometryError([] { (void)Cylinder(5, -1); }, {"height -1"});
    expectGeometryError([] { (void)Cylinder(5, INFINITY); }, {"height inf"});
    // Holes outside the outer circle, touching it, overlapping or touching each other.
    expectGeometryError([] { (void)Cylinder(10, 5, {{4.5, 0, 2}}); }, {"hole 1", "outer radius 5"});
    expectGeometryError([] { (void)Cylinder(10, 5, {{4, 0, 2}}); }, {"hole 1"});
    expectGeometryError([] { (void)Cylinder(10, 5, {{0, 0, 2}, {1.5, 0, 2}}); }, {"hole 2", "hole 1"});
    expectGeometryError([] { (void)Cylinder(10, 5, {{-1, 0, 2}, {1, 0, 2}}); }, {"touches hole 1"});
    expectGeometryError([] { (void)Cylinder(10, 5, {{0, 0, 0}}); }, {"hole 1", "diameter 0"});
    expectGeometryError([&] { (void)Cylinder(10, 5, {{nan, 0, 1}}); }, {"hole 1", "finite"});
    // Rings.
    expectGeometryError([] { makeRing(12.7, 12.7, 14); },
                        {"ring: hole_diameter 14 mm must be smaller than diameter 12.7 mm"});
    expectGeometryError([] { makeRing(12.7, 12.7, 12.7); }, {"hole_diameter 12.7 mm"});
    expectGeometryError([] { makeRing(12.7, 12.7, -1); }, {"ring", "hole_diameter -1"});
    expectGeometryError([] { makeRing(12.7, 0, 2); }, {"ring", "height 0"});
    // Multi-hole cylinders.
    expectGeometryError([] { makeMultiHole(12.7, 12.7, 0, 2, 3.2); }, {"hole_count 0"});
    expectGeometryError([] { makeMultiHole(12.7, 12.7, 4, 2, 5.5); }, {"pitch_radius 5.5", "outer radius 6.35"});
    expectGeometryError([] { makeMultiHole(12.7, 12.7, 6, 2, 1.5); }, {"overlap", "pitch_radius 1.5"});
    expectGeometryError([] { makeMultiHole(12.7, 12.7, 4, 2, -1); }, {"pitch_radius -1"});
    expectGeometryError([] { makeMultiHole(12.7, 12.7, 4, 0, 3); }, {"hole_diameter 0"});
    // Lobed extrudates.
    expectGeometryError([] { (void)LobedExtrudate(2, 1, 4); }, {"lobes 2", "3", "4"});
    expectGeometryError([] { (void)LobedExtrudate(5, 1, 4); }, {"lobes 5"});
    expectGeometryError([] { (void)LobedExtrudate(3, 0, 4); }, {"trilobe", "lobe_diameter 0"});
    expectGeometryError([&] { (void)LobedExtrudate(4, 1, nan); }, {"quadrilobe", "length nan"});
    expectGeometryError([&] { (void)LobedExtrudate(3, 1, 4, nan); }, {"centre_radius nan"});
    expectGeometryError([] { (void)LobedExtrudate(3, 3, 4, 0.9); }, {"centre_radius 0.9", "lobe_diameter 3"});
    expectGeometryError([] { (void)LobedExtrudate(4, 3, 4, 1.0); }, {"centre_radius 1 mm"});
    // Valid limits do not throw.
    EXPECT_NO_THROW(LobedExtrudate(3, 3, 4, 1.0));
    EXPECT_NO_THROW(makeMultiHole(12.7, 12.7, 4, 2, 3.2));
    EXPECT_NO_THROW(LobedExtrudate(4, 1, 4, -1));
}
