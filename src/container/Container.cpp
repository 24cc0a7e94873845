/// @file container/Container.cpp
/// @brief The Container defaults and the two analytic containers: Column (a cylinder
/// with wall, base and optional full-height internal tubes) and BoxContainer.
///
/// Both containers are prisms: their free cross-section does not change with z, so
/// freeArea(z) and wettedPerimeter(z) return the same value for every z.
/// Column::obstacleRuns solves the vertical line analytically; it agrees sample by
/// sample with isObstacle() because both use the same predicates (see detail below)
/// and the sample heights are computed exactly as the default does, z0 + double(k) * dz.
#include <vdbpack/container/Container.h>
#include <vdbpack/Error.h>
#include <vdbpack/Format.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace vdbpack {

namespace detail {
namespace {

constexpr double PI = 3.14159265358979323846;

/// Height (mm) of sample k of a vertical line; the one expression every path uses.
inline double sampleZ(double z0, double dz, int k) { return z0 + double(k) * dz; }

/// @throws GeometryError unless @a value is a finite length > 0 (mm)
void requirePositive(const char* owner, const char* name, double value)
{
    if (!std::isfinite(value) || !(value > 0.0)) {
        throw GeometryError(std::string(owner) + ": " + name +
                            " must be a positive finite length in mm, got " + formatNumber(value));
    }
}

/// Distance (mm) of (x, y) from the column axis.
inline double axisDistance(double x, double y) { return std::hypot(x, y); }

/// @return true when (x, y) lies in the disc of some tube (boundary included)
bool inAnyTube(const std::vector<Tube>& tubes, double x, double y)
{
    for (const Tube& t : tubes) {
        const double dx = x - t.x, dy = y - t.y, r = 0.5 * t.diameter;
        if (dx * dx + dy * dy <= r * r) return true;
    }
    return false;
}

/// Append the inclusive run of sample indices k in [0, n) whose height z_k lies in
/// [lo, hi] (or [lo, hi) when @a hiInclusive is false). z_k is non-decreasing in k for
/// dz > 0, so the set is one run. The first and last index are estimated by division
/// and then corrected against the exact sample heights.
void appendRange(double z0, double dz, int n, double lo, double hi, bool hiInclusive,
                 std::vector<Span>& runs)
{
    const auto belowHi = [&](int k) {
        const double z = sampleZ(z0, dz, k);
        return hiInclusive ? z <= hi : z < hi;
    };
    const auto atLeastLo = [&](int k) { return sampleZ(z0, dz, k) >= lo; };
    const auto clampIndex = [n](double k) {
        return int(std::clamp(k, -1.0, double(n)));
    };

    // First sample at or above lo
    int first = clampIndex(std::ceil((lo - z0) / dz));
    first = std::max(first, 0);
    while (first > 0 && atLeastLo(first - 1)) --first;
    while (first < n && !atLeastLo(first)) ++first;

    // Last sample at or below (below) hi
    int last = clampIndex(std::floor((hi - z0) / dz));
    last = std::min(last, n - 1);
    while (last + 1 < n && belowHi(last + 1)) ++last;
    while (last >= 0 && !belowHi(last)) --last;

    if (first <= last) runs.push_back(Span{first, last});
}

} // namespace
} // namespace detail

// ---------------------------------------------------------------------------
// Container defaults

void Container::obstacleRuns(double x, double y, double z0, double dz, int n,
                             std::vector<Span>& runs) const
{
    int start = -1;
    for (int k = 0; k < n; ++k) {
        const bool hit = isObstacle(Vec3d(x, y, detail::sampleZ(z0, dz, k)));
        if (hit && start < 0) start = k;
        if (!hit && start >= 0) {
            runs.push_back(Span{start, k - 1});
            start = -1;
        }
    }
    if (start >= 0) runs.push_back(Span{start, n - 1});
}

const std::vector<Tube>& Container::tubes() const
{
    static const std::vector<Tube> none;
    return none;
}

// ---------------------------------------------------------------------------
// Column

Column::Column(double innerDiameter, double height, double wallThickness,
               double baseThickness, std::vector<Tube> tubes)
    : mD(innerDiameter), mHeight(height), mWall(wallThickness), mBase(baseThickness),
      mTubes(std::move(tubes))
{
    detail::requirePositive("column", "inner diameter", mD);
    detail::requirePositive("column", "height", mHeight);
    detail::requirePositive("column", "wall thickness", mWall);
    detail::requirePositive("column", "base thickness", mBase);

    const double R = 0.5 * mD;
    for (size_t i = 0; i < mTubes.size(); ++i) {
        const Tube& t = mTubes[i];
        const std::string name = "column: tube " + std::to_string(i + 1);
        if (!std::isfinite(t.x) || !std::isfinite(t.y)) {
            throw GeometryError(name + " has a non-finite centre (" + formatNumber(t.x) + ", " +
                                formatNumber(t.y) + ") mm");
        }
        if (!std::isfinite(t.diameter) || !(t.diameter > 0.0)) {
            throw GeometryError(name + " at (" + formatNumber(t.x) + ", " + formatNumber(t.y) +
                                ") mm: diameter must be a positive finite length in mm, got " +
                                formatNumber(t.diameter));
        }
        // Tube inside the column, not touching the wall
        if (detail::axisDistance(t.x, t.y) + 0.5 * t.diameter >= R) {
            throw GeometryError(name + " at (" + formatNumber(t.x) + ", " + formatNumber(t.y) +
                                ") mm with diameter " + formatNumber(t.diameter) +
                                " mm reaches outside the column (inner radius " + formatNumber(R) +
                                " mm)");
        }
        // No two tubes overlapping or touching
        for (size_t j = 0; j < i; ++j) {
            const Tube& u = mTubes[j];
            const double dist = std::hypot(t.x - u.x, t.y - u.y);
            if (dist <= 0.5 * (t.diameter + u.diameter)) {
                throw GeometryError(name + " at (" + formatNumber(t.x) + ", " + formatNumber(t.y) +
                                    ") mm with diameter " + formatNumber(t.diameter) +
                                    " mm overlaps or touches tube " + std::to_string(j + 1) +
                                    " at (" + formatNumber(u.x) + ", " + formatNumber(u.y) +
                                    ") mm with diameter " + formatNumber(u.diameter) +
                                    " mm (centre distance " + formatNumber(dist) + " mm)");
            }
        }
    }
}

std::string Column::describe() const
{
    std::ostringstream os;
    os << "column: inner diameter " << formatNumber(mD) << " mm, height " << formatNumber(mHeight)
       << " mm, wall " << formatNumber(mWall) << " mm, base " << formatNumber(mBase) << " mm";
    if (mTubes.empty()) {
        os << ", no tubes";
    } else {
        os << ", " << mTubes.size() << (mTubes.size() == 1 ? " tube:" : " tubes:");
        for (size_t i = 0; i < mTubes.size(); ++i) {
            const Tube& t = mTubes[i];
            os << (i ? "; " : " ") << formatNumber(t.diameter) << " mm at (" << formatNumber(t.x) << ", "
               << formatNumber(t.y) << ")";
        }
    }
    return os.str();
}

bool Column::isObstacle(const Vec3d& p) const
{
    const double z = p.z();
    if (!(z >= -mBase && z <= mHeight)) return false;
    const double r = detail::axisDistance(p.x(), p.y());
    const double R = 0.5 * mD, outer = R + mWall;
    if (!(r <= outer)) return false;
    if (z < 0.0) return true;                      // base disc
    if (r > R) return true;                        // wall annulus
    return detail::inAnyTube(mTubes, p.x(), p.y()); // tubes stand on the base
}

bool Column::isInterior(const Vec3d& p) const
{
    const double z = p.z();
    if (!(z >= 0.0 && z <= mHeight)) return false;
    if (!(detail::axisDistance(p.x(), p.y()) < 0.5 * mD)) return false;
    return !detail::inAnyTube(mTubes, p.x(), p.y());
}

void Column::obstacleRuns(double x, double y, double z0, double dz, int n,
                          std::vector<Span>& runs) const
{
    if (n <= 0) return;
    if (!std::isfinite(z0) || !std::isfinite(dz) || !(dz > 0.0)) {
        Container::obstacleRuns(x, y, z0, dz, n, runs); // degenerate line: just sample
        return;
    }

    // Classify the line by its distance from the axis
    const double r = detail::axisDistance(x, y);
    const double R = 0.5 * mD, outer = R + mWall;
    if (!(r <= outer)) return; // outside the column: nothing
    const bool fullHeight = r > R || detail::inAnyTube(mTubes, x, y);

    // Wall or tube: obstacle on [-base, height]; free interior: base only, [-base, 0)
    if (fullHeight) {
        detail::appendRange(z0, dz, n, -mBase, mHeight, true, runs);
    } else {
        detail::appendRange(z0, dz, n, -mBase, 0.0, false, runs);
    }
}

Bounds Column::bounds() const
{
    const double outer = 0.5 * mD + mWall;
    Bounds b;
    b.min = Vec3d(-outer, -outer, -mBase);
    b.max = Vec3d(outer, outer, mHeight);
    return b;
}

double Column::freeArea(double /*z*/) const
{
    const double R = 0.5 * mD;
    double area = detail::PI * R * R;
    for (const Tube& t : mTubes) area -= 0.25 * detail::PI * t.diameter * t.diameter;
    return area;
}

double Column::wettedPerimeter(double /*z*/) const
{
    double perimeter = detail::PI * mD;
    for (const Tube& t : mTubes) perimeter += detail::PI * t.diameter;
    return perimeter;
}

// ---------------------------------------------------------------------------
// BoxContainer

BoxContainer::BoxContainer(double sizeX, double sizeY, double height, double wallThickness,
                           double baseThickness)
    : mSx(sizeX), mSy(sizeY), mSz(height), mWall(wallThickness), mBase(baseThickness)
{
    detail::requirePositive("box", "size x", mSx);
    detail::requirePositive("box", "size y", mSy);
    detail::requirePositive("box", "height", mSz);
    detail::requirePositive("box", "wall thickness", mWall);
    detail::requirePositive("box", "base thickness", mBase);
}

std::string BoxContainer::describe() const
{
    return "box: interior " + formatNumber(mSx) + " x " + formatNumber(mSy) + " x " + formatNumber(mSz) + " mm, wall " +
           formatNumber(mWall) + " mm, base " + formatNumber(mBase) + " mm";
}

bool BoxContainer::isObstacle(const Vec3d& p) const
{
    const double z = p.z();
    if (!(z >= -mBase && z <= mSz)) return false;
    const double ax = std::abs(p.x()), ay = std::abs(p.y());
    const double hx = 0.5 * mSx, hy = 0.5 * mSy;
    if (!(ax <= hx + mWall && ay <= hy + mWall)) return false;
    if (z < 0.0) return true;  // base slab
    return ax > hx || ay > hy; // walls
}

bool BoxContainer::isInterior(const Vec3d& p) const
{
    return p.z() >= 0.0 && p.z() <= mSz && std::abs(p.x()) <= 0.5 * mSx &&
           std::abs(p.y()) <= 0.5 * mSy;
}

Bounds BoxContainer::bounds() const
{
    Bounds b;
    b.min = Vec3d(-0.5 * mSx - mWall, -0.5 * mSy - mWall, -mBase);
    b.max = Vec3d(0.5 * mSx + mWall, 0.5 * mSy + mWall, mSz);
    return b;
}

double BoxContainer::freeArea(double /*z*/) const { return mSx * mSy; }

double BoxContainer::wettedPerimeter(double /*z*/) const { return 2.0 * (mSx + mSy); }

double BoxContainer::innerRadius() const { return 0.5 * std::min(mSx, mSy); }

} // namespace vdbpack
