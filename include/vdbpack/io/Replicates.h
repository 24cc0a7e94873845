/// @file io/Replicates.h
/// @brief The replicates of a run (`vdbpack pack --replicates N`): the same bed with
/// consecutive seeds, each with the overrides that reproduce it and a folder of its own.
#pragma once

#include <vdbpack/io/BedFile.h>

#include <string>
#include <vector>

namespace vdbpack {

/// One replicate of a run.
struct Replicate {
    Bed bed;                            ///< the run's bed with this replicate's seed
    std::vector<std::string> overrides; ///< the run's overrides and `packing.seed=S`: the bed file
                                        ///< loaded with these overrides is this bed
    std::string dir;                    ///< OUTDIR/seed-S
};

/// @return @a n replicates of @a bed (overrides @a overrides already applied): seeds
///         bed.packing.seed .. bed.packing.seed + n - 1, folders @a outDir/seed-S
/// @throws BedFileError when @a n < 1
std::vector<Replicate> replicates(const Bed& bed, const std::vector<std::string>& overrides, const std::string& outDir,
                                  int n);

} // namespace vdbpack
