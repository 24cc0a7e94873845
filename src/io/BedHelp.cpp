/// @file io/BedHelp.cpp
/// @brief The parameter reference, as `vdbpack params [TOPIC]` prints it and as
/// docs/bed-file.md holds it in Markdown, built from the options registry.
#include <vdbpack/io/BedFile.h>

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>

#include "io/BedOptions.h"

#include <algorithm>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace vdbpack {

namespace detail {

std::vector<HelpGroup> helpGroups()
{
    std::vector<HelpGroup> groups;
    const Bed defaults;
    auto geometryRow = [](const GeometryKey& k) {
        std::string def;
        if (k.required) def = "required";
        else if (k.type == ValueType::Tubes) def = "none";
        else if (k.type == ValueType::Text) def = "the shape";
        else if (k.type == ValueType::Choice) def = quoteString(k.defaultChoice);
        else def = shortNumber(k.def);
        const bool numeric = k.type == ValueType::Number || k.type == ValueType::Integer;
        std::string range = numeric ? k.range.text() : "";
        if (k.type == ValueType::Choice)
            for (size_t i = 0; i < k.choices.size(); ++i) range += (i ? " | " : "") + quoteString(k.choices[i]);
        return HelpRow{k.key, k.unit, def, range, k.help};
    };

    // Scalar sections, from the options table (defaults read from a default Bed).
    const char* notes[][2] = {
        {"grid", "The lattice"},
        {"feed", "When to stop feeding: at least one of every kind has a count, count > 0, fill_height > 0"},
        {"packing", "Feeding and motion (docs/engine.md)"},
        {"analysis", "Bed measurement (docs/analysis.md)"},
    };
    for (auto& note : notes) {
        HelpGroup g{std::string("[") + note[0] + "]", note[1], {}};
        for (const Option& o : options()) {
            if (std::string(o.section) != note[0]) continue;
            const Value v = o.get(defaults);
            std::string def = o.required ? "required" : o.type == ValueType::Number ? shortNumber(v.number)
                                                                                    : valueText(o.type, v);
            std::string range = o.type == ValueType::Choice ? "" : o.range.text();
            if (o.type == ValueType::Choice) {
                for (size_t i = 0; i < o.choices.size(); ++i) range += (i ? " | " : "") + quoteString(o.choices[i]);
            }
            if (o.type == ValueType::NumberOrAuto) range = "\"auto\" or " + range;
            g.rows.push_back({o.key, o.unit, def, range, o.help});
        }
        groups.push_back(g);
    }

    // Container types.
    for (const GeometryType& t : containerTypes()) {
        HelpGroup g{std::string("[container] type = \"") + t.name + "\"", t.help, {}};
        for (const GeometryKey& k : t.keys) g.rows.push_back(geometryRow(k));
        if (std::string(t.name) == "column") {
            for (const GeometryKey& k : tubeKeys()) {
                HelpRow r = geometryRow(k);
                r.key = "tubes[].";
                r.key += k.key;
                g.rows.push_back(r);
            }
        }
        groups.push_back(g);
    }

    // Pellet keys.
    HelpGroup common{"[[pellets]] (every kind)", "One table per pellet kind; kinds are numbered from 1 in messages", {}};
    for (const GeometryKey& k : pelletCommonKeys()) {
        HelpRow r = geometryRow(k);
        if (r.key == "count" || r.key == "fraction") r.defaultText = "-";
        if (r.key == "shape") r.rangeText = "";
        common.rows.push_back(r);
    }
    groups.push_back(common);
    for (const GeometryType& t : shapeTypes()) {
        HelpGroup g{std::string("[[pellets]] shape = \"") + t.name + "\"", t.help, {}};
        for (const GeometryKey& k : t.keys) g.rows.push_back(geometryRow(k));
        groups.push_back(g);
    }
    return groups;
}

} // namespace detail

namespace {

using namespace detail;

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
