/// @file io/BedFile.cpp
/// @brief Reading bed files (TOML) and command-line overrides. Every key is looked up
/// in the options registry (BedOptions.h); the checks that involve several keys and the
/// making of shapes and containers are in BedBuild.cpp, the effective outputs in
/// BedEffective.cpp.
#include <vdbpack/io/BedFile.h>

#include "io/BedBuild.h"
#include "io/BedOptions.h"

#include <vdbpack/Error.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vdbpack {

namespace {

using namespace detail;
namespace fs = std::filesystem;

const std::vector<std::string> SECTIONS = {"grid", "container", "pellets", "feed", "packing", "analysis"};
const std::vector<std::string> SCALAR_SECTIONS = {"grid", "feed", "packing", "analysis"};

int lineOf(const toml::node& n) { return int(n.source().begin.line); }

int keyLine(const toml::key& k, const toml::node& v)
{
    return k.source().begin.line ? int(k.source().begin.line) : lineOf(v);
}

std::string bracket(const std::string& section) { return "[" + section + "]"; }

// "(did you mean x?)" or "(valid keys: a, b, c)", plus where else the key belongs.
std::string unknownKeyProblem(const std::string& key, const std::vector<std::string>& valid,
                              const std::string& elsewhere = "", const std::string& what = "unknown key")
{
    std::string s = what;
    const std::string near = closestMatch(key, valid);
    if (!near.empty() && near != key) {
        s += " (did you mean " + near + "?)";
    } else if (!elsewhere.empty()) {
        s += " (" + elsewhere + ")";
    } else {
        s += " (valid keys:";
        for (size_t i = 0; i < valid.size(); ++i) s += (i ? ", " : " ") + valid[i];
        s += ")";
    }
    return s;
}

std::vector<std::string> sectionKeys(const std::string& section)
{
    std::vector<std::string> keys;
    for (const Option& o : options()) {
        if (section == o.section) keys.push_back(o.key);
    }
    return keys;
}

// Where else a scalar key is valid ("it belongs in [packing]"), or "".
std::string otherSection(const std::string& key, const std::string& section)
{
    for (const Option& o : options()) {
        if (key == o.key && section != o.section) return std::string("it belongs in [") + o.section + "]";
    }
    return "";
}

// Which other types of a family have this key ("a key of ring, multihole").
std::string otherTypes(const std::vector<GeometryType>& family, const std::string& key, const std::string& noun)
{
    std::string list;
    for (const GeometryType& t : family) {
        if (findKey(t.keys, key)) list += (list.empty() ? "" : ", ") + std::string(t.name);
    }
    return list.empty() ? "" : "a key of " + noun + " " + list + " only";
}

std::string resolvePath(const std::string& file, const std::string& baseDir)
{
    fs::path p(file);
    if (p.is_relative()) p = fs::path(baseDir.empty() ? "." : baseDir) / p;
    std::error_code ec;
    fs::path abs = fs::absolute(p, ec);
    return (ec ? p : abs).lexically_normal().string();
}

/// Where the files a bed names (meshes) are looked for, and where they may lie: anywhere
/// for a bed file the user gave, only inside its folder for bed text that came stored in
/// a file from elsewhere (parseStoredBed()).
struct FileRule {
    std::string baseDir;
    bool confined = false;
};

/// @return true when @a file, symbolic links followed, lies inside the folder @a dir
bool insideFolder(const std::string& file, const std::string& dir)
{
    std::error_code ec;
    const fs::path f = fs::weakly_canonical(fs::path(file), ec);
    if (ec) return false;
    const fs::path d = fs::weakly_canonical(fs::path(dir.empty() ? "." : dir), ec);
    if (ec) return false;
    auto fi = f.begin();
    for (auto di = d.begin(); di != d.end(); ++di, ++fi) {
        if (di->empty()) continue; // a trailing separator
        if (fi == f.end() || *fi != *di) return false;
    }
    return fi != f.end();
}

// One [grid] / [feed] / [packing] / [analysis] section.
void readOptions(const toml::table& root, const std::string& section, BedDraft& d, Diagnostics& diag)
{
    const toml::node* node = root.get(section);
    int sectionLine = 0;
    if (node) {
        sectionLine = lineOf(*node);
        d.sectionLines[section] = sectionLine;
        if (!node->is_table()) {
            diag.add(sectionLine, bracket(section) + ": expected a table (a [" + section + "] header followed by key = value lines)");
            node = nullptr;
        }
    }
    if (node) {
        for (auto&& [k, v] : *node->as_table()) {
            const std::string key(k.str());
            const int line = keyLine(k, v);
            const Option* o = findOption(section, key);
            if (!o) {
                diag.add(line, keyMessage(bracket(section), key, "",
                                          unknownKeyProblem(key, sectionKeys(section), otherSection(key, section))));
                continue;
            }
            Value val;
            std::string expected;
            if (!readValue(v, o->type, o->unit, o->choices, val, expected)) {
                diag.add(line, keyMessage(bracket(section), key, nodeText(v), "expected " + expected, o->help));
                continue;
            }
            const std::string problem = checkValue(o->type, o->range, o->choices, val);
            if (!problem.empty()) {
                diag.add(line, keyMessage(bracket(section), key, nodeText(v), problem, o->help));
                continue;
            }
            o->set(d.bed, val);
            d.optionLines[o->name()] = line;
        }
    }
    for (const Option& o : options()) {
        if (section == o.section && o.required && !d.optionLines.count(o.name())) {
            diag.add(sectionLine, keyMessage(bracket(section), o.key, "", "missing (required)", o.help));
        }
    }
}

// The tubes = [ {x, y, diameter}, ... ] of a column.
bool readTubes(const toml::node& node, BedDraft& d, Diagnostics& diag, const char* help)
{
    const toml::array* arr = node.as_array();
    if (!arr) {
        diag.add(lineOf(node), keyMessage("[container]", "tubes", nodeText(node),
                                          "expected an array of inline tables { x = , y = , diameter = }", help));
        return false;
    }
    bool ok = true;
    std::vector<std::string> valid;
    for (const GeometryKey& k : tubeKeys()) valid.push_back(k.key);
    for (size_t i = 0; i < arr->size(); ++i) {
        const toml::node& elem = *arr->get(i);
        const std::string ctx = "[container] tubes " + std::to_string(i + 1);
        const toml::table* t = elem.as_table();
        if (!t) {
            diag.add(lineOf(elem), keyMessage("[container]", "tubes", nodeText(elem),
                     "tube " + std::to_string(i + 1) + ": expected an inline table { x = , y = , diameter = }", help));
            ok = false;
            continue;
        }
        std::map<std::string, double> values;
        for (auto&& [k, v] : *t) {
            const std::string key(k.str());
            const GeometryKey* gk = findKey(tubeKeys(), key);
            if (!gk) {
                diag.add(lineOf(elem), keyMessage(ctx, key, "", unknownKeyProblem(key, valid)));
                ok = false;
                continue;
            }
            Value val;
            std::string expected;
            std::string problem;
            if (!readValue(v, gk->type, gk->unit, {}, val, expected)) problem = "expected " + expected;
            else problem = checkValue(gk->type, gk->range, {}, val);
            if (!problem.empty()) {
                diag.add(lineOf(elem), keyMessage(ctx, key, nodeText(v), problem, gk->help));
                ok = false;
                continue;
            }
            values[key] = val.number;
        }
        for (const GeometryKey& gk : tubeKeys()) {
            if (values.count(gk.key)) continue;
            if (gk.required) {
                diag.add(lineOf(elem), keyMessage(ctx, gk.key, "", "missing (required)", gk.help));
                ok = false;
            }
            values[gk.key] = gk.def;
        }
        d.container.tubes.push_back({values["x"], values["y"], values["diameter"]});
        d.tubeLines.push_back(lineOf(elem));
    }
    return ok;
}

// The keys of one container type or pellet shape into @a spec. @return true when all valid.
bool readGeometryKeys(const toml::table& tbl, const GeometryType& type, const std::vector<GeometryType>& family,
                      const std::string& noun, const std::vector<std::string>& commonKeys,
                      const std::string& ctx, const FileRule& files, GeometrySpec& spec,
                      std::map<std::string, int>& lines, BedDraft* tubesOf, Diagnostics& diag)
{
    bool ok = true;
    std::vector<std::string> valid = commonKeys;
    for (const GeometryKey& k : type.keys) valid.push_back(k.key);
    for (auto&& [k, v] : tbl) {
        const std::string key(k.str());
        if (std::find(commonKeys.begin(), commonKeys.end(), key) != commonKeys.end()) continue;
        const int line = keyLine(k, v);
        const GeometryKey* gk = findKey(type.keys, key);
        if (!gk) {
            diag.add(line, keyMessage(ctx, key, "", unknownKeyProblem(key, valid, otherTypes(family, key, noun),
                                      "unknown key for " + noun + " " + quoteString(type.name))));
            ok = false;
            continue;
        }
        lines[key] = line;
        if (gk->type == ValueType::Tubes) {
            ok &= tubesOf && readTubes(v, *tubesOf, diag, gk->help);
            continue;
        }
        Value val;
        std::string expected, problem;
        if (!readValue(v, gk->type, gk->unit, gk->choices, val, expected)) problem = "expected " + expected;
        else problem = checkValue(gk->type, gk->range, gk->choices, val);
        if (!problem.empty()) {
            diag.add(line, keyMessage(ctx, key, nodeText(v), problem, gk->help));
            ok = false;
            continue;
        }
        if (gk->type == ValueType::Path) {
            spec.file = resolvePath(val.text, files.baseDir);
            if (files.confined && !insideFolder(spec.file, files.baseDir)) {
                diag.add(line, keyMessage(ctx, key, nodeText(v), "names a file outside " + files.baseDir +
                    ", the folder of the file this bed text came in; it is not opened (give the bed file yourself to use it)",
                    gk->help));
                ok = false;
            }
        } else if (gk->type == ValueType::Choice) {
            spec.texts[key] = val.text;
        } else spec.numbers[key] = gk->type == ValueType::Integer ? double(val.integer) : val.number;
    }
    for (const GeometryKey& gk : type.keys) {
        if (lines.count(gk.key)) continue;
        if (gk.required) {
            diag.add(lineOf(tbl), keyMessage(ctx, gk.key, "", "missing (required for " + noun + " " +
                                             quoteString(type.name) + ")", gk.help));
            ok = false;
        } else if (gk.type == ValueType::Number || gk.type == ValueType::Integer) {
            spec.numbers[gk.key] = gk.def;
        }
    }
    // A choice that sets a number key (unit -> unit_scale): one of the two, not both.
    for (const GeometryKey& gk : type.keys) {
        if (!gk.setsKey || !spec.texts.count(gk.key)) continue;
        const std::string& choice = spec.texts[gk.key];
        if (lines.count(gk.setsKey)) {
            diag.add(lines[gk.key], keyMessage(ctx, gk.key, quoteString(choice), std::string("give ") + gk.key +
                " or " + gk.setsKey + ", not both (" + gk.setsKey + " = " + shortNumber(spec.number(gk.setsKey)) +
                " at line " + std::to_string(lines[gk.setsKey]) + ")", gk.help));
            ok = false;
            continue;
        }
        const auto it = std::find(gk.choices.begin(), gk.choices.end(), choice);
        spec.numbers[gk.setsKey] = gk.choiceNumbers.at(size_t(it - gk.choices.begin()));
    }
    return ok;
}

// A "type" or "shape" key naming a member of @a family. @return the type, or nullptr.
const GeometryType* readTypeKey(const toml::table& tbl, const GeometryKey& key,
                                const std::vector<GeometryType>& family, const std::string& ctx, Diagnostics& diag)
{
    const toml::node* node = tbl.get(key.key);
    if (!node) {
        diag.add(lineOf(tbl), keyMessage(ctx, key.key, "", "missing (required): one of " + typeNames(family), key.help));
        return nullptr;
    }
    const int line = lineOf(*node);
    if (!node->is_string()) {
        diag.add(line, keyMessage(ctx, key.key, nodeText(*node), "expected a string: one of " + typeNames(family), key.help));
        return nullptr;
    }
    const std::string name = node->as_string()->get();
    const GeometryType* type = findType(family, name);
    if (!type) {
        std::vector<std::string> names;
        for (const GeometryType& t : family) names.push_back(t.name);
        const std::string near = closestMatch(name, names);
        diag.add(line, keyMessage(ctx, key.key, nodeText(*node), "expected one of " + typeNames(family) +
                                  (near.empty() ? "" : " (did you mean " + quoteString(near) + "?)"), key.help));
    }
    return type;
}

void readContainer(const toml::table& root, const FileRule& files, BedDraft& d, Diagnostics& diag)
{
    const toml::node* node = root.get("container");
    if (!node) {
        diag.add(0, keyMessage("[container]", "type", "", "missing: the bed needs a [container] section with "
                               "type = " + typeNames(containerTypes()), containerTypeKey().help));
        return;
    }
    d.containerLine = lineOf(*node);
    const toml::table* tbl = node->as_table();
    if (!tbl) {
        diag.add(d.containerLine, "[container]: expected a table (a [container] header followed by key = value lines)");
        return;
    }
    const GeometryType* type = readTypeKey(*tbl, containerTypeKey(), containerTypes(), "[container]", diag);
    if (!type) return;
    d.container.type = type->name;
    d.containerValid = readGeometryKeys(*tbl, *type, containerTypes(), "container type", {"type"}, "[container]",
                                        files, d.container, d.containerLines, &d, diag);
}

void readPellets(const toml::table& root, const FileRule& files, BedDraft& d, Diagnostics& diag)
{
    const toml::node* node = root.get("pellets");
    const GeometryKey& shapeKey = *findKey(pelletCommonKeys(), "shape");
    if (!node) {
        diag.add(0, keyMessage("[[pellets]]", "shape", "", "missing: the bed needs at least one [[pellets]] table "
                               "(one per pellet kind)", shapeKey.help));
        return;
    }
    const toml::array* arr = node->as_array();
    if (!arr || !arr->is_array_of_tables() || arr->empty()) {
        diag.add(lineOf(*node), "[pellets]: expected an array of tables: write each pellet kind as a [[pellets]] "
                                "table (double brackets), at least one");
        return;
    }
    d.pelletsValid = true;
    std::vector<std::string> common;
    for (const GeometryKey& k : pelletCommonKeys()) common.push_back(k.key);
    for (size_t i = 0; i < arr->size(); ++i) {
        const toml::table& tbl = *arr->get(i)->as_table();
        PelletDraft p;
        p.index = int(i + 1);
        p.line = lineOf(tbl);
        const std::string ctx = p.context();

        // name, count, fraction (shape is read with readTypeKey)
        for (const GeometryKey& gk : pelletCommonKeys()) {
            const toml::node* v = tbl.get(gk.key);
            if (!v || gk.type == ValueType::Choice) continue;
            p.lines[gk.key] = lineOf(*v);
            Value val;
            std::string expected, problem;
            if (!readValue(*v, gk.type, gk.unit, {}, val, expected)) problem = "expected " + expected;
            else problem = checkValue(gk.type, gk.range, {}, val);
            if (!problem.empty()) {
                diag.add(lineOf(*v), keyMessage(ctx, gk.key, nodeText(*v), problem, gk.help));
                continue;
            }
            if (std::string(gk.key) == "name") { p.name = val.text; p.nameGiven = true; }
            if (std::string(gk.key) == "count") { p.count = long(val.integer); p.hasCount = true; }
            if (std::string(gk.key) == "fraction") { p.fraction = val.number; p.hasFraction = true; }
        }
        if (p.nameGiven && p.name.empty()) {
            diag.add(p.lineOf("name"), keyMessage(ctx, "name", "\"\"", "expected a non-empty name",
                                                  findKey(pelletCommonKeys(), "name")->help));
        }
        // shape and its keys
        if (const GeometryType* type = readTypeKey(tbl, shapeKey, shapeTypes(), ctx, diag)) {
            p.spec.type = type->name;
            if (tbl.get("shape")) p.lines["shape"] = lineOf(*tbl.get("shape"));
            p.valid = readGeometryKeys(tbl, *type, shapeTypes(), "shape", common, ctx, files, p.spec, p.lines,
                                       nullptr, diag);
        } else {
            // Still report unknown keys of an entry whose shape is wrong.
            for (auto&& [k, v] : tbl) {
                const std::string key(k.str());
                if (std::find(common.begin(), common.end(), key) != common.end()) continue;
                bool known = false;
                for (const GeometryType& t : shapeTypes()) known |= findKey(t.keys, key) != nullptr;
                if (!known) diag.add(keyLine(k, v), keyMessage(ctx, key, "", "unknown key"));
            }
        }
        d.pellets.push_back(std::move(p));
    }
}

Value overrideValue(const std::string& raw, const Option& o, bool& parsed, std::string& problem)
{
    // The value is TOML ("0.3", "\"walk\"", "auto" for a bare word is taken as a string).
    Value val;
    std::string expected;
    parsed = false;
    toml::table tbl;
    try {
        tbl = toml::parse(std::string_view("v = " + raw), std::string_view("override"));
    } catch (const toml::parse_error&) {
        tbl = toml::table{};
        tbl.insert("v", raw);
    }
    if (!readValue(*tbl.get("v"), o.type, o.unit, o.choices, val, expected)) {
        problem = "expected " + expected;
        return val;
    }
    problem = checkValue(o.type, o.range, o.choices, val);
    parsed = problem.empty();
    return val;
}

std::string trim(const std::string& s)
{
    const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

} // namespace

double GeometrySpec::number(const std::string& key, double fallback) const
{
    auto it = numbers.find(key);
    return it != numbers.end() ? it->second : fallback;
}

std::string GeometrySpec::text(const std::string& key, const std::string& fallback) const
{
    auto it = texts.find(key);
    return it != texts.end() ? it->second : fallback;
}

const GeometrySpec& Bed::pelletSpec(size_t n) const
{
    static const GeometrySpec none;
    return n < pelletSpecs.size() ? pelletSpecs[n] : none;
}

namespace {

Bed parseBedText(const std::string& text, const std::string& sourceName, const FileRule& files)
{
    const std::string source = sourceName.empty() ? "<bed>" : sourceName;
    toml::table root;
    try {
        root = toml::parse(std::string_view(text), std::string_view(source));
    } catch (const toml::parse_error& e) {
        throw BedFileError(source + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error (column " +
                           std::to_string(e.source().begin.column) + "): " + std::string(e.description()));
    }

    Diagnostics diag(source);
    BedDraft d;
    d.bed.sourceText = text;

    // Top-level sections.
    for (auto&& [k, v] : root) {
        const std::string key(k.str());
        if (std::find(SECTIONS.begin(), SECTIONS.end(), key) != SECTIONS.end()) continue;
        diag.add(keyLine(k, v), keyMessage("[" + key + "]", "", "", "unknown section" +
                 std::string(closestMatch(key, SECTIONS).empty() ? "" : " (did you mean [" + closestMatch(key, SECTIONS) + "]?)") +
                 "; the sections are [grid], [container], [[pellets]], [feed], [packing] and [analysis]"));
    }
    for (const std::string& s : SCALAR_SECTIONS) readOptions(root, s, d, diag);
    d.voxelSizeValid = d.optionLines.count("grid.voxel_size") > 0;
    d.feedCountGiven = d.optionLines.count("feed.count") > 0;
    readContainer(root, files, d, diag);
    readPellets(root, files, d, diag);

    buildBed(d, diag);
    diag.throwIfAny();
    return d.bed;
}

} // namespace

Bed parseBed(const std::string& text, const std::string& sourceName, const std::string& baseDir)
{
    return parseBedText(text, sourceName, FileRule{baseDir, false});
}

Bed parseStoredBed(const std::string& text, const std::string& sourceName, const std::string& folder)
{
    return parseBedText(text, sourceName, FileRule{folder, true});
}

Bed loadBedFile(const std::string& path)
{
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw BedFileError(path + ": is a folder, not a bed file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw BedFileError(path + ": cannot open the bed file (missing or unreadable)");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw BedFileError(path + ": cannot read the bed file");
    fs::path dir = fs::path(path).parent_path();
    Bed bed = parseBed(text.str(), path, dir.empty() ? "." : dir.string());
    bed.sourcePath = path;
    return bed;
}

namespace {

/// One override "section.key=value", parsed and checked against its option.
struct ParsedOverride {
    const Option* option = nullptr;
    Value value;
    std::string name, raw; ///< "section.key" and the value as given
};

/// Parse @a overrides against the option table: the key (with a "did you mean"), the
/// value's type and range. With @a onlySection set, a key of another section is refused
/// with @a onlyWhy. Problems go to @a diag; @return the overrides that parsed.
std::vector<ParsedOverride> parseOverrides(const std::vector<std::string>& overrides, Diagnostics& diag,
                                           const std::string& onlySection = "", const std::string& onlyWhy = "")
{
    std::vector<std::string> names;
    for (const Option& o : options())
        if (onlySection.empty() || o.section == onlySection) names.push_back(o.name());
    std::vector<ParsedOverride> out;
    const std::string example = onlySection.empty() ? "packing.rebound_probability=0.3" : "analysis.rings=20";
    for (const std::string& text : overrides) {
        const std::string ctx = "override \"" + text + "\": ";
        const size_t eq = text.find('=');
        if (eq == std::string::npos) {
            diag.add(0, ctx + "expected section.key=value (e.g. " + example + ")");
            continue;
        }
        ParsedOverride p;
        p.name = trim(text.substr(0, eq));
        p.raw = trim(text.substr(eq + 1));
        const size_t dot = p.name.find('.');
        const std::string section = p.name.substr(0, dot), key = dot == std::string::npos ? "" : p.name.substr(dot + 1);
        p.option = findOption(section, key);
        if (p.option && !onlySection.empty() && section != onlySection) {
            diag.add(0, ctx + p.name + " is not an [" + onlySection + "] key: " + onlyWhy);
            continue;
        }
        if (!p.option) {
            const std::string near = closestMatch(p.name, names);
            std::string problem = "unknown key " + p.name;
            if (!near.empty()) problem += " (did you mean " + near + "?)";
            else if (onlySection.empty())
                problem += " (keys of [grid], [feed], [packing] and [analysis] can be overridden; `vdbpack params` lists them)";
            else problem += " (`vdbpack params " + onlySection + "` lists the keys)";
            diag.add(0, ctx + problem);
            continue;
        }
        if (p.raw.empty()) {
            diag.add(0, ctx + keyMessage(bracket(section), key, "", "missing value after '='", p.option->help));
            continue;
        }
        bool ok = false;
        std::string problem;
        p.value = overrideValue(p.raw, *p.option, ok, problem);
        if (!ok) {
            diag.add(0, ctx + keyMessage(bracket(section), key, p.raw, problem, p.option->help));
            continue;
        }
        out.push_back(std::move(p));
    }
    return out;
}

} // namespace

void applyOverrides(Bed& bed, const std::vector<std::string>& overrides)
{
    if (overrides.empty()) return;
    const std::string source = bed.sourcePath.empty() ? "<bed>" : bed.sourcePath;
    Diagnostics diag(source);
    BedDraft d = draftFromBed(bed);
    const std::vector<ParsedOverride> parsed = parseOverrides(overrides, diag);
    diag.throwIfAny();

    std::string applied;
    for (const ParsedOverride& p : parsed) {
        p.option->set(d.bed, p.value);
        if (p.name == "grid.voxel_size") d.voxelSizeValid = true;
        if (p.name == "feed.count") {
            d.feedCountGiven = true;
            // One kind with a count: the override is its count (0: no count limit).
            if (d.pellets.size() == 1 && d.pellets[0].hasCount) {
                PelletDraft& k = d.pellets[0];
                if (p.value.integer > 0) k.count = long(p.value.integer);
                else { k.hasCount = false; k.count = 0; k.hasFraction = true; k.fraction = 1; }
            }
        }
        applied += (applied.empty() ? "" : ", ") + p.name + "=" + p.raw;
    }

    // Re-validate the whole bed with the new values.
    Diagnostics after(source + " with " + applied);
    buildBed(d, after);
    after.throwIfAny();
    d.bed.sourcePath = bed.sourcePath;
    d.bed.sourceText = bed.sourceText;
    bed = std::move(d.bed);
}

void applyAnalysisOverrides(AnalysisParams& params, const std::vector<std::string>& overrides,
                            const std::string& source)
{
    if (overrides.empty()) return;
    Diagnostics diag(source);
    const std::vector<ParsedOverride> parsed =
        parseOverrides(overrides, diag, "analysis", "the analysis of a packed bed takes only [analysis] keys");
    diag.throwIfAny();
    Bed holder; // the option table reads and writes a Bed; only its [analysis] is used
    holder.analysis = params;
    for (const ParsedOverride& p : parsed) p.option->set(holder, p.value);
    params = holder.analysis;
}

} // namespace vdbpack
