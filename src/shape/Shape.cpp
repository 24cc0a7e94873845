/// @file shape/Shape.cpp
#include <vdbpack/shape/Shape.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace vdbpack {

double Shape::envelopeVolume() const
{
    const ShapePtr outer = envelope();
    return outer ? outer->volume() : volume();
}

namespace {

/// The default columns of a pose: insideRuns() along each lattice line in the body frame.
class SampledColumns final : public LatticeColumns {
public:
    SampledColumns(const Shape& shape, const PosedLattice& lattice)
        : mShape(shape), mLattice(lattice), mDirBody(lattice.bodyFromWorld.col(2)), mZ0(lattice.z(lattice.c0))
    {
    }

    void insideRuns(int32_t a, int32_t b, std::vector<Span>& runs) override
    {
        const Vec3d originBody = mLattice.bodyFromWorld * Vec3d(mLattice.x(a), mLattice.y(b), mZ0);
        mShape.insideRuns(originBody, mDirBody, 0.0, mLattice.h, mLattice.n, runs);
    }

private:
    const Shape& mShape;
    PosedLattice mLattice;
    Vec3d mDirBody;
    double mZ0;
};

} // namespace

std::unique_ptr<LatticeColumns> Shape::latticeColumns(const PosedLattice& lattice) const
{
    return std::make_unique<SampledColumns>(*this, lattice);
}

Vec3d Shape::worldHalfExtents(const Eigen::Matrix3d&) const { return Vec3d::Constant(boundingRadius()); }

double Shape::dpv() const { return std::cbrt(6.0 * volume() / M_PI); }

double Shape::dps() const { return 6.0 * volume() / surfaceArea(); }

namespace {

/// Append the run [a, b] with one 64-bit store. Written as two 32-bit halves (as
/// push_back({a, b}) compiles) the run is read back soon after as one 64-bit word
/// (PosedColumns::column() shifts the runs two lanes at a time), a load that the CPU
/// cannot forward from the two stores; that stall took a fifth of a rotation trial.
inline void appendSpan(std::vector<Span>& runs, int32_t a, int32_t b)
{
    static_assert(sizeof(Span) == sizeof(uint64_t), "Span is two 32-bit ints");
    const uint64_t word = __builtin_bit_cast(uint64_t, Span{a, b});
    std::memcpy(static_cast<void*>(&runs.emplace_back()), &word, sizeof word);
}

} // namespace

void runsFromIntervals(const std::vector<Interval>& intervals, double t0, double dt, int n,
                       std::vector<Span>& runs)
{
    const size_t first = runs.size();
    for (const Interval& iv : intervals) {
        // Samples k with t0 + k dt in [iv.first, iv.second].
        const double kLo = std::ceil((iv.first - t0) / dt);
        const double kHi = std::floor((iv.second - t0) / dt);
        if (!(kLo <= kHi) || kHi < 0.0 || kLo > double(n - 1)) continue;
        const int32_t a = int32_t(std::max(kLo, 0.0));
        const int32_t b = int32_t(std::min(kHi, double(n - 1)));
        if (a > b) continue;
        if (runs.size() > first && runs.back().z1 >= a - 1) {
            runs.back().z1 = std::max(runs.back().z1, b);
        } else {
            appendSpan(runs, a, b);
        }
    }
}

} // namespace vdbpack
