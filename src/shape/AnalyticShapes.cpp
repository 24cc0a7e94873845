/// @file shape/AnalyticShapes.cpp
/// @brief Sphere, cylinder family (solid, ring, multi-hole) and lobed extrudates.
///
/// insideRuns() is solved analytically: the sample line is intersected with the
/// quadrics and planes bounding the body, giving closed parameter intervals that
/// runsFromIntervals() converts into sample runs. A body is the closed set
/// {outer solid} minus the open holes, and contains() tests exactly that set, so the two
/// agree at every sample point except for rounding at points on the surface itself.
#include <vdbpack/shape/AnalyticShapes.h>

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace vdbpack {

namespace {

constexpr double PI = M_PI;
constexpr double INF = std::numeric_limits<double>::infinity();
constexpr double SQRT3_2 = 0.86602540378443864676;  // sqrt(3) / 2
constexpr double SQRT1_2 = 0.70710678118654752440;  // sqrt(1 / 2)
/// Below this squared xy length of the direction the line is treated as parallel to
/// the body axis (the xy drift over a 100 mm window is then below 1e-10 mm).
constexpr double PARALLEL_EPS = 1e-24;

/// Unit vectors to the lobe centres and outward unit normals of the core polygon's edges
/// (edge k joins lobe k and lobe k + 1), for 3 and 4 lobes; the first lobe on +x.
struct LobeTable {
    std::array<double, 4> cx, cy;   ///< lobe centre directions
    std::array<double, 4> nx, ny;   ///< edge normals
    double apothem;                 ///< edge distance from the axis / centre radius
};
constexpr LobeTable LOBES3{{1.0, -0.5, -0.5, 0.0}, {0.0, SQRT3_2, -SQRT3_2, 0.0},
                           {0.5, -1.0, 0.5, 0.0}, {SQRT3_2, 0.0, -SQRT3_2, 0.0}, 0.5};
constexpr LobeTable LOBES4{{1.0, 0.0, -1.0, 0.0}, {0.0, 1.0, 0.0, -1.0},
                           {SQRT1_2, -SQRT1_2, -SQRT1_2, SQRT1_2},
                           {SQRT1_2, SQRT1_2, -SQRT1_2, -SQRT1_2}, SQRT1_2};

const LobeTable& lobeTable(int lobes) { return lobes == 3 ? LOBES3 : LOBES4; }

/// Reused interval buffers of the calling thread (no allocation once warmed up).
struct Scratch {
    std::vector<Interval> out;
    std::vector<Interval> holes;
};
Scratch& scratch()
{
    thread_local Scratch s;
    return s;
}

/// Throw unless @a value is a positive finite length.
void requirePositive(const std::string& who, const char* param, double value)
{
    if (!(std::isfinite(value) && value > 0)) {
        throw GeometryError(who + ": " + param + " " + formatNumber(value) +
                            " mm must be a positive finite length");
    }
}

/// Closed parameter interval of the line o + t d where |o.z + t d.z| <= halfHeight.
/// @return false when the line misses the slab
bool slabInterval(double oz, double dz, double halfHeight, double& tLo, double& tHi)
{
    if (dz == 0.0) {
        tLo = -INF;
        tHi = INF;
        return std::abs(oz) <= halfHeight;
    }
    const double a = (-halfHeight - oz) / dz, b = (halfHeight - oz) / dz;
    tLo = std::min(a, b);
    tHi = std::max(a, b);
    return true;
}

/// Closed parameter interval where the xy projection of the line p + t d (p relative to
/// the circle centre) lies in the disc of squared radius r2; a2 = dx^2 + dy^2.
/// @return false when the line misses the disc
bool discInterval(double px, double py, double dx, double dy, double a2, double r2,
                  double tMid, double& tLo, double& tHi)
{
    if (a2 < PARALLEL_EPS) {
        // Parallel to the axis: inside everywhere or nowhere (tested at the window centre).
        const double x = px + tMid * dx, y = py + tMid * dy;
        tLo = -INF;
        tHi = INF;
        return x * x + y * y <= r2;
    }
    // The cross product form of the discriminant avoids b^2 - a c cancellation.
    const double cross = px * dy - py * dx;
    const double disc = a2 * r2 - cross * cross;
    if (disc < 0.0) return false;
    const double b = px * dx + py * dy;
    const double s = std::sqrt(disc);
    tLo = (-b - s) / a2;
    tHi = (-b + s) / a2;
    return true;
}

/// Half-extents along the world axes of a cylinder of radius @a r and half-height
/// @a halfHeight about its centre, its axis the body z of @a worldFromBody: along a world
/// axis with axis component c, |c| halfHeight + r sqrt(1 - c^2).
Vec3d cylinderHalfExtents(const Eigen::Matrix3d& worldFromBody, double r, double halfHeight)
{
    Vec3d e;
    for (int w = 0; w < 3; ++w) {
        const double c = worldFromBody(w, 2);
        e[w] = std::abs(c) * halfHeight + r * std::sqrt(std::max(0.0, 1.0 - c * c));
    }
    return e;
}

/// Insertion sort by interval start (the lists are a handful of entries).
template <typename It>
void sortByStart(It first, It last)
{
    for (It i = first; i != last; ++i) {
        for (It j = i; j != first && (j - 1)->first > j->first; --j) std::swap(*(j - 1), *j);
    }
}

} // namespace

// ---------------------------------------------------------------------------------------
// Sphere

Sphere::Sphere(double diameter) : mD(diameter) { requirePositive("sphere", "diameter", diameter); }

std::string Sphere::describe() const { return "sphere d " + formatNumber(mD) + " mm"; }

double Sphere::volume() const { return PI * mD * mD * mD / 6.0; }

double Sphere::surfaceArea() const { return PI * mD * mD; }

double Sphere::boundingRadius() const { return 0.5 * mD; }

bool Sphere::contains(const Vec3d& p) const { return p.squaredNorm() <= 0.25 * mD * mD; }

void Sphere::insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt, int n,
                        std::vector<Span>& runs) const
{
    if (n <= 0) return;
    const double a2 = dir.squaredNorm();
    const double disc = a2 * 0.25 * mD * mD - origin.cross(dir).squaredNorm();
    if (disc < 0.0 || a2 <= 0.0) return;
    const double b = origin.dot(dir), s = std::sqrt(disc);
    const double lo = std::max((-b - s) / a2, t0 - dt);
    const double hi = std::min((-b + s) / a2, t0 + n * dt);
    if (lo > hi) return;
    std::vector<Interval>& out = scratch().out;
    out.assign(1, {lo, hi});
    runsFromIntervals(out, t0, dt, n, runs);
}

namespace {

/// A sphere's columns, sampled along world z through the world-frame points of the lattice.
class SphereColumns final : public LatticeColumns {
public:
    SphereColumns(const Sphere& s, const PosedLattice& l) : mSphere(s), mLattice(l) {}
    void insideRuns(int32_t a, int32_t b, std::vector<Span>& runs) override
    {
        mSphere.insideRuns(Vec3d(mLattice.x(a), mLattice.y(b), mLattice.z(mLattice.c0)), Vec3d::UnitZ(), 0.0, mLattice.h,
                           mLattice.n, runs);
    }

private:
    const Sphere& mSphere;
    PosedLattice mLattice;
};

} // namespace

std::unique_ptr<LatticeColumns> Sphere::latticeColumns(const PosedLattice& lattice) const
{
    return std::make_unique<SphereColumns>(*this, lattice);
}

// ---------------------------------------------------------------------------------------
// Cylinder family

Cylinder::Cylinder(double diameter, double height, std::vector<Hole> holes)
    : mD(diameter), mH(height), mHoles(std::move(holes))
{
    const std::string who = Cylinder::kind();
    requirePositive(who, "diameter", diameter);
    requirePositive(who, "height", height);
    const double r = 0.5 * diameter;
    for (size_t k = 0; k < mHoles.size(); ++k) {
        const Hole& hk = mHoles[k];
        const std::string tag = who + ": hole " + std::to_string(k + 1);
        if (!(std::isfinite(hk.x) && std::isfinite(hk.y))) {
            throw GeometryError(tag + ": centre (" + formatNumber(hk.x) + ", " + formatNumber(hk.y) +
                                ") mm must be finite");
        }
        requirePositive(tag, "diameter", hk.diameter);
        const double reach = std::hypot(hk.x, hk.y) + 0.5 * hk.diameter;
        if (!(reach < r)) {
            throw GeometryError(tag + " (diameter " + formatNumber(hk.diameter) + " mm, centre " +
                                formatNumber(std::hypot(hk.x, hk.y)) + " mm off the axis) reaches " +
                                formatNumber(reach) + " mm from the axis, beyond the outer radius " +
                                formatNumber(r) + " mm (diameter " + formatNumber(diameter) + " mm)");
        }
        for (size_t m = 0; m < k; ++m) {
            const Hole& hm = mHoles[m];
            const double gap = std::hypot(hk.x - hm.x, hk.y - hm.y) -
                               0.5 * (hk.diameter + hm.diameter);
            if (!(gap > 0)) {
                throw GeometryError(tag + " overlaps or touches hole " + std::to_string(m + 1) +
                                    " (centre distance " +
                                    formatNumber(std::hypot(hk.x - hm.x, hk.y - hm.y)) +
                                    " mm, radii " + formatNumber(0.5 * hk.diameter) + " + " +
                                    formatNumber(0.5 * hm.diameter) + " mm)");
            }
        }
    }
}

std::string Cylinder::kind() const
{
    if (mHoles.empty()) return "cylinder";
    if (mHoles.size() == 1 && mHoles[0].x == 0.0 && mHoles[0].y == 0.0) return "ring";
    return "multihole";
}

std::string Cylinder::describe() const
{
    const std::string dims = "d " + formatNumber(mD) + " mm x h " + formatNumber(mH) + " mm";
    if (mHoles.empty()) return "solid cylinder " + dims;
    const std::string k = kind();
    if (k == "ring") return "ring " + dims + ", hole " + formatNumber(mHoles[0].diameter) + " mm";
    bool same = true;
    for (const Hole& hole : mHoles) same = same && hole.diameter == mHoles[0].diameter;
    std::string s = "multi-hole cylinder " + dims + ", " + std::to_string(mHoles.size()) +
                    (mHoles.size() == 1 ? " hole" : " holes");
    if (same) return s + " of " + formatNumber(mHoles[0].diameter) + " mm";
    s += " (";
    for (size_t k = 0; k < mHoles.size(); ++k) s += (k ? ", " : "") + formatNumber(mHoles[k].diameter);
    return s + " mm)";
}

double Cylinder::volume() const
{
    double area = mD * mD;
    for (const Hole& hole : mHoles) area -= hole.diameter * hole.diameter;
    return 0.25 * PI * area * mH;
}

double Cylinder::surfaceArea() const
{
    // Two end faces, the outer mantle and each hole's inner mantle.
    double ends = mD * mD, mantles = mD;
    for (const Hole& hole : mHoles) {
        ends -= hole.diameter * hole.diameter;
        mantles += hole.diameter;
    }
    return 0.5 * PI * ends + PI * mantles * mH;
}

ShapePtr Cylinder::envelope() const
{
    if (mHoles.empty()) return nullptr;
    return std::make_shared<Cylinder>(mD, mH);
}

double Cylinder::boundingRadius() const { return std::hypot(0.5 * mD, 0.5 * mH); }

Vec3d Cylinder::worldHalfExtents(const Eigen::Matrix3d& worldFromBody) const
{
    return cylinderHalfExtents(worldFromBody, 0.5 * mD, 0.5 * mH);
}

double Cylinder::minWidth() const { return std::min(mD, mH); }

bool Cylinder::contains(const Vec3d& p) const
{
    if (std::abs(p.z()) > 0.5 * mH) return false;
    if (p.x() * p.x() + p.y() * p.y() > 0.25 * mD * mD) return false;
    for (const Hole& hole : mHoles) {
        const double x = p.x() - hole.x, y = p.y() - hole.y;
        if (x * x + y * y < 0.25 * hole.diameter * hole.diameter) return false;
    }
    return true;
}

void Cylinder::insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt, int n,
                          std::vector<Span>& runs) const
{
    if (n <= 0) return;
    // Clip by the end planes, the sample window and the outer mantle.
    double lo, hi, a, b;
    if (!slabInterval(origin.z(), dir.z(), 0.5 * mH, lo, hi)) return;
    lo = std::max(lo, t0 - dt);
    hi = std::min(hi, t0 + n * dt);
    if (lo > hi) return;
    const double dx = dir.x(), dy = dir.y(), a2 = dx * dx + dy * dy;
    const double tMid = 0.5 * (lo + hi);
    if (!discInterval(origin.x(), origin.y(), dx, dy, a2, 0.25 * mD * mD, tMid, a, b)) return;
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    if (lo > hi) return;

    Scratch& buf = scratch();
    buf.out.clear();
    if (mHoles.empty()) {
        buf.out.push_back({lo, hi});
    } else {
        // Open hole intervals that cut [lo, hi]; holes are disjoint, so are these.
        buf.holes.clear();
        for (const Hole& hole : mHoles) {
            if (discInterval(origin.x() - hole.x, origin.y() - hole.y, dx, dy, a2,
                             0.25 * hole.diameter * hole.diameter, tMid, a, b) &&
                a < hi && b > lo) {
                buf.holes.push_back({a, b});
            }
        }
        sortByStart(buf.holes.begin(), buf.holes.end());
        // Subtract them: what remains are closed intervals.
        double cur = lo;
        for (const Interval& h : buf.holes) {
            if (h.first >= cur) buf.out.push_back({cur, h.first});
            cur = std::max(cur, h.second);
        }
        if (cur <= hi) buf.out.push_back({cur, hi});
    }
    runsFromIntervals(buf.out, t0, dt, n, runs);
}

std::shared_ptr<Cylinder> makeRing(double diameter, double height, double holeDiameter)
{
    requirePositive("ring", "diameter", diameter);
    requirePositive("ring", "height", height);
    requirePositive("ring", "hole_diameter", holeDiameter);
    if (!(holeDiameter < diameter)) {
        throw GeometryError("ring: hole_diameter " + formatNumber(holeDiameter) +
                            " mm must be smaller than diameter " + formatNumber(diameter) + " mm");
    }
    return std::make_shared<Cylinder>(diameter, height,
                                      std::vector<Cylinder::Hole>{{0.0, 0.0, holeDiameter}});
}

std::shared_ptr<Cylinder> makeMultiHole(double diameter, double height, int count,
                                        double holeDiameter, double pitchRadius)
{
    requirePositive("multihole", "diameter", diameter);
    requirePositive("multihole", "height", height);
    requirePositive("multihole", "hole_diameter", holeDiameter);
    if (count < 1) {
        throw GeometryError("multihole: hole_count " + std::to_string(count) +
                            " must be at least 1");
    }
    if (!(std::isfinite(pitchRadius) && pitchRadius >= 0)) {
        throw GeometryError("multihole: pitch_radius " + formatNumber(pitchRadius) +
                            " mm must be a finite length >= 0");
    }
    if (!(pitchRadius + 0.5 * holeDiameter < 0.5 * diameter)) {
        throw GeometryError("multihole: holes of hole_diameter " + formatNumber(holeDiameter) +
                            " mm on pitch_radius " + formatNumber(pitchRadius) + " mm reach " +
                            formatNumber(pitchRadius + 0.5 * holeDiameter) +
                            " mm from the axis, beyond the outer radius " + formatNumber(0.5 * diameter) +
                            " mm (diameter " + formatNumber(diameter) + " mm)");
    }
    if (count > 1) {
        const double spacing = 2.0 * pitchRadius * std::sin(PI / count);
        if (!(spacing > holeDiameter)) {
            throw GeometryError("multihole: " + std::to_string(count) + " holes of hole_diameter " +
                                formatNumber(holeDiameter) + " mm on pitch_radius " + formatNumber(pitchRadius) +
                                " mm overlap (centre spacing " + formatNumber(spacing) + " mm)");
        }
    }
    std::vector<Cylinder::Hole> holes(static_cast<size_t>(count));
    for (int k = 0; k < count; ++k) {
        const double phi = 2.0 * PI * k / count;
        holes[size_t(k)] = {pitchRadius * std::cos(phi), pitchRadius * std::sin(phi), holeDiameter};
    }
    // Make the axis-aligned positions exact (cos(pi/2) is not 0 in floating point).
    for (Cylinder::Hole& hole : holes) {
        if (std::abs(hole.x) < 1e-15 * pitchRadius) hole.x = 0.0;
        if (std::abs(hole.y) < 1e-15 * pitchRadius) hole.y = 0.0;
    }
    return std::make_shared<Cylinder>(diameter, height, std::move(holes));
}

// ---------------------------------------------------------------------------------------
// Lobed extrudates
//
// With rho = d_l / 2, s = 2 r_c sin(pi / n) the polygon side and alpha = pi - 2 pi / n its
// interior angle, each lobe adds the sector of angle 2 pi - alpha outside the polygon;
// neighbouring lobes that overlap (rho > s / 2) share a half lens outside the polygon.
// This holds while a lobe reaches no polygon edge other than its own two, i.e. rho <=
// r_c (1 + cos(pi / n)) for n = 3 and rho <= s for n = 4, which the constructor enforces.

LobedExtrudate::LobedExtrudate(int lobes, double lobeDiameter, double length, double centreRadius)
    : mLobes(lobes), mDl(lobeDiameter), mL(length), mRc(centreRadius)
{
    if (lobes != 3 && lobes != 4) {
        throw GeometryError("lobed extrudate: lobes " + std::to_string(lobes) +
                            " must be 3 (trilobe) or 4 (quadrilobe)");
    }
    const std::string who = kind();
    requirePositive(who, "lobe_diameter", lobeDiameter);
    requirePositive(who, "length", length);
    if (std::isnan(centreRadius) || std::isinf(centreRadius)) {
        throw GeometryError(who + ": centre_radius " + formatNumber(centreRadius) +
                            " mm must be finite (<= 0 selects touching lobes)");
    }
    if (centreRadius <= 0) mRc = lobeDiameter / (2.0 * std::sin(PI / lobes));
    // Lowest centre radius for which a lobe stays within its own two polygon edges.
    const double minRc = lobes == 3 ? lobeDiameter / 3.0 : lobeDiameter / (2.0 * std::sqrt(2.0));
    if (mRc < minRc) {
        throw GeometryError(who + ": centre_radius " + formatNumber(mRc) + " mm is too small for lobe_diameter " +
                            formatNumber(lobeDiameter) + " mm (at least " + formatNumber(minRc) +
                            " mm: the lobes would reach across the core)");
    }
}

std::string LobedExtrudate::kind() const { return mLobes == 3 ? "trilobe" : "quadrilobe"; }

std::string LobedExtrudate::describe() const
{
    return kind() + " lobe d " + formatNumber(mDl) + " mm, centre radius " + formatNumber(mRc) + " mm, length " +
           formatNumber(mL) + " mm";
}

namespace {

/// Cross-section area (mm^2) and perimeter (mm) of a lobed extrudate.
void lobeSection(int n, double dl, double rc, double& area, double& perimeter)
{
    const double rho = 0.5 * dl, s = 2.0 * rc * std::sin(PI / n);
    const double outsideAngle = PI + 2.0 * PI / n;     // 2 pi - interior angle
    const double polygon = 0.5 * n * rc * rc * std::sin(2.0 * PI / n);
    area = polygon + 0.5 * n * outsideAngle * rho * rho;
    perimeter = n * rho * outsideAngle;
    // The perimeter has a square-root singularity at touching lobes (the default), so
    // neighbours within rounding of touching are taken as touching.
    if (2.0 * rho > s * (1.0 + 1e-14)) {
        // Overlapping neighbours: remove the shared half lens and its arcs.
        const double beta = std::acos(s / (2.0 * rho));
        const double halfLens = rho * rho * beta - 0.25 * s * std::sqrt(4.0 * rho * rho - s * s);
        area -= n * halfLens;
        perimeter -= 2.0 * n * rho * beta;
    } else {
        // Separated lobes: the uncovered part of each polygon edge.
        perimeter += n * std::max(s - 2.0 * rho, 0.0);
    }
}

} // namespace

double LobedExtrudate::volume() const
{
    double area, perimeter;
    lobeSection(mLobes, mDl, mRc, area, perimeter);
    return area * mL;
}

double LobedExtrudate::surfaceArea() const
{
    double area, perimeter;
    lobeSection(mLobes, mDl, mRc, area, perimeter);
    return 2.0 * area + perimeter * mL;
}

double LobedExtrudate::boundingRadius() const { return std::hypot(mRc + 0.5 * mDl, 0.5 * mL); }

Vec3d LobedExtrudate::worldHalfExtents(const Eigen::Matrix3d& worldFromBody) const
{
    // Every lobe lies within the circle of radius r_c + d_l / 2 about the axis, and the
    // core polygon (its corners the lobe centres) within the circle of radius r_c.
    return cylinderHalfExtents(worldFromBody, mRc + 0.5 * mDl, 0.5 * mL);
}

double LobedExtrudate::minWidth() const
{
    // Smallest caliper width of the section: lobe diameter plus the polygon's width.
    const double polygonWidth = mLobes == 3 ? 1.5 * mRc : std::sqrt(2.0) * mRc;
    return std::min(mDl + polygonWidth, mL);
}

bool LobedExtrudate::contains(const Vec3d& p) const
{
    if (std::abs(p.z()) > 0.5 * mL) return false;
    const LobeTable& tab = lobeTable(mLobes);
    const double r2 = 0.25 * mDl * mDl;
    bool inPolygon = true;
    for (int k = 0; k < mLobes; ++k) {
        const double x = p.x() - mRc * tab.cx[k], y = p.y() - mRc * tab.cy[k];
        if (x * x + y * y <= r2) return true;
        inPolygon = inPolygon && tab.nx[k] * p.x() + tab.ny[k] * p.y() <= mRc * tab.apothem;
    }
    return inPolygon;
}

void LobedExtrudate::insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt,
                                int n, std::vector<Span>& runs) const
{
    if (n <= 0) return;
    // Clip by the end planes and the sample window.
    double zLo, zHi;
    if (!slabInterval(origin.z(), dir.z(), 0.5 * mL, zLo, zHi)) return;
    zLo = std::max(zLo, t0 - dt);
    zHi = std::min(zHi, t0 + n * dt);
    if (zLo > zHi) return;

    const LobeTable& tab = lobeTable(mLobes);
    const double dx = dir.x(), dy = dir.y(), a2 = dx * dx + dy * dy;
    const double ox = origin.x(), oy = origin.y(), tMid = 0.5 * (zLo + zHi);
    const double r2 = 0.25 * mDl * mDl, apothem = mRc * tab.apothem;

    // Section intervals: one per lobe circle, one for the convex core polygon.
    std::array<Interval, 5> iv;
    int m = 0;
    double pLo = zLo, pHi = zHi;
    for (int k = 0; k < mLobes; ++k) {
        double a, b;
        if (discInterval(ox - mRc * tab.cx[k], oy - mRc * tab.cy[k], dx, dy, a2, r2, tMid, a, b)) {
            a = std::max(a, zLo);
            b = std::min(b, zHi);
            if (a <= b) iv[size_t(m++)] = {a, b};
        }
        // Half-plane of edge k: nx x + ny y <= apothem.
        const double nd = tab.nx[k] * dx + tab.ny[k] * dy;
        const double slack = apothem - (tab.nx[k] * ox + tab.ny[k] * oy);
        if (nd > 0.0) {
            pHi = std::min(pHi, slack / nd);
        } else if (nd < 0.0) {
            pLo = std::max(pLo, slack / nd);
        } else if (slack < 0.0) {
            pHi = -INF;
        }
    }
    if (pLo <= pHi) iv[size_t(m++)] = {pLo, pHi};
    if (m == 0) return;

    // Union of the intervals.
    sortByStart(iv.begin(), iv.begin() + m);
    std::vector<Interval>& out = scratch().out;
    out.clear();
    out.push_back(iv[0]);
    for (int k = 1; k < m; ++k) {
        if (iv[size_t(k)].first <= out.back().second) {
            out.back().second = std::max(out.back().second, iv[size_t(k)].second);
        } else {
            out.push_back(iv[size_t(k)]);
        }
    }
    runsFromIntervals(out, t0, dt, n, runs);
}

} // namespace vdbpack
