/// @file io/BedOptions.h
/// @brief The bed-file options registry (private to src/io): every key of every section,
/// with its type, unit, default, valid range, meaning and, for the scalar sections, the
/// accessor into Bed. The parser, the key=value overrides, the help text, the effective
/// parameters (JSON) and the effective bed (TOML) are all generated from these tables;
/// no key, default or range is written down anywhere else.
///
/// The tables are in BedOptions.cpp, the value helpers (quoting, reading, checking, the
/// closest key) in BedValues.cpp, the parameter reference in BedHelp.cpp.
#pragma once

#include <vdbpack/Format.h>
#include <vdbpack/io/BedFile.h>

#include <toml++/toml.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace vdbpack::detail {

/// What kind of value a key takes.
enum class ValueType {
    Number,        ///< real number (a TOML integer is accepted too)
    Integer,       ///< TOML integer
    Text,          ///< string
    Choice,        ///< one of a fixed set of strings
    NumberOrAuto,  ///< real number, or the string "auto" (stored as 0)
    Path,          ///< file name, relative to the bed file's folder
    Tubes,         ///< array of inline tables {x, y, diameter}
};

/// A closed, open or half-open interval of allowed numbers.
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool loOpen = false;
    bool hiOpen = false;

    bool contains(double v) const;
    /// @return "> 0", ">= 1", "in [0, 1]", "in (0, 1]" or "any"
    std::string text() const;

    static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
    static Range atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
    static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
    static Range any() { return {}; }
};

/// A scalar value of any ValueType (only the member that fits the type is used).
struct Value {
    double number = 0;     ///< Number, NumberOrAuto (0 = auto)
    int64_t integer = 0;   ///< Integer
    std::string text;      ///< Text, Choice, Path
};

/// One key of [grid], [feed], [packing] or [analysis]: a field of Bed.
struct Option {
    const char* section;
    const char* key;
    ValueType type;
    const char* unit;                 ///< "mm", "voxels", "d_pv", "" for pure numbers
    Range range;
    std::vector<std::string> choices; ///< ValueType::Choice only
    bool required;                    ///< no default: the key must be given
    const char* help;                 ///< what the key means (a noun phrase)
    std::function<Value(const Bed&)> get;
    std::function<void(Bed&, const Value&)> set;

    std::string name() const { return std::string(section) + "." + key; }
};

/// @return every scalar option, in the order of the documentation
const std::vector<Option>& options();
/// @return the option section.key, or nullptr
const Option* findOption(const std::string& section, const std::string& key);

/// One key of a container type, a pellet shape, a tube or of every pellet kind.
struct GeometryKey {
    const char* key;
    ValueType type;
    const char* unit;
    Range range;
    bool required;
    double def;        ///< default of an optional numeric key
    const char* help;
    std::vector<std::string> choices = {};  ///< ValueType::Choice only: the allowed strings
    const char* defaultChoice = "";         ///< ValueType::Choice only: the default when absent
    /// A Choice that sets a number key instead (e.g. unit sets unit_scale): that key, and the
    /// number each choice gives it. Giving both keys is an error; outputs write the number key.
    const char* setsKey = nullptr;
    std::vector<double> choiceNumbers = {};
};

/// A container type ("column", ...) or pellet shape ("ring", ...): its keys and its
/// constructor, side by side, so that a new type is one row of containerTypes() or
/// shapeTypes(). The second argument of a constructor is the sample size (mm) of a mesh's
/// level set (0 = the mesh's own default).
struct GeometryType {
    const char* name;
    const char* help;
    std::vector<GeometryKey> keys;
    std::function<ContainerPtr(const GeometrySpec&, double)> makeContainer; ///< container types only
    std::function<ShapePtr(const GeometrySpec&, double)> makeShape;         ///< pellet shapes only
};

/// @return the [container] types; each lists its keys except "type" itself
const std::vector<GeometryType>& containerTypes();
/// @return the [[pellets]] shapes; each lists its keys except the common ones
const std::vector<GeometryType>& shapeTypes();
/// @return the keys of every [[pellets]] entry: name, shape, count, fraction
const std::vector<GeometryKey>& pelletCommonKeys();
/// @return the key [container] type
const GeometryKey& containerTypeKey();
/// @return the keys of one tube: x, y, diameter
const std::vector<GeometryKey>& tubeKeys();

const GeometryType* findType(const std::vector<GeometryType>& types, const std::string& name);
const GeometryKey* findKey(const std::vector<GeometryKey>& keys, const std::string& key);
/// @return "sphere, cylinder, ..." (names quoted when @a quoted)
std::string typeNames(const std::vector<GeometryType>& types, bool quoted = true);

/// @return @a s as a TOML basic string, quotes and escapes included
std::string quoteString(const std::string& s);
/// @return a short rendering of a TOML node for messages ("12.7", "\"ring\"", "[...]")
std::string nodeText(const toml::node& node);
/// @return a value as a TOML literal, for @a type
std::string valueText(ValueType type, const Value& v);

/// Read a TOML node as @a type (no range check).
/// @param[out] expected  on failure: what was expected ("a number (mm)")
/// @return true on success
bool readValue(const toml::node& node, ValueType type, const char* unit,
               const std::vector<std::string>& choices, Value& out, std::string& expected);
/// @return the problem with @a v against @a range and @a choices, or "" when it is valid
std::string checkValue(ValueType type, const Range& range, const std::vector<std::string>& choices,
                       const Value& v);

/// @return the Levenshtein distance between @a a and @a b
size_t editDistance(const std::string& a, const std::string& b);
/// @return the candidate closest to @a word when it is close enough to be a typo, else ""
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);

/// One row of the parameter reference.
struct HelpRow {
    std::string key, unit, defaultText, rangeText, help;
};
/// A titled group of rows ("[packing]", "[[pellets]] shape = \"ring\"").
struct HelpGroup {
    std::string title;
    std::string note;
    std::vector<HelpRow> rows;
};
/// @return the whole parameter reference, generated from the tables above
std::vector<HelpGroup> helpGroups();

} // namespace vdbpack::detail
