/// @file packing/Random.h
/// @brief Counter-based random numbers: every draw is a pure function of
/// (seed, stream, step, draw index), so the order in which threads run can never change
/// a result (Random123's Philox4x32-10).
#pragma once

#include <vdbpack/Types.h>

#include <cstdint>

namespace vdbpack {

/// Random draws of one stream (a pellet, or the feeder) in one time step.
class StepRandom {
public:
    /// @param seed    the run's seed
    /// @param stream  stream id (pellet id; 0 for the feeder)
    /// @param step    time step (or any second counter)
    StepRandom(uint64_t seed, uint32_t stream, uint64_t step);

    /// @return a uniform double in [0, 1)
    double uniform();
    /// @return a uniform integer in [0, n)
    uint32_t below(uint32_t n);
    /// @return true with probability p
    bool chance(double p) { return uniform() < p; }
    /// @return @a x rounded down, or up with the odds x - floor(x), so that its mean is x
    ///         (one draw, always)
    int32_t roundAtRandom(double x);
    /// @return a uniformly distributed unit vector
    Vec3d unitVector();
    /// @return a uniformly distributed rotation (Shoemake's method)
    Quatd rotation();

private:
    void refill();
    uint32_t mKey[2];
    uint32_t mCtr[4];
    uint32_t mOut[4];
    int mNext = 4;
};

} // namespace vdbpack
