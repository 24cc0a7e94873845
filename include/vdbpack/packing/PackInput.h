/// @file packing/PackInput.h
/// @brief What packBed() pours, and into what: the pellet population, the container, the
/// lattice and the packing parameters. Plain values, filled by whoever reads a bed: io's
/// `Bed` (the bed file) is a PackInput plus where it came from and its analysis section.
#pragma once

#include <vdbpack/container/Container.h>
#include <vdbpack/packing/PackParams.h>
#include <vdbpack/shape/Shape.h>

#include <string>
#include <vector>

namespace vdbpack {

/// One kind of pellet in the population.
struct PelletKind {
    std::string name;       ///< user's name for the kind (default: the shape kind)
    ShapePtr shape;         ///< the shape
    long count = 0;         ///< number to feed (0: use fraction)
    double fraction = 0;    ///< number fraction of the feed; with counts, count / total
};

/// What to pour: one or more pellet kinds, and when to stop feeding.
///
/// Either every kind has a count (then totalCount is their sum and each fraction is
/// count / totalCount), or every kind has a fraction (count = 0; fractions sum to 1) and
/// totalCount comes from [feed] count (0 = no count limit). Feeding stops when totalCount
/// pellets have been fed (if > 0) or when the bed top reaches fillHeight (if > 0),
/// whichever comes first; a valid Population has at least one of the two.
struct Population {
    std::vector<PelletKind> kinds;
    long totalCount = 0;     ///< pellets to feed in all; 0 = until fillHeight is reached
    double fillHeight = 0;   ///< stop feeding when the bed top reaches this height (mm); 0 = off
    /// pellet diameters (largest d_pv): when the bed has settled more than this below
    /// fillHeight, feeding resumes (a top-up) until the surface reaches it again
    double fillTolerance = 0.75;

    /// @return the first kind with the largest d_pv (the kind whose d_pv and d_ps lengths
    ///         are expressed in), or null when no kind has a shape
    const PelletKind* largestKind() const;
};

/// @return the number of pellets of each kind to feed: the kinds' counts when they have
///         counts; else, when totalCount > 0, the fractions apportioned to whole pellets
///         (largest remainder, summing to totalCount); else (fill height only) zeros,
///         and the feeder draws each pellet's kind at random by fraction
std::vector<long> kindCounts(const Population& population);

/// Everything a run of the engine needs.
struct PackInput {
    double voxelSize = 0;     ///< lattice edge h (mm)
    ContainerPtr container;
    Population population;
    PackParams packing;

    /// @return the largest d_pv (mm) of the pellet kinds (the "pellet diameter" that
    ///         lengths such as lock depth and drop height are expressed in)
    double pelletDiameter() const;
};

} // namespace vdbpack
