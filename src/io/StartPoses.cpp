/// @file io/StartPoses.cpp
/// @brief A pose table as the start of a run (io/StartPoses.h).
#include <vdbpack/io/StartPoses.h>

#include <vdbpack/io/PelletsCsv.h>

#include "io/PoseTableKinds.h"

namespace vdbpack {

std::vector<StartPellet> startFromPoses(const std::string& path, Bed& bed)
{
    const PoseTable table = readPoseTable(path);
    const std::string bedName = bed.sourcePath.empty() ? "(bed text)" : bed.sourcePath;
    const std::vector<const PelletKind*> kindOf = detail::kindsOfRows(table, bed, bedName);
    detail::checkInside(table, kindOf, *bed.container);
    std::vector<StartPellet> start;
    std::vector<PelletKind>& kinds = bed.population.kinds;
    for (PelletKind& k : kinds) k.count = 0;
    for (size_t n = 0; n < table.pellets.size(); ++n) {
        StartPellet sp;
        sp.kind = int(kindOf[n] - kinds.data());
        sp.pose = table.pellets[n].pose;
        ++kinds[size_t(sp.kind)].count;
        start.push_back(sp);
    }
    for (PelletKind& k : kinds) k.fraction = double(k.count) / double(start.size());
    bed.population.totalCount = long(start.size());
    bed.population.fillHeight = 0;
    return start;
}

} // namespace vdbpack
