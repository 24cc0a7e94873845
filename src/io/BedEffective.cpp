/// @file io/BedEffective.cpp
/// @brief The effective bed as JSON and as TOML (every key explicit), and the parameter
/// reference as text and Markdown, all generated from the options registry.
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
        if (k.type == ValueType::Tubes) {
            out[k.key] = nlohmann::json::array();
            for (const Tube& t : spec.tubes) out[k.key].push_back({{"x", t.x}, {"y", t.y}, {"diameter", t.diameter}});
        } else if (k.type == ValueType::Path) {
            out[k.key] = spec.file;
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
std::string wrap(const std::string& text, size_t indent, size_t width)
{
    std::istringstream words(text);
    std::string word, line, out;
    while (words >> word) {
        if (!line.empty() && indent + line.size() + 1 + word.size() > width) {
            out += std::string(indent, ' ') + line + "\n";
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
    }
    if (!line.empty()) out += std::string(indent, ' ') + line + "\n";
    return out;
}

std::string escapeCell(const std::string& s)
{
    std::string out;
    for (char c : s) {
        if (c == '|') out += "\\|";
        else out += c;
    }
    return out;
}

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

namespace {

/// @return the section of a help group's title ("packing", "container", "pellets") and
///         the type or shape it is about ("ring"; "" for a plain section)
std::pair<std::string, std::string> helpTopic(const std::string& title)
{
    const size_t a = title.find_first_not_of('['), b = title.find(']');
    const std::string section = title.substr(a, b - a);
    const size_t q0 = title.find('"'), q1 = q0 == std::string::npos ? q0 : title.find('"', q0 + 1);
    return {section, q1 == std::string::npos ? "" : title.substr(q0 + 1, q1 - q0 - 1)};
}

} // namespace

std::string parameterHelp(const std::string& topic)
{
    std::ostringstream os;
    os << "Bed-file keys: key = default (unit) valid range, then the meaning.\n"
          "Keys of [grid], [feed], [packing] and [analysis] can be overridden as section.key=value\n"
          "(e.g. packing.rebound_probability=0.3). docs/bed-file.md describes the format.\n";
    bool any = false;
    for (const HelpGroup& g : helpGroups()) {
        const auto [section, kind] = helpTopic(g.title);
        if (!topic.empty() && topic != section && topic != kind) continue;
        any = true;
        os << "\n" << g.title << ": " << g.note << "\n";
        for (const HelpRow& r : g.rows) {
            os << "  " << r.key << " = " << r.defaultText;
            if (!r.unit.empty()) os << " (" << r.unit << ")";
            if (!r.rangeText.empty()) os << "  " << r.rangeText;
            os << "\n" << wrap(r.help, 6, 92);
        }
    }
    if (!any) {
        const std::vector<std::string> topics = parameterHelpTopics();
        std::string list;
        for (const std::string& t : topics) list += (list.empty() ? "" : ", ") + t;
        const std::string near = closestMatch(topic, topics);
        throw BedFileError("no bed-file section, container type or pellet shape is called \"" + topic + "\"" +
                           (near.empty() ? "" : " (did you mean " + near + "?)") + "; valid: " + list);
    }
    return os.str();
}


std::vector<std::string> parameterHelpTopics()
{
    std::vector<std::string> topics;
    auto add = [&](const std::string& t) {
        if (!t.empty() && std::find(topics.begin(), topics.end(), t) == topics.end()) topics.push_back(t);
    };
    for (const HelpGroup& g : helpGroups()) {
        const auto [section, kind] = helpTopic(g.title);
        add(section);
        add(kind);
    }
    return topics;
}

std::string parameterReferenceMarkdown()
{
    std::ostringstream os;
    for (const HelpGroup& g : helpGroups()) {
        os << "### `" << g.title << "`\n\n" << g.note << ".\n\n";
        os << "| key | unit | default | valid | meaning |\n|---|---|---|---|---|\n";
        for (const HelpRow& r : g.rows) {
            os << "| `" << r.key << "` | " << escapeCell(r.unit.empty() ? "-" : r.unit) << " | "
               << escapeCell(r.defaultText) << " | " << escapeCell(r.rangeText.empty() ? "-" : r.rangeText) << " | "
               << escapeCell(r.help) << " |\n";
        }
        os << "\n";
    }
    return os.str();
}

} // namespace vdbpack
