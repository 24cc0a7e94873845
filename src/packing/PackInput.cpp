/// @file packing/PackInput.cpp
/// @brief The population's per-kind counts and the pellet diameter of a PackInput.
#include <vdbpack/packing/PackInput.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace vdbpack {

const PelletKind* Population::largestKind() const
{
    const PelletKind* largest = nullptr;
    for (const PelletKind& k : kinds)
        if (k.shape && (!largest || k.shape->dpv() > largest->shape->dpv())) largest = &k;
    return largest;
}

double PackInput::pelletDiameter() const
{
    const PelletKind* k = population.largestKind();
    return k ? k->shape->dpv() : 0;
}

std::vector<long> kindCounts(const Population& pop)
{
    std::vector<long> counts(pop.kinds.size(), 0);
    const bool haveCounts = !pop.kinds.empty() &&
        std::all_of(pop.kinds.begin(), pop.kinds.end(), [](const PelletKind& k) { return k.count > 0; });
    if (haveCounts) {
        for (size_t i = 0; i < counts.size(); ++i) counts[i] = pop.kinds[i].count;
        return counts;
    }
    if (pop.totalCount <= 0) return counts;
    // Largest remainder: floor of each share, then the leftovers to the largest remainders.
    std::vector<std::pair<double, size_t>> remainders;
    long given = 0;
    for (size_t i = 0; i < counts.size(); ++i) {
        const double share = pop.kinds[i].fraction * double(pop.totalCount);
        counts[i] = long(std::floor(share));
        given += counts[i];
        remainders.emplace_back(share - std::floor(share), i);
    }
    std::stable_sort(remainders.begin(), remainders.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (size_t r = 0; given < pop.totalCount && !remainders.empty(); r = (r + 1) % remainders.size()) {
        ++counts[remainders[r].second];
        ++given;
    }
    return counts;
}

} // namespace vdbpack
