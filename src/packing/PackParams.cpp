#include <vdbpack/packing/PackParams.h>

namespace vdbpack {

const char* toString(PackMode mode) { return mode == PackMode::Walk ? "walk" : "cgp"; }

double effectiveFeedRate(const PackParams& params, double h)
{
    return params.feedRateVoxel > 0 ? params.feedRate * (h / params.feedRateVoxel) : params.feedRate;
}

} // namespace vdbpack
