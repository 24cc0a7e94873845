/// @file tests/packing/RandomTest.cpp
/// @brief StepRandom (src/packing/Random.cpp): Random123's published Philox4x32-10 answer,
/// draws that are a pure function of (seed, stream, step, draw), and the distributions
/// of every kind of draw against their analytic moments.
#include <vdbpack/packing/Random.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

using namespace vdbpack;

namespace {

constexpr int N = 100000;

} // namespace

TEST(Random, ZeroSeedStreamAndStepGiveRandom123sPublishedPhiloxAnswer)
{
    // Random123's tests/kat_vectors: Philox4x32-10 of counter {0, 0, 0, 0} and key {0, 0}
    // is {6627e8d5, e169c58d, bc57ac4c, 9b00dbd8}. StepRandom's key is the seed, its counter
    // (stream, step, draw block), and uniform() is a word over 2^32.
    StepRandom r(0, 0, 0);
    for (uint32_t word : {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u})
        EXPECT_EQ(r.uniform(), double(word) / 4294967296.0);
}

TEST(Random, DrawsArePureFunctionsOfSeedStreamAndStep)
{
    StepRandom a(42, 7, 1000), b(42, 7, 1000);
    for (int n = 0; n < 1000; ++n) ASSERT_EQ(a.uniform(), b.uniform()) << n;
    // Any other seed, stream or step starts another sequence (the high words count too).
    std::set<double> firsts;
    for (uint64_t seed : {42ull, 43ull, 42ull + (1ull << 32)})
        for (uint32_t stream : {7u, 8u})
            for (uint64_t step : {1000ull, 1001ull, 1000ull + (1ull << 32)}) firsts.insert(StepRandom(seed, stream, step).uniform());
    EXPECT_EQ(firsts.size(), 18u);
}

TEST(Random, UniformIsInZeroOneWithFlatBins)
{
    StepRandom r(1, 1, 0);
    std::vector<int> bins(10, 0);
    double sum = 0;
    for (int n = 0; n < N; ++n) {
        const double u = r.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
        ++bins[size_t(u * 10)];
    }
    // Mean 1/2 (standard error 0.29 / sqrt(N) = 0.0009); chi-square of 9 degrees of freedom
    // below 27.9 (p = 0.001).
    EXPECT_NEAR(sum / N, 0.5, 0.005);
    double chi2 = 0;
    for (int c : bins) chi2 += (c - N / 10.0) * (c - N / 10.0) / (N / 10.0);
    EXPECT_LT(chi2, 27.9);
}

TEST(Random, BelowAndChanceFollowTheirDefinitions)
{
    StepRandom r(3, 2, 5);
    std::vector<int> counts(7, 0);
    for (int n = 0; n < N; ++n) {
        const uint32_t v = r.below(7);
        ASSERT_LT(v, 7u);
        ++counts[v];
    }
    const double expected = N / 7.0, sigma = std::sqrt(N * (1.0 / 7) * (6.0 / 7));
    for (int c : counts) EXPECT_NEAR(c, expected, 5 * sigma);
    for (int n = 0; n < 100; ++n) EXPECT_EQ(r.below(1), 0u);

    int hits = 0;
    for (int n = 0; n < N; ++n) hits += r.chance(0.3);
    EXPECT_NEAR(hits, 0.3 * N, 5 * std::sqrt(N * 0.3 * 0.7));
    for (int n = 0; n < 1000; ++n) {
        EXPECT_FALSE(r.chance(0.0));
        EXPECT_TRUE(r.chance(1.0));
    }
}

TEST(Random, UnitVectorsAndRotationsAreUniformOnTheSphere)
{
    // On the unit sphere, uniform: E[x] = E[z] = 0 and E[z^2] = 1/3 (standard errors
    // 0.0018 and 0.0009 for N draws).
    StepRandom r(9, 4, 2);
    double mx = 0, mz = 0, mz2 = 0;
    for (int n = 0; n < N; ++n) {
        const Vec3d v = r.unitVector();
        ASSERT_NEAR(v.norm(), 1.0, 1e-12);
        mx += v.x();
        mz += v.z();
        mz2 += v.z() * v.z();
    }
    EXPECT_NEAR(mx / N, 0.0, 0.01);
    EXPECT_NEAR(mz / N, 0.0, 0.01);
    EXPECT_NEAR(mz2 / N, 1.0 / 3.0, 0.005);

    // A uniform rotation carries the z axis to a uniform direction.
    double ax = 0, az = 0, az2 = 0;
    for (int n = 0; n < N; ++n) {
        const Quatd q = r.rotation();
        ASSERT_NEAR(q.norm(), 1.0, 1e-12);
        const Vec3d a = q * Vec3d::UnitZ();
        ax += a.x();
        az += a.z();
        az2 += a.z() * a.z();
    }
    EXPECT_NEAR(ax / N, 0.0, 0.01);
    EXPECT_NEAR(az / N, 0.0, 0.01);
    EXPECT_NEAR(az2 / N, 1.0 / 3.0, 0.005);
}

TEST(Random, RoundAtRandomKeepsTheMean)
{
    StepRandom rng(3, 1, 0);
    for (double x : {-2.7, -0.25, 0.0, 0.4, 3.0, 5.9}) {
        double sum = 0;
        const int n = 20000;
        for (int k = 0; k < n; ++k) {
            const int32_t r = rng.roundAtRandom(x);
            ASSERT_TRUE(r == int32_t(std::floor(x)) || r == int32_t(std::floor(x)) + 1) << x << " -> " << r;
            sum += r;
        }
        EXPECT_NEAR(sum / n, x, 0.02) << x;
        if (x == std::floor(x)) {
            EXPECT_EQ(rng.roundAtRandom(x), int32_t(x));
        }
    }
}
