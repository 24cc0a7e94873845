/// @file tests/packing/PhysicsTest.cpp
/// @brief CGP physics on single pellets: rolling down a slope, tipping over, landing on
/// the base.
#include "packing/PackTestUtil.h"

#include <cmath>

using namespace vdbpack;
using vdbpack::test::smallBed;

namespace {

/// A box whose floor is an inclined plane z = -tan(angle) x, walls around it.
class SlopeBox final : public Container {
public:
    SlopeBox(double sx, double sy, double height, double angleDeg)
        : mSx(sx), mSy(sy), mH(height), mTan(std::tan(angleDeg * M_PI / 180.0))
    {
    }
    std::string kind() const override { return "slope"; }
    std::string describe() const override { return "test slope box"; }
    double floorAt(double x) const { return -mTan * x; }
    bool isObstacle(const Vec3d& p) const override
    {
        const bool inXY = std::abs(p.x()) <= 0.5 * mSx && std::abs(p.y()) <= 0.5 * mSy;
        const bool inWallBox = std::abs(p.x()) <= 0.5 * mSx + 1 && std::abs(p.y()) <= 0.5 * mSy + 1;
        if (!inWallBox || p.z() > mH) return false;
        return !inXY || p.z() < floorAt(p.x());
    }
    bool isInterior(const Vec3d& p) const override
    {
        return std::abs(p.x()) <= 0.5 * mSx && std::abs(p.y()) <= 0.5 * mSy && p.z() >= floorAt(p.x()) && p.z() <= mH;
    }
    Bounds bounds() const override
    {
        Bounds b;
        b.min = Vec3d(-0.5 * mSx - 1, -0.5 * mSy - 1, floorAt(0.5 * mSx) - 1);
        b.max = Vec3d(0.5 * mSx + 1, 0.5 * mSy + 1, mH);
        return b;
    }
    double height() const override { return mH; }
    double freeArea(double) const override { return mSx * mSy; }
    double wettedPerimeter(double) const override { return 2 * (mSx + mSy); }
    double innerRadius() const override { return 0.5 * std::min(mSx, mSy); }

private:
    double mSx, mSy, mH, mTan;
};

/// A square box with a flat floor at z = 0 and a round pillar of radius @a r and height
/// @a hp standing on it, its axis through (cx, cy).
class PillarBox final : public Container {
public:
    PillarBox(double side, double height, double r, double hp, double cx, double cy)
        : mS(side), mH(height), mR(r), mHp(hp), mCx(cx), mCy(cy)
    {
    }
    std::string kind() const override { return "pillar"; }
    std::string describe() const override { return "test pillar box"; }
    bool isObstacle(const Vec3d& p) const override
    {
        const double half = 0.5 * mS;
        const bool inWallBox = std::abs(p.x()) <= half + 1 && std::abs(p.y()) <= half + 1 && p.z() >= -1;
        if (!inWallBox || p.z() > mH) return false;
        return !isInterior(p);
    }
    bool isInterior(const Vec3d& p) const override
    {
        const bool inPillar = std::hypot(p.x() - mCx, p.y() - mCy) <= mR && p.z() <= mHp;
        return std::abs(p.x()) <= 0.5 * mS && std::abs(p.y()) <= 0.5 * mS && p.z() >= 0 && p.z() <= mH && !inPillar;
    }
    Bounds bounds() const override
    {
        Bounds b;
        b.min = Vec3d(-0.5 * mS - 1, -0.5 * mS - 1, -1);
        b.max = Vec3d(0.5 * mS + 1, 0.5 * mS + 1, mH);
        return b;
    }
    double height() const override { return mH; }
    double freeArea(double z) const override { return mS * mS - (z <= mHp ? M_PI * mR * mR : 0.0); }
    double wettedPerimeter(double z) const override { return 4 * mS + (z <= mHp ? 2 * M_PI * mR : 0.0); }
    double innerRadius() const override { return 0.5 * mS; }

private:
    double mS, mH, mR, mHp, mCx, mCy;
};

Bed singlePelletBed(ShapePtr shape, std::shared_ptr<const Container> container, double voxel)
{
    Bed bed = smallBed(std::move(shape), 1, voxel, 20.0, 40.0, PackMode::Cgp);
    bed.container = std::move(container);
    bed.packing.settleSteps = 60;
    return bed;
}

/// Angle (degrees) between the pellet's body z axis and the world z axis.
double tiltDegrees(const Quatd& q)
{
    const Vec3d axis = q * Vec3d::UnitZ();
    return std::acos(std::min(1.0, std::abs(axis.z()))) * 180.0 / M_PI;
}

} // namespace

TEST(CgpPhysicsTest, SphereRollsDownThirtyDegreeSlope)
{
    // Slope falling towards +x; the sphere starts just above the floor at the high end.
    auto slope = std::make_shared<SlopeBox>(60.0, 10.0, 50.0, 30.0);
    const double d = 6.0, h = 0.3;
    Bed bed = singlePelletBed(std::make_shared<Sphere>(d), slope, h);
    bed.packing.reboundProbability = 0.4;
    PackOptions opt;
    StartPellet sp;
    const double x0 = -20.0;
    sp.pose.com = Vec3d(x0, 0.0, slope->floorAt(x0) + 0.5 * d / std::cos(M_PI / 6) + 2 * h);
    opt.startPellets.push_back(sp);
    const PackResult res = packBed(bed, opt);
    ASSERT_EQ(res.pellets.size(), 1u);
    const Vec3d end = res.pellets[0].pose.com;
    // It ends at the foot of the slope (x = +30 mm wall), far from where it landed.
    EXPECT_GT(end.x(), 30.0 - d) << "the sphere did not roll down: x " << x0 << " -> " << end.x();
    EXPECT_LT(end.z(), sp.pose.com.z() - 20.0);
}

TEST(CgpPhysicsTest, TiltedCylinderOnItsRimTipsOverAndEndsFlat)
{
    // A 6 x 6 mm cylinder, axis tilted 35 degrees, its lowest rim point one voxel above the floor.
    const double d = 6.0, len = 6.0, h = 0.3;
    for (double tilt : {25.0, 35.0, 55.0}) {
        Bed bed = singlePelletBed(std::make_shared<Cylinder>(d, len), std::make_shared<Column>(30.0, 30.0, 0.6, 0.6), h);
        bed.packing.cgp.tapProbability = 0.0; // taps rock a resting pellet; this is about gravity alone
        const double t = tilt * M_PI / 180.0;
        StartPellet sp;
        sp.pose.rotation = Quatd(Eigen::AngleAxisd(t, Vec3d::UnitX()));
        sp.pose.com = Vec3d(0.0, 0.0, 0.5 * len * std::cos(t) + 0.5 * d * std::sin(t) + 2 * h);
        ASSERT_NEAR(tiltDegrees(sp.pose.rotation), tilt, 1e-9);
        PackOptions opt;
        opt.startPellets.push_back(sp);
        const PackResult res = packBed(bed, opt);
        ASSERT_EQ(res.stopped, StopReason::Complete);
        const double end = tiltDegrees(res.pellets[0].pose.rotation);
        EXPECT_TRUE(end < 10.0 || end > 80.0) << "started at " << tilt << " deg, ended at " << end << " deg";
        EXPECT_GT(std::abs(end - tilt), 15.0) << "the cylinder did not tip (start " << tilt << ")";
    }
}

TEST(CgpPhysicsTest, PelletDroppedIntoEmptyColumnEndsOnTheBase)
{
    for (PackMode mode : {PackMode::Cgp, PackMode::Walk}) {
        Bed bed = smallBed(makeRing(6.0, 6.0, 2.4), 1, 0.4, 30.0, 60.0, mode);
        bed.packing.dropHeight = 3.0;
        const PackResult res = packBed(bed);
        ASSERT_EQ(res.fed, 1);
        // Its lowest voxel lies on the base (voxel layer k = 0 is the first above z = 0);
        // a resting pellet may be caught in the middle of a one-voxel hop.
        EXPECT_LE(res.solids[0].kMin(), 1) << toString(mode);
        EXPECT_GE(res.solids[0].kMin(), 0) << toString(mode);
    }
}

namespace {

/// A sphere balanced exactly on the top of a thin pillar (centres on the same voxel
/// column, so the digitised contact is symmetric), packed with the given cgp choices.
Vec3d sphereOnPillarEnd(double slide, double tap, CgpTipping tipping, double* startZ)
{
    const double d = 6.0, h = 0.3, hp = 6.0;
    const double c = voxelCentre(0, h);
    Bed bed = singlePelletBed(std::make_shared<Sphere>(d), std::make_shared<PillarBox>(24.0, 30.0, 1.0, hp, c, c), h);
    bed.packing.reboundProbability = 0.0; // no hops: only the choices under test move it
    bed.packing.cgp.slideProbability = slide;
    bed.packing.cgp.tapProbability = tap;
    bed.packing.cgp.tipping = tipping;
    bed.packing.settleSteps = 200;
    StartPellet sp;
    sp.pose.com = Vec3d(c, c, voxelCentre(int32_t(std::ceil((hp + 0.5 * d) / h)) + 1, h));
    PackOptions opt;
    opt.startPellets.push_back(sp);
    const PackResult res = packBed(bed, opt);
    EXPECT_EQ(res.stopped, StopReason::Complete);
    *startZ = sp.pose.com.z();
    return res.pellets.at(0).pose.com;
}

} // namespace

TEST(CgpPhysicsTest, BalancedSphereStaysInThePaperReadLiterally)
{
    // Every contact force points straight up and the torques cancel: the paper's CGP, read
    // literally, has no sideways part to act on.
    double z0 = 0;
    const Vec3d end = sphereOnPillarEnd(0.0, 0.0, CgpTipping::Torque, &z0);
    const double c = voxelCentre(0, 0.3);
    EXPECT_NEAR(end.x(), c, 1e-9);
    EXPECT_NEAR(end.y(), c, 1e-9);
    EXPECT_GT(end.z(), 6.0) << "the sphere left the pillar top";
}

TEST(CgpPhysicsTest, SlideTrialTakesABalancedSphereDown)
{
    // Gravity's sideways part, found by the slide trial: the sphere rolls off and lands on
    // the floor (its centre one radius above z = 0, within two voxels).
    double z0 = 0;
    const Vec3d end = sphereOnPillarEnd(1.0, 0.0, CgpTipping::Torque, &z0);
    EXPECT_LT(end.z(), 3.0 + 2 * 0.3) << "still on the pillar (start z " << z0 << ")";
    EXPECT_GT(std::hypot(end.x(), end.y()), 1.0 + 3.0 - 0.6) << "it must have left the pillar sideways";
}

TEST(CgpPhysicsTest, TapsTakeABalancedSphereDown)
{
    double z0 = 0;
    const Vec3d end = sphereOnPillarEnd(0.0, 0.5, CgpTipping::Torque, &z0);
    EXPECT_LT(end.z(), 3.0 + 2 * 0.3) << "still on the pillar (start z " << z0 << ")";
}

TEST(CgpPhysicsTest, SupportTippingTakesABalancedSphereDown)
{
    // Its support is a patch a few voxels wide under the COM: within tip_margin of the
    // patch's edge, an unstable balance, so it tips off without slides or taps.
    double z0 = 0;
    const Vec3d end = sphereOnPillarEnd(0.0, 0.0, CgpTipping::Support, &z0);
    EXPECT_LT(end.z(), 3.0 + 2 * 0.3) << "still on the pillar (start z " << z0 << ")";
}

namespace {

/// Records the farthest horizontal distance the first pellet gets from a point.
class TravelObserver final : public PackObserver {
public:
    TravelObserver(double x, double y) : mX(x), mY(y) {}
    bool wantsPoses() const override { return true; }
    void afterStep(int64_t, const std::vector<PelletRecord>& p, const std::vector<PelletStatus>&) override
    {
        mFarthest = std::max(mFarthest, std::hypot(p.at(0).pose.com.x() - mX, p.at(0).pose.com.y() - mY));
    }
    double farthest() const { return mFarthest; }

private:
    double mX, mY, mFarthest = 0;
};

/// The farthest horizontal distance a cylinder lying flat on the floor (axis vertical)
/// gets from where it landed in cgp, with or without taps (p_r 0.5, no slides).
double restingCylinderTravel(double tapProbability)
{
    const double d = 6.0, len = 4.0, h = 0.3;
    const double c = voxelCentre(0, h);
    Bed bed = singlePelletBed(std::make_shared<Cylinder>(d, len), std::make_shared<Column>(30.0, 30.0, 0.6, 0.6), h);
    bed.packing.reboundProbability = 0.5;
    bed.packing.cgp.tapProbability = tapProbability;
    bed.packing.cgp.slideProbability = 0.0;
    bed.packing.settleSteps = 300;
    StartPellet sp;
    sp.pose.com = Vec3d(c, c, voxelCentre(int32_t(std::ceil(0.5 * len / h)) + 1, h));
    PackOptions opt;
    opt.startPellets.push_back(sp);
    TravelObserver travel(c, c);
    opt.observer = &travel;
    const PackResult res = packBed(bed, opt);
    EXPECT_EQ(res.stopped, StopReason::Complete);
    return travel.farthest();
}

} // namespace

TEST(CgpPhysicsTest, TapsLetARestingPelletComeDownElsewhere)
{
    // On its flat face the pellet is well supported and every contact force points
    // straight up: a hop goes up and back into the same seat. Taps lift, shift and drop
    // it, so it wanders (300 steps; taps of 1 mm, 3.3 voxels).
    EXPECT_EQ(restingCylinderTravel(0.0), 0.0);
    EXPECT_GT(restingCylinderTravel(0.5), 5 * 0.3);
}

namespace {

/// Final tilt (degrees) of an upright 6 x 6 mm cylinder standing on a round pillar of
/// radius 1.5 mm whose axis is @a offset mm from the pellet's (no taps, no slides, p_r 0).
double pelletOnPillarTilt(double offset)
{
    const double h = 0.3, hp = 5.0;
    const double c = voxelCentre(0, h);
    Bed bed = singlePelletBed(std::make_shared<Cylinder>(6.0, 6.0), std::make_shared<PillarBox>(30.0, 30.0, 1.5, hp, c + offset, c), h);
    bed.packing.reboundProbability = 0.0;
    bed.packing.cgp.tapProbability = 0.0;
    bed.packing.cgp.slideProbability = 0.0;
    bed.packing.settleSteps = 200;
    StartPellet sp;
    sp.pose.com = Vec3d(c, c, voxelCentre(int32_t(std::ceil((hp + 3.0) / h)) + 1, h));
    PackOptions opt;
    opt.startPellets.push_back(sp);
    const PackResult res = packBed(bed, opt);
    EXPECT_EQ(res.stopped, StopReason::Complete);
    return tiltDegrees(res.pellets.at(0).pose.rotation);
}

} // namespace

TEST(CgpPhysicsTest, PelletTipsOffASupportThatDoesNotHoldItsCentreOfMass)
{
    // Centred on the pillar (support radius 1.5 mm, margin 0.25 mm) it stands; with the
    // pillar's edge 0.5 mm short of its axis it tips over and ends lying on its side.
    EXPECT_LT(pelletOnPillarTilt(0.0), 1.0);
    EXPECT_GT(pelletOnPillarTilt(2.0), 45.0);
}

namespace {

/// Two or more spheres of 6 mm at the given centres in a column of 30 mm, packed with cgp
/// without taps or slides (gravity, tipping and the descent alone), 0.3 mm voxels.
PackResult spheresAt(const std::vector<Vec3d>& centres, double reboundProbability = 0.0, double column = 30.0)
{
    Bed bed = singlePelletBed(std::make_shared<Sphere>(6.0), std::make_shared<Column>(column, 40.0, 0.6, 0.6), 0.3);
    bed.population.kinds[0].count = long(centres.size());
    bed.population.totalCount = long(centres.size());
    bed.packing.reboundProbability = reboundProbability;
    bed.packing.cgp.tapProbability = 0.0;
    bed.packing.cgp.slideProbability = 0.0;
    bed.packing.settleSteps = 150;
    PackOptions opt;
    for (const Vec3d& c : centres) {
        StartPellet sp;
        sp.pose.com = c;
        opt.startPellets.push_back(sp);
    }
    PackResult res = packBed(bed, opt);
    EXPECT_EQ(res.stopped, StopReason::Complete);
    EXPECT_EQ(res.startLifted, 0);
    return res;
}

} // namespace

TEST(CgpPhysicsTest, SphereOnTopOfASphereRollsOffOntoTheFloor)
{
    // The upper sphere's centre 1.2 mm off the lower one's axis (11.5 degrees): a rigid
    // sphere rolls off. The lattice must not hold it on the flat top terrace of the
    // digitised sphere below, nor end the turn with a roll rounded to no move.
    const PackResult res = spheresAt({Vec3d(0.15, 0.15, 3.15), Vec3d(1.35, 0.15, 3.15 + 5.9 + 0.3)});
    const Vec3d top = res.pellets.at(1).pose.com;
    EXPECT_LT(top.z(), 3.0 + 0.6) << "still on the lower sphere at (" << top.transpose() << ")";
}

TEST(CgpPhysicsTest, SphereHangingOnASphereAtTheWallRollsDownAlongTheWall)
{
    // The lower sphere touches the wall; the upper one touches the wall and rests on the
    // lower one's side (its centre 3 mm from the lower one's, across). Rolling straight
    // away from its support would push it into the wall: it must go down along the wall.
    const double rho = 15.0 - 3.0 - 0.3, half = std::asin(3.0 / (2 * rho));
    const Vec3d a(rho, 0.0, 3.2), b(rho * std::cos(2 * half), rho * std::sin(2 * half), 3.2 + std::sqrt(36.0 - 9.0) + 0.3);
    const PackResult res = spheresAt({a, b});
    const Vec3d top = res.pellets.at(1).pose.com;
    EXPECT_LT(top.z(), 3.0 + 0.6) << "hangs at (" << top.transpose() << ")";
}

TEST(CgpPhysicsTest, SphereInAPocketOfThreeStays)
{
    // Three spheres on the floor of a column just wide enough for them (each touches the
    // wall and the other two), a fourth in their pocket: cradled, it stays. (On a flat
    // floor a digitised sphere stands on one voxel and rolls off to a random side, so the
    // three are kept in place by the wall.)
    std::vector<Vec3d> c;
    const double rc = 6.0 / std::sqrt(3.0) + 0.05;
    for (int k = 0; k < 3; ++k) {
        const double t = 2 * M_PI * k / 3;
        c.push_back(Vec3d(rc * std::cos(t), rc * std::sin(t), 3.15));
    }
    const double zTop = 3.15 + std::sqrt(36.0 - rc * rc) + 0.3;
    c.push_back(Vec3d(0.0, 0.0, zTop));
    const PackResult res = spheresAt(c, 0.4, 2 * (rc + 3.0) + 0.3);
    const Vec3d top = res.pellets.at(3).pose.com;
    EXPECT_LT(std::hypot(top.x(), top.y()), 0.5) << "left the pocket: (" << top.transpose() << ")";
    EXPECT_GT(top.z(), zTop - 1.0);
}

TEST(CgpPhysicsTest, TurningASphereAboutItsCentreIsNoMove)
{
    // Every tap turns the pellet in the air, and without support tipping or pivots every
    // turn is about the centre: a sphere's leave it on the same voxels, so none counts as
    // done (and none ends a turn that could have moved it). A cylinder's do.
    for (const ShapePtr& shape : std::vector<ShapePtr>{std::make_shared<Sphere>(6.0), std::make_shared<Cylinder>(6.0, 6.0)}) {
        Bed bed = singlePelletBed(shape, std::make_shared<Column>(30.0, 30.0, 0.6, 0.6), 0.3);
        bed.packing.cgp.tapProbability = 1.0;
        bed.packing.cgp.tipping = CgpTipping::Torque;
        bed.packing.cgp.pivots = false;
        const PackResult res = packBed(bed);
        ASSERT_EQ(res.stopped, StopReason::Complete);
        EXPECT_GT(res.rotationsTried, 0) << shape->kind();
        if (shape->kind() == "sphere") EXPECT_EQ(res.rotationsDone, 0);
        else EXPECT_GT(res.rotationsDone, 0) << shape->kind();
    }
}
