/// @file packing/PackParams.cpp
/// @brief The step's fall and the feed rate derived from the packing parameters.
#include <vdbpack/packing/PackParams.h>

#include <algorithm>
#include <cmath>

namespace vdbpack {

const char* toString(CgpTipping tipping) { return tipping == CgpTipping::Torque ? "torque" : "support"; }

const char* toString(CgpTranslation translation) { return translation == CgpTranslation::Guided ? "guided" : "descent"; }

double stepFall(const PackParams& params, double h) { return std::max(params.stepLength, h); }

int stepVoxels(const PackParams& params, double h, int64_t step)
{
    // Voxels fallen after n steps: floor(n v); this step's share is the difference. The
    // small epsilon keeps v = 2.5 from rounding 5.0 down to 4.
    const double v = stepFall(params, h) / h;
    const double done = std::floor(double(step) * v + 1e-9);
    return std::max(1, int(std::floor(double(step + 1) * v + 1e-9) - done));
}

double effectiveFeedRate(const PackParams& params, double h)
{
    return params.feedRateVoxel > 0 ? params.feedRate * (stepFall(params, h) / params.feedRateVoxel) : params.feedRate;
}

} // namespace vdbpack
