/// @file io/BedValues.cpp
/// @brief Bed-file values as text: TOML quoting and rendering, reading a TOML node as a
/// key's type and checking it against the key's range or choices, and the closest key
/// to a misspelt one (the "did you mean" of every message).
#include "io/BedOptions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace vdbpack::detail {

namespace {

std::string typeExpectation(ValueType type, const char* unit)
{
    const std::string u = (unit && *unit) ? std::string(" (") + unit + ")" : "";
    switch (type) {
    case ValueType::Number: return "a number" + u;
    case ValueType::Integer: return "an integer" + u;
    case ValueType::Text: return "a string";
    case ValueType::Choice: return "a string";
    case ValueType::NumberOrAuto: return "a number" + u + " or \"auto\"";
    case ValueType::Path: return "a file name (string)";
    case ValueType::Tubes: return "an array of inline tables { x = , y = , diameter = }";
    }
    return "a value";
}

} // namespace

std::string quoteString(const std::string& s)
{
    std::string out = "\"";
    for (unsigned char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default:
            if (c < 0x20 || c == 0x7f) {
                char buf[8];
                std::snprintf(buf, sizeof(buf), "\\u%04x", c);
                out += buf;
            } else {
                out += char(c);
            }
        }
    }
    return out + "\"";
}

std::string nodeText(const toml::node& node)
{
    if (auto v = node.as_floating_point()) return tomlNumber(v->get());
    if (auto v = node.as_integer()) return std::to_string(v->get());
    if (auto v = node.as_string()) return quoteString(v->get());
    if (auto v = node.as_boolean()) return v->get() ? "true" : "false";
    if (node.is_array()) return "[...]";
    if (node.is_table()) return "{...}";
    if (node.is_date() || node.is_time() || node.is_date_time()) return "(a date or time)";
    return "(a value)";
}

std::string valueText(ValueType type, const Value& v)
{
    switch (type) {
    case ValueType::Number: return tomlNumber(v.number);
    case ValueType::Integer: return std::to_string(v.integer);
    case ValueType::NumberOrAuto: return v.number > 0 ? tomlNumber(v.number) : "\"auto\"";
    case ValueType::Text:
    case ValueType::Choice:
    case ValueType::Path: return quoteString(v.text);
    case ValueType::Tubes: return "[...]";
    }
    return "";
}

bool readValue(const toml::node& node, ValueType type, const char* unit,
               const std::vector<std::string>& choices, Value& out, std::string& expected)
{
    expected = typeExpectation(type, unit);
    switch (type) {
    case ValueType::Number:
    case ValueType::NumberOrAuto:
        if (auto f = node.as_floating_point()) {
            if (!std::isfinite(f->get())) { expected = "a finite number"; return false; }
            out.number = f->get();
            return true;
        }
        if (auto i = node.as_integer()) { out.number = double(i->get()); return true; }
        if (type == ValueType::NumberOrAuto) {
            if (auto s = node.as_string(); s && s->get() == "auto") { out.number = 0; return true; }
        }
        return false;
    case ValueType::Integer:
        if (auto i = node.as_integer()) { out.integer = i->get(); return true; }
        return false;
    case ValueType::Choice:
        if (auto s = node.as_string()) {
            out.text = s->get();
            if (choices.empty()) return true;
            if (std::find(choices.begin(), choices.end(), out.text) != choices.end()) return true;
            expected = "one of ";
            for (size_t i = 0; i < choices.size(); ++i) {
                if (i) expected += i + 1 == choices.size() ? " or " : ", ";
                expected += quoteString(choices[i]);
            }
            const std::string near = closestMatch(out.text, choices);
            if (!near.empty()) expected += " (did you mean " + quoteString(near) + "?)";
            return false;
        }
        return false;
    case ValueType::Text:
    case ValueType::Path:
        if (auto s = node.as_string()) {
            out.text = s->get();
            if (type == ValueType::Path && out.text.empty()) { expected = "a non-empty file name"; return false; }
            return true;
        }
        return false;
    case ValueType::Tubes:
        return false; // read by the parser itself
    }
    return false;
}

std::string checkValue(ValueType type, const Range& range, const std::vector<std::string>& choices,
                       const Value& v)
{
    switch (type) {
    case ValueType::Number:
        return range.contains(v.number) ? "" : "expected a number " + range.text();
    case ValueType::NumberOrAuto:
        return (v.number == 0 || range.contains(v.number)) ? ""
                                                           : "expected \"auto\" or a number " + range.text();
    case ValueType::Integer:
        return range.contains(double(v.integer)) ? "" : "expected an integer " + range.text();
    case ValueType::Choice:
        return (choices.empty() || std::find(choices.begin(), choices.end(), v.text) != choices.end())
                   ? "" : "not one of the allowed values";
    default:
        return "";
    }
}

size_t editDistance(const std::string& a, const std::string& b)
{
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates)
{
    std::string best;
    size_t bestDist = std::numeric_limits<size_t>::max();
    for (const std::string& c : candidates) {
        const size_t d = editDistance(word, c);
        if (d < bestDist) { bestDist = d; best = c; }
    }
    // A typo: at most a third of the word wrong (at least 2 edits allowed).
    const size_t allowed = std::max<size_t>(2, word.size() / 3);
    return bestDist <= allowed ? best : "";
}

} // namespace vdbpack::detail
