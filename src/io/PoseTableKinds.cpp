/// @file io/PoseTableKinds.cpp
/// @brief Each row's pellet kind of a pose table, and the check that its pellets can lie
/// in the container (io/PoseTableKinds.h).
#include "io/PoseTableKinds.h"

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>

#include <cmath>

namespace vdbpack::detail {

namespace {

std::string kindNames(const Bed& bed)
{
    std::string s;
    for (const PelletKind& k : bed.population.kinds) s += (s.empty() ? "" : ", ") + k.name;
    return s;
}

} // namespace

std::vector<const PelletKind*> kindsOfRows(const PoseTable& t, const Bed& bed, const std::string& bedName)
{
    const auto& kinds = bed.population.kinds;
    if (kinds.size() > 1 && !t.hasKind) {
        std::string columns;
        for (const std::string& c : t.columns) columns += (columns.empty() ? "" : ",") + c;
        throw AnalysisError(t.path + ": the bed file " + bedName + " has " + std::to_string(kinds.size()) +
                            " pellet kinds (" + kindNames(bed) + "), so every row must name its kind in a kind column; "
                            "the table has none (columns: " + columns + ")");
    }
    size_t kindCol = 0;
    for (size_t c = 0; c < t.columns.size(); ++c)
        if (t.columns[c] == "kind") kindCol = c;
    std::vector<const PelletKind*> out;
    for (size_t n = 0; n < t.pellets.size(); ++n) {
        const std::string& name = t.pellets[n].kind;
        const PelletKind* found = kinds.size() == 1 && name.empty() ? &kinds[0] : nullptr;
        for (const PelletKind& k : kinds)
            if (k.name == name) found = &k;
        if (!found)
            throw AnalysisError(t.path + ":" + std::to_string(t.lines[n]) + ": column kind (field " + std::to_string(kindCol + 1) +
                                "): unknown pellet kind \"" + name + "\"; the bed file " + bedName + " has " + kindNames(bed) +
                                (kinds.size() == 1 ? " (with one kind the kind column may be left out or empty)" : ""));
        out.push_back(found);
    }
    return out;
}

void checkInside(const PoseTable& t, const std::vector<const PelletKind*>& kindOf, const Container& c)
{
    const double R = c.innerRadius(), H = c.height();
    for (size_t n = 0; n < t.pellets.size(); ++n) {
        const Vec3d& p = t.pellets[n].pose.com;
        const double rb = kindOf[n]->shape->boundingRadius(), r = std::hypot(p.x(), p.y());
        std::string why;
        if (r - rb >= R) why = "its centre is " + formatNumber(r, 6) + " mm from the axis";
        else if (p.z() + rb <= 0) why = "it lies below the base (z = 0)";
        else if (p.z() - rb >= H) why = "it lies above the top (z = " + formatNumber(H, 6) + " mm)";
        if (why.empty()) continue;
        throw AnalysisError(t.path + ":" + std::to_string(t.lines[n]) + ": columns x_mm,y_mm,z_mm: pellet " +
                            std::to_string(t.pellets[n].id) + " at (" + formatNumber(p.x(), 6) + ", " + formatNumber(p.y(), 6) +
                            ", " + formatNumber(p.z(), 6) + ") mm is outside the container (" + c.describe() + "): " + why +
                            ", and no point of it is within " + formatNumber(rb, 4) + " mm of its centre inside the column");
    }
}

} // namespace vdbpack::detail
