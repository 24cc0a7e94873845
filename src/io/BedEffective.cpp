/// @file io/BedEffective.cpp
/// @brief The effective bed as JSON and as TOML (every key explicit), generated from the
/// options registry.
#include <vdbpack/io/BedFile.h>

#include <vdbpack/Error.h>

#include "io/BedOptions.h"

#include <vdbpack/Version.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>
#include <utility>
#include <vector>

namespace vdbpack {

namespace {

using namespace detail;

nlohmann::json jsonValue(ValueType type, const Value& v)
{
    switch (type) {
    case ValueType::Number: return v.number;
    case ValueType::Integer: return v.integer;
    case ValueType::NumberOrAuto: return v.number > 0 ? nlohmann::json(v.number) : nlohmann::json("auto");
    default: return v.text;
    }
}

// The keys of a container type or pellet shape, in registry order, as JSON.
void geometryJson(const GeometrySpec& spec, const GeometryType& type, nlohmann::json& out)
{
    for (const GeometryKey& k : type.keys) {
        if (k.setsKey) continue;  // folded into the number key it sets (unit -> unit_scale)
        if (k.type == ValueType::Tubes) {
            out[k.key] = nlohmann::json::array();
            for (const Tube& t : spec.tubes) out[k.key].push_back({{"x", t.x}, {"y", t.y}, {"diameter", t.diameter}});
        } else if (k.type == ValueType::Path) {
            out[k.key] = spec.file;
        } else if (k.type == ValueType::Choice) {
            out[k.key] = spec.text(k.key, k.defaultChoice);
        } else if (k.type == ValueType::Integer) {
            out[k.key] = int64_t(spec.number(k.key));
        } else {
            out[k.key] = spec.number(k.key);
        }
    }
}

std::string comment(const char* unit)
{
    return unit && *unit ? std::string("  # ") + unit : std::string();
}

// The keys of a container type or pellet shape, in registry order, as TOML lines.
void geometryToml(const GeometrySpec& spec, const GeometryType& type, std::ostringstream& os)
{
    for (const GeometryKey& k : type.keys) {
        if (k.setsKey) continue;  // folded into the number key it sets (unit -> unit_scale)
        os << k.key << " = ";
        if (k.type == ValueType::Tubes) {
            os << "[";
            for (const Tube& t : spec.tubes) {
                os << "\n  { x = " << tomlNumber(t.x) << ", y = " << tomlNumber(t.y)
                   << ", diameter = " << tomlNumber(t.diameter) << " },";
            }
            os << (spec.tubes.empty() ? "]" : "\n]") << comment(k.unit) << "\n";
        } else if (k.type == ValueType::Path) {
            os << quoteString(spec.file) << "\n";
        } else if (k.type == ValueType::Choice) {
            os << quoteString(spec.text(k.key, k.defaultChoice)) << "\n";
        } else if (k.type == ValueType::Integer) {
            os << int64_t(spec.number(k.key)) << comment(k.unit) << "\n";
        } else {
            os << tomlNumber(spec.number(k.key)) << comment(k.unit) << "\n";
        }
    }
}

void optionsToml(const Bed& bed, const char* section, std::ostringstream& os)
{
    os << "\n[" << section << "]\n";
    for (const Option& o : options()) {
        if (std::string(section) != o.section) continue;
        os << o.key << " = " << valueText(o.type, o.get(bed)) << comment(o.unit) << "\n";
    }
}

// Wrap @a text at @a width columns, each line indented by @a indent.
} // namespace

nlohmann::json effectiveParameters(const Bed& bed)
{
    nlohmann::json j = nlohmann::json::object();
    for (const Option& o : options()) j[o.section][o.key] = jsonValue(o.type, o.get(bed));

    nlohmann::json container = {{"type", bed.containerSpec.type}};
    if (const GeometryType* t = findType(containerTypes(), bed.containerSpec.type)) {
        geometryJson(bed.containerSpec, *t, container);
    } else if (bed.container) {
        container = {{"type", bed.container->kind()}, {"made_in_code", bed.container->describe()}};
    }
    j["container"] = container;

    j["pellets"] = nlohmann::json::array();
    for (size_t n = 0; n < bed.population.kinds.size(); ++n) {
        const PelletKind& k = bed.population.kinds[n];
        const GeometrySpec& spec = bed.pelletSpec(n);
        nlohmann::json p = {{"name", k.name}, {"shape", spec.type}};
        if (const GeometryType* t = findType(shapeTypes(), spec.type)) geometryJson(spec, *t, p);
        else if (k.shape) p = {{"name", k.name}, {"shape", k.shape->kind()}, {"made_in_code", k.shape->describe()}};
        if (k.count > 0) p["count"] = k.count;
        else p["fraction"] = k.fraction;
        j["pellets"].push_back(p);
    }
    return j;
}

std::string effectiveBedToml(const Bed& bed)
{
    std::ostringstream os;
    os << "# Effective bed written by vdbpack " << version() << ": every key explicit, overrides applied.\n";
    if (!bed.sourcePath.empty()) os << "# Made from " << bed.sourcePath << ".\n";
    os << "# Mesh files are absolute paths. docs/bed-file.md describes every key.\n";

    optionsToml(bed, "grid", os);

    if (const GeometryType* t = findType(containerTypes(), bed.containerSpec.type)) {
        os << "\n[container]\ntype = " << quoteString(bed.containerSpec.type) << "\n";
        geometryToml(bed.containerSpec, *t, os);
    } else if (bed.container) {
        os << "\n# The container was made in code, not read from a bed file: " << bed.container->describe()
           << "\n[container]\ntype = " << quoteString(bed.container->kind()) << "\n";
    }

    for (size_t n = 0; n < bed.population.kinds.size(); ++n) {
        const PelletKind& k = bed.population.kinds[n];
        const GeometrySpec& spec = bed.pelletSpec(n);
        const GeometryType* t = findType(shapeTypes(), spec.type);
        if (!t && k.shape) os << "\n# This kind was made in code, not read from a bed file: " << k.shape->describe();
        os << "\n[[pellets]]\nname = " << quoteString(k.name) << "\nshape = "
           << quoteString(t || !k.shape ? spec.type : k.shape->kind()) << "\n";
        if (t) geometryToml(spec, *t, os);
        if (k.count > 0) os << "count = " << k.count << "\n";
        else os << "fraction = " << tomlNumber(k.fraction) << "\n";
    }

    optionsToml(bed, "feed", os);
    optionsToml(bed, "packing", os);
    optionsToml(bed, "analysis", os);
    return os.str();
}

} // namespace vdbpack
