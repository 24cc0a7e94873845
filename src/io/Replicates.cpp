/// @file io/Replicates.cpp
/// @brief replicates(): the seeds, overrides and folders of `vdbpack pack --replicates N`.
#include <vdbpack/io/Replicates.h>

#include <vdbpack/Error.h>

namespace vdbpack {

std::vector<Replicate> replicates(const Bed& bed, const std::vector<std::string>& overrides, const std::string& outDir,
                                  int n)
{
    if (n < 1) throw BedFileError("replicates: the number of replicates must be at least 1, not " + std::to_string(n));
    std::vector<Replicate> reps;
    reps.reserve(size_t(n));
    const uint64_t seed0 = bed.packing.seed;
    for (int r = 0; r < n; ++r) {
        const std::string seed = "packing.seed=" + std::to_string(seed0 + uint64_t(r));
        Replicate rep{bed, overrides, outDir + "/seed-" + std::to_string(seed0 + uint64_t(r))};
        applyOverrides(rep.bed, {seed});
        rep.overrides.push_back(seed);
        reps.push_back(std::move(rep));
    }
    return reps;
}

} // namespace vdbpack
