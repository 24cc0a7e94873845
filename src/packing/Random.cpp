/// @file packing/Random.cpp
#include <vdbpack/packing/Random.h>

#include <Random123/philox.h>

#include <cmath>

namespace vdbpack {

StepRandom::StepRandom(uint64_t seed, uint32_t stream, uint64_t step)
{
    // Key: the seed. Counter: (stream, step low, step high, draw block).
    mKey[0] = uint32_t(seed);
    mKey[1] = uint32_t(seed >> 32);
    mCtr[0] = stream;
    mCtr[1] = uint32_t(step);
    mCtr[2] = uint32_t(step >> 32);
    mCtr[3] = 0;
}

void StepRandom::refill()
{
    r123::Philox4x32 gen;
    r123::Philox4x32::ctr_type c = {{mCtr[0], mCtr[1], mCtr[2], mCtr[3]}};
    r123::Philox4x32::key_type k = {{mKey[0], mKey[1]}};
    const auto r = gen(c, k);
    for (int n = 0; n < 4; ++n) mOut[n] = r[n];
    ++mCtr[3];
    mNext = 0;
}

double StepRandom::uniform()
{
    if (mNext >= 4) refill();
    // 32 random bits -> [0, 1); enough resolution for move probabilities.
    return double(mOut[mNext++]) * (1.0 / 4294967296.0);
}

int32_t StepRandom::roundAtRandom(double x)
{
    const double f = std::floor(x);
    return int32_t(f) + (uniform() < x - f ? 1 : 0);
}

uint32_t StepRandom::below(uint32_t n)
{
    const uint32_t v = uint32_t(uniform() * double(n));
    return v < n ? v : n - 1;
}

Vec3d StepRandom::unitVector()
{
    const double z = 2.0 * uniform() - 1.0;
    const double phi = 2.0 * M_PI * uniform();
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Vec3d(s * std::cos(phi), s * std::sin(phi), z);
}

Quatd StepRandom::rotation()
{
    const double u1 = uniform(), u2 = uniform(), u3 = uniform();
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    Quatd q(a * std::sin(2 * M_PI * u2), a * std::cos(2 * M_PI * u2), b * std::sin(2 * M_PI * u3),
            b * std::cos(2 * M_PI * u3));
    q.normalize();
    return q;
}

} // namespace vdbpack
