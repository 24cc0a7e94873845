/// @file io/BedBuild.cpp
/// @brief Making the container and shapes of a bed, and every check that involves more
/// than one key (the single-key checks happen while reading, in BedFile.cpp).
#include "io/BedBuild.h"
#include "io/BedOptions.h"
#include "io/MemoryLimit.h"

#include <vdbpack/Error.h>
#include <vdbpack/packing/Packer.h>
#include <vdbpack/shape/AnalyticShapes.h>
#include <vdbpack/shape/MeshShape.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

namespace vdbpack::detail {

namespace {

constexpr int MIN_VOXELS_ACROSS = 8;       // a pellet's smallest width, in voxels
constexpr double MEMORY_SHARE = 0.75;      // of memoryLimit() a run may plan to use
constexpr double FRACTION_TOLERANCE = 1e-6;

std::string mm(double v) { return shortNumber(v) + " mm"; }

std::string gigabytes(double bytes)
{
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.1f GB", bytes / 1e9);
    return buf;
}

const char* helpOf(const std::vector<GeometryKey>& keys, const std::string& key)
{
    const GeometryKey* k = findKey(keys, key);
    return k ? k->help : "";
}

const char* shapeHelp(const std::string& shape, const std::string& key)
{
    const GeometryType* t = findType(shapeTypes(), shape);
    return t ? helpOf(t->keys, key) : "";
}

const char* optionHelp(const std::string& section, const std::string& key)
{
    const Option* o = findOption(section, key);
    return o ? o->help : "";
}

// Make a pellet shape from its spec with the constructor of its row of shapeTypes().
// Throws GeometryError / MeshError.
ShapePtr makeShape(const GeometrySpec& s, double meshSampleSize)
{
    const GeometryType* t = findType(shapeTypes(), s.type);
    if (!t || !t->makeShape) throw GeometryError("unknown pellet shape \"" + s.type + "\"");
    return t->makeShape(s, meshSampleSize);
}

// Make a container from its spec with the constructor of its row of containerTypes().
// Throws GeometryError / MeshError.
ContainerPtr makeContainer(const GeometrySpec& s, double meshSampleSize)
{
    const GeometryType* t = findType(containerTypes(), s.type);
    if (!t || !t->makeContainer) throw GeometryError("unknown container type \"" + s.type + "\"");
    return t->makeContainer(s, meshSampleSize);
}

// Tubes inside the column and not overlapping (else the constructor would refuse them).
bool checkTubes(const BedDraft& d, Diagnostics& diag)
{
    const GeometrySpec& s = d.container;
    const size_t before = diag.size();
    const GeometryType* type = findType(containerTypes(), s.type);
    if (s.type == "column") {
        const double R = 0.5 * s.number("inner_diameter");
        for (size_t i = 0; i < s.tubes.size(); ++i) {
            const Tube& t = s.tubes[i];
            const std::string tube = "tube " + std::to_string(i + 1) + " { x = " + shortNumber(t.x) +
                                     ", y = " + shortNumber(t.y) + ", diameter = " + shortNumber(t.diameter) + " }";
            const int line = i < d.tubeLines.size() ? d.tubeLines[i] : d.containerLine;
            const double reach = std::hypot(t.x, t.y) + 0.5 * t.diameter;
            if (reach >= R) {
                diag.add(line, keyMessage("[container]", "tubes", "", tube +
                    " reaches outside the column or touches its wall: its outer edge is " + mm(reach) +
                    " from the axis, the column's inner radius is " + mm(R),
                    helpOf(type->keys, "tubes")));
            }
            for (size_t j = 0; j < i; ++j) {
                const Tube& o = s.tubes[j];
                const double dist = std::hypot(t.x - o.x, t.y - o.y);
                if (dist <= 0.5 * (t.diameter + o.diameter)) {
                    diag.add(line, keyMessage("[container]", "tubes", "", tube +
                        " overlaps or touches tube " + std::to_string(j + 1) + ": centres " + mm(dist) +
                        " apart, not more than the sum of the radii (" + mm(0.5 * (t.diameter + o.diameter)) + ")",
                        helpOf(type->keys, "tubes")));
                }
            }
        }
    }
    return diag.size() == before;
}

// Walls and base at least one voxel thick, so the digital wall has no holes.
void checkWalls(const BedDraft& d, Diagnostics& diag)
{
    const GeometrySpec& s = d.container;
    const GeometryType* type = findType(containerTypes(), s.type);
    if (d.voxelSizeValid && type) {
        const double h = d.bed.voxelSize;
        for (const char* key : {"wall_thickness", "base_thickness"}) {
            auto it = s.numbers.find(key);
            if (it == s.numbers.end() || it->second >= h) continue;
            diag.add(d.containerLineOf(key), keyMessage("[container]", key, shortNumber(it->second),
                "thinner than one voxel (voxel_size = " + mm(h) + "): pellets could leak through the "
                "digital wall; use " + std::string(key) + " >= " + mm(h), helpOf(type->keys, key)));
        }
    }
}

// Holes inside the pellet and apart; mesh files present.
bool checkPelletGeometry(const PelletDraft& p, Diagnostics& diag)
{
    const GeometrySpec& s = p.spec;
    const size_t before = diag.size();
    auto add = [&](const std::string& key, const std::string& problem) {
        diag.add(p.lineOf(key), keyMessage(p.context(), key, shortNumber(s.number(key)), problem,
                                           shapeHelp(s.type, key)));
    };
    if (s.type == "ring" || s.type == "multihole") {
        const double d = s.number("diameter"), hd = s.number("hole_diameter");
        if (hd >= d) add("hole_diameter", "must be smaller than diameter (" + mm(d) + ")");
        else if (s.type == "multihole") {
            const int n = int(s.number("hole_count"));
            const double pr = s.number("pitch_radius");
            if (pr + 0.5 * hd >= 0.5 * d) {
                add("pitch_radius", "the holes reach outside the pellet: pitch_radius + hole_diameter / 2 = " +
                    mm(pr + 0.5 * hd) + " must be less than diameter / 2 = " + mm(0.5 * d));
            } else if (n >= 2 && 2.0 * pr * std::sin(M_PI / n) <= hd) {
                add("pitch_radius", "neighbouring holes touch or overlap: their centres are " +
                    mm(2.0 * pr * std::sin(M_PI / n)) + " apart, not more than hole_diameter (" + mm(hd) +
                    "); use pitch_radius > " + mm(0.5 * hd / std::sin(M_PI / n)));
            }
        }
    }
    if (s.type == "mesh") {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(s.file, ec)) {
            diag.add(p.lineOf("file"), keyMessage(p.context(), "file", quoteString(s.file),
                "mesh file not found (" + s.file + ")", shapeHelp(s.type, "file")));
        }
    }
    return diag.size() == before;
}

// Where a constructor's error belongs: the table, its keys and their lines.
struct Origin {
    std::string context;              // "[container]", "[pellets] 2"
    std::string typeKey;              // "type" or "shape"
    const GeometrySpec* spec;
    const GeometryType* type;
    const std::map<std::string, int>* lines;
    int line;                         // of the table
};

// @return the key of @a type named first in @a message (as a whole word), or "".
std::string keyNamedIn(const std::string& message, const GeometryType* type)
{
    if (!type) return "";
    auto isWord = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    std::string best;
    size_t bestPos = std::string::npos;
    for (const GeometryKey& k : type->keys) {
        const std::string key = k.key;
        for (size_t pos = message.find(key); pos != std::string::npos; pos = message.find(key, pos + 1)) {
            const bool startOk = pos == 0 || !isWord(message[pos - 1]);
            const bool endOk = pos + key.size() >= message.size() || !isWord(message[pos + key.size()]);
            if (startOk && endOk) {
                if (pos < bestPos) { bestPos = pos; best = key; }
                break;
            }
        }
    }
    return best;
}

// Rewrap a shape or container constructor's error with file, line and key: at the key
// the message names (e.g. "centre_radius"), else at the "file" key for a MeshError,
// else at the table's type key.
template <class Make>
auto guarded(Diagnostics& diag, const Origin& o, Make make) -> decltype(make())
{
    auto report = [&](const std::string& what, bool meshError) {
        std::string key = keyNamedIn(what, o.type);
        // A mesh's error names a key it suggests (close_holes) as well as those it is
        // about: it belongs to that key only when the file sets it, else to the file.
        if (meshError && !key.empty() && !o.lines->count(key)) key.clear();
        if (key.empty() && meshError) key = "file";
        auto it = key.empty() ? o.lines->end() : o.lines->find(key);
        const int line = it != o.lines->end() ? it->second : o.line;
        if (key.empty()) {
            diag.add(o.line, keyMessage(o.context, o.typeKey, quoteString(o.spec->type), what));
            return;
        }
        const GeometryKey* gk = findKey(o.type->keys, key);
        const std::string value = key == "file" ? quoteString(o.spec->file)
                                  : o.spec->numbers.count(key) ? shortNumber(o.spec->number(key)) : "";
        diag.add(line, keyMessage(o.context, key, value, what, gk ? gk->help : ""));
    };
    try {
        return make();
    } catch (const MeshError& e) {
        report(e.what(), true);
    } catch (const GeometryError& e) {
        report(e.what(), false);
    } catch (const std::exception& e) {
        report(std::string("cannot be made: ") + e.what(), false);
    }
    return nullptr;
}

// Counts or fractions, totals and the stop criterion.
void settlePopulation(BedDraft& d, Diagnostics& diag)
{
    std::vector<PelletDraft>& kinds = d.pellets;
    Population& pop = d.bed.population;
    const char* countHelp = helpOf(pelletCommonKeys(), "count");
    const char* fractionHelp = helpOf(pelletCommonKeys(), "fraction");

    bool anyCount = false, anyFraction = false;
    for (PelletDraft& p : kinds) {
        if (p.hasCount && p.hasFraction) {
            diag.add(p.lineOf("fraction"), keyMessage(p.context(), "fraction", shortNumber(p.fraction),
                "give count or fraction, not both (count = " + std::to_string(p.count) + ")", fractionHelp));
        }
        anyCount |= p.hasCount;
        anyFraction |= p.hasFraction;
    }
    if (kinds.size() == 1 && !anyCount && !anyFraction) {
        kinds[0].hasFraction = true; // a single kind is the whole feed
        kinds[0].fraction = 1.0;
        anyFraction = true;
    }

    if (anyCount) {
        // Count mode: every kind needs a count; the total is their sum.
        long total = 0;
        for (PelletDraft& p : kinds) {
            if (!p.hasCount) {
                if (!p.hasFraction) {
                    diag.add(p.line, keyMessage(p.context(), "count", "", "missing: the other kinds give counts, "
                        "so every kind needs a count (or give every kind a fraction)", countHelp));
                } else {
                    diag.add(p.lineOf("fraction"), keyMessage(p.context(), "fraction", shortNumber(p.fraction),
                        "kinds with counts and kinds with fractions cannot be mixed: give every kind a count, "
                        "or every kind a fraction", fractionHelp));
                }
            }
            total += p.hasCount ? p.count : 0;
        }
        if (d.feedCountGiven && pop.totalCount != total && pop.totalCount != 0) {
            diag.add(d.optionLine("feed.count"), keyMessage("[feed]", "count", std::to_string(pop.totalCount),
                "must equal the sum of the kinds' counts (" + std::to_string(total) + ") or be left out",
                optionHelp("feed", "count")));
        }
        pop.totalCount = total;
        for (PelletDraft& p : kinds) p.fraction = total > 0 && p.hasCount ? double(p.count) / double(total) : 0;
    } else {
        // Fraction mode: fractions sum to 1, [feed] says when to stop.
        double sum = 0;
        for (PelletDraft& p : kinds) {
            if (!p.hasFraction) {
                diag.add(p.line, keyMessage(p.context(), "fraction", "", "missing: with several kinds each needs "
                    "a count or a fraction", fractionHelp));
            }
            sum += p.fraction;
        }
        const bool allHave = std::all_of(kinds.begin(), kinds.end(), [](const PelletDraft& p) { return p.hasFraction; });
        if (allHave && std::abs(sum - 1.0) > FRACTION_TOLERANCE) {
            const PelletDraft& first = kinds.front();
            diag.add(first.lineOf("fraction"), keyMessage("[pellets]", "fraction", "",
                "the fractions of the " + std::to_string(kinds.size()) + " kinds sum to " + shortNumber(sum) +
                ", they must sum to 1 (within 1e-6)", fractionHelp));
        }
        if (pop.totalCount <= 0 && pop.fillHeight <= 0) {
            int line = d.sectionLines.count("feed") ? d.sectionLines.at("feed") : 0;
            diag.add(line, keyMessage("[feed]", "count / fill_height", "",
                "missing: the kinds give fractions (or nothing), so [feed] needs count > 0 or fill_height > 0 "
                "to say when feeding stops", optionHelp("feed", "count")));
        }
        for (PelletDraft& p : kinds) p.count = 0;
    }
}

void checkAgainstContainer(BedDraft& d, const std::vector<ShapePtr>& shapes, Diagnostics& diag)
{
    const Bed& b = d.bed;
    const Container& c = *b.container;
    const double h = b.voxelSize;
    const double gap = largestFreeGap(d.container, c);

    for (size_t i = 0; i < shapes.size(); ++i) {
        const PelletDraft& p = d.pellets[i];
        const double w = shapes[i]->minWidth();
        // A mesh whose size suggests another unit: said with either error below.
        std::string unit;
        if (const auto* mesh = dynamic_cast<const MeshShape*>(shapes[i].get()))
            if (const std::string hint = mesh->unitHint(); !hint.empty()) unit = "; " + hint;
        // Resolution: a pellet at least 8 voxels across.
        if (d.voxelSizeValid && w / h < MIN_VOXELS_ACROSS) {
            diag.add(d.optionLine("grid.voxel_size"), keyMessage("[grid]", "voxel_size", shortNumber(h),
                "too coarse for pellet kind " + std::to_string(p.index) + " (" + quoteString(p.name) +
                "): its smallest width " + mm(w) + " is only " + shortNumber(std::round(w / h * 10) / 10) +
                " voxels across, at least " + std::to_string(MIN_VOXELS_ACROSS) +
                " are needed; use voxel_size <= " + mm(w / MIN_VOXELS_ACROSS) + unit, optionHelp("grid", "voxel_size")));
        }
        // Fit: the smallest width must pass the largest free gap and the height.
        if (!(w < gap) || !(w < c.height())) {
            const bool byGap = !(w < gap);
            diag.add(p.line, keyMessage(p.context(), "shape", quoteString(p.spec.type),
                "the pellet does not fit the container: its smallest width " + mm(w) + " is not smaller than " +
                (byGap ? "the largest free gap of the container (" + mm(std::round(gap * 100) / 100) + " across)"
                       : "the container height (" + mm(c.height()) + ")") + unit));
        }
    }
    if (b.population.fillHeight > c.height()) {
        diag.add(d.optionLine("feed.fill_height"), keyMessage("[feed]", "fill_height", shortNumber(b.population.fillHeight),
            "higher than the container (height " + mm(c.height()) + ")", optionHelp("feed", "fill_height")));
    }
    if (b.analysis.height > c.height()) {
        diag.add(d.optionLine("analysis.height"), keyMessage("[analysis]", "height", shortNumber(b.analysis.height),
            "higher than the container (height " + mm(c.height()) + ")", optionHelp("analysis", "height")));
    }
    if (d.voxelSizeValid && b.analysis.rings >= 1 && c.innerRadius() / b.analysis.rings < h) {
        diag.add(d.optionLine("analysis.rings"), keyMessage("[analysis]", "rings", std::to_string(b.analysis.rings),
            "rings would be " + mm(c.innerRadius() / b.analysis.rings) + " wide, narrower than one voxel (" + mm(h) +
            "); use rings <= " + std::to_string(long(std::floor(c.innerRadius() / h))), optionHelp("analysis", "rings")));
    }
}

// @return false (and report at voxel_size) when @a need bytes exceed 75% of the memory
// the run may use (the physical memory, or its control group's limit).
bool checkMemory(const BedDraft& d, double need, Diagnostics& diag)
{
    const MemoryLimit limit = memoryLimit();
    const double have = limit.bytes, h = d.bed.voxelSize;
    if (!(have > 0) || need <= MEMORY_SHARE * have) return true;
    const double coarser = h * std::cbrt(need / (MEMORY_SHARE * have));
    diag.add(d.optionLine("grid.voxel_size"), keyMessage("[grid]", "voxel_size", shortNumber(h),
        "too fine: the grid would need about " + gigabytes(need) + " of memory, more than 75% of the " +
        gigabytes(have) + " of " + limit.what + " (" + gigabytes(MEMORY_SHARE * have) +
        "); use voxel_size >= about " + mm(std::ceil(coarser * 1000) / 1000), optionHelp("grid", "voxel_size")));
    return false;
}

// The level-set sample size for a mesh vessel: the voxel size, after a first memory
// check on the mesh's bounds (the level set at that size must not be built for a grid
// that cannot fit anyway). @return the size, 0 when the mesh cannot be read (the
// constructor then reports it), -1 when the grid is too large (reported).
double meshVesselSampleSize(const BedDraft& d, Diagnostics& diag)
{
    const double h = d.bed.voxelSize, wall = d.container.number("wall_thickness");
    try {
        const Bounds box = loadMesh(d.container.file, d.container.number("unit_scale", 1)).bounds();
        const Vec3d ext = box.max - box.min + Vec3d(2 * wall, 2 * wall, wall);
        return checkMemory(d, ext.x() / h * (ext.y() / h) * (ext.z() / h) / 8.0, diag) ? h : -1;
    } catch (const Error&) {
        return 0;
    }
}

} // namespace

void Diagnostics::add(int line, const std::string& message)
{
    mItems.emplace_back(line, message);
}

void Diagnostics::throwIfAny() const
{
    if (mItems.empty()) return;
    std::vector<std::pair<int, std::string>> items = mItems;
    std::stable_sort(items.begin(), items.end(), [](const auto& a, const auto& b) {
        const int la = a.first > 0 ? a.first : 1 << 30, lb = b.first > 0 ? b.first : 1 << 30;
        return la < lb;
    });
    std::string msg;
    for (const auto& [line, text] : items) {
        if (!msg.empty()) msg += "\n";
        msg += mSource + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + text;
    }
    throw BedFileError(msg);
}

std::string keyMessage(const std::string& context, const std::string& key, const std::string& value,
                       const std::string& problem, const std::string& help)
{
    std::string s = key.empty() ? context : context + " " + key;
    if (!value.empty()) s += " = " + value;
    s += ": " + problem;
    if (!help.empty()) s += " (" + key + ": " + help + ")";
    return s;
}

int PelletDraft::lineOf(const std::string& key) const
{
    auto it = lines.find(key);
    return it != lines.end() ? it->second : line;
}

int BedDraft::optionLine(const std::string& name) const
{
    auto it = optionLines.find(name);
    if (it != optionLines.end()) return it->second;
    auto sec = sectionLines.find(name.substr(0, name.find('.')));
    return sec != sectionLines.end() ? sec->second : 0;
}

int BedDraft::containerLineOf(const std::string& key) const
{
    auto it = containerLines.find(key);
    return it != containerLines.end() ? it->second : containerLine;
}

double largestFreeGap(const GeometrySpec& spec, const Container& container)
{
    if (spec.type == "box") return std::min(spec.number("size_x"), spec.number("size_y"));
    if (spec.type != "column") return 2.0 * container.innerRadius();
    const double R = 0.5 * spec.number("inner_diameter");
    if (spec.tubes.empty()) return 2.0 * R;

    // Clearance of a point: distance to the wall or the nearest tube (negative outside).
    auto clearance = [&](double x, double y) {
        double c = R - std::hypot(x, y);
        for (const Tube& t : spec.tubes) c = std::min(c, std::hypot(x - t.x, y - t.y) - 0.5 * t.diameter);
        return c;
    };
    // Grid search, then refine around the best point (clearance is 1-Lipschitz).
    double bestX = 0, bestY = 0, best = -1e300;
    auto search = [&](double cx, double cy, double half, int n) {
        const double step = 2.0 * half / n;
        double bx = cx, by = cy;
        for (int i = 0; i <= n; ++i) {
            for (int j = 0; j <= n; ++j) {
                const double x = cx - half + i * step, y = cy - half + j * step;
                const double c = clearance(x, y);
                if (c > best) { best = c; bx = x; by = y; }
            }
        }
        bestX = bx; bestY = by;
        return step;
    };
    double step = search(0, 0, R, 256);
    for (int round = 0; round < 3; ++round) step = search(bestX, bestY, 2.0 * step, 40);
    return 2.0 * std::max(best, 0.0);
}

void buildBed(BedDraft& d, Diagnostics& diag)
{
    Bed& b = d.bed;
    const double h = d.voxelSizeValid ? b.voxelSize : 0;

    // Container: cross-key checks, then the constructor (its errors rewrapped).
    b.container.reset();
    const Origin containerOrigin{"[container]", "type", &d.container, findType(containerTypes(), d.container.type),
                                 &d.containerLines, d.containerLine};
    if (d.containerValid) checkWalls(d, diag);
    if (d.containerValid && checkTubes(d, diag)) {
        // A mesh vessel's level set is sampled at the voxel size (when the grid fits in
        // memory at all; when the vessel refuses so fine a sampling, at its own choice).
        const double sample = d.container.type == "mesh" && h > 0 ? meshVesselSampleSize(d, diag) : 0;
        if (sample >= 0) {
            b.container = guarded(diag, containerOrigin, [&] {
                if (sample > 0) {
                    try {
                        return makeContainer(d.container, sample);
                    } catch (const GeometryError&) {
                    }
                }
                return makeContainer(d.container, 0);
            });
        }
        b.containerSpec = d.container;
    } else if (!d.containerValid && d.givenContainer) {
        b.container = d.givenContainer;
    }

    // Pellet kinds: names, geometry checks, shapes.
    std::vector<ShapePtr> shapes(d.pellets.size());
    bool shapesOk = d.pelletsValid && !d.pellets.empty();
    std::map<std::string, int> names;
    for (size_t i = 0; i < d.pellets.size(); ++i) {
        PelletDraft& p = d.pellets[i];
        if (!p.nameGiven) p.name = p.spec.type;
        auto [it, fresh] = names.emplace(p.name, p.index);
        if (!fresh) {
            diag.add(p.lineOf("name"), keyMessage(p.context(), "name", quoteString(p.name),
                "kind " + std::to_string(it->second) + " has this name too; give each kind a distinct name",
                helpOf(pelletCommonKeys(), "name")));
        }
        if (!p.valid && p.given) { shapes[i] = p.given; continue; }
        if (!p.valid || !checkPelletGeometry(p, diag)) { shapesOk = false; continue; }
        const Origin origin{p.context(), "shape", &p.spec, findType(shapeTypes(), p.spec.type), &p.lines, p.line};
        // Mesh pellets: made for the lattice (their poses may use a mesh resampled for it).
        shapes[i] = guarded(diag, origin, [&] { return makeShape(p.spec, h); });
        shapesOk &= shapes[i] != nullptr;
    }
    if (d.pelletsValid && !d.pellets.empty()) settlePopulation(d, diag);

    // Checks that need the container and every shape.
    if (b.container && shapesOk) {
        checkAgainstContainer(d, shapes, diag);
        b.population.kinds.clear();
        b.pelletSpecs.clear();
        for (size_t i = 0; i < d.pellets.size(); ++i) {
            const PelletDraft& p = d.pellets[i];
            b.population.kinds.push_back({p.name, shapes[i], p.count, p.fraction});
            b.pelletSpecs.push_back(p.spec);
        }
        if (diag.empty() && d.voxelSizeValid) {
            checkMemory(d, estimateMemoryBytes(b), diag);
        }
    }
}

BedDraft draftFromBed(const Bed& bed)
{
    BedDraft d;
    d.bed = bed;
    d.voxelSizeValid = bed.voxelSize > 0;
    d.feedCountGiven = bed.population.totalCount > 0;
    d.container = bed.containerSpec;
    d.containerValid = !bed.containerSpec.type.empty();
    if (!d.containerValid) d.givenContainer = bed.container;
    d.pelletsValid = true;
    for (size_t n = 0; n < bed.population.kinds.size(); ++n) {
        const PelletKind& k = bed.population.kinds[n];
        PelletDraft p;
        p.index = int(n + 1);
        p.name = k.name;
        p.nameGiven = true;
        p.spec = bed.pelletSpec(n);
        p.hasCount = k.count > 0;
        p.count = k.count;
        p.hasFraction = k.count <= 0;
        p.fraction = k.count > 0 ? 0 : k.fraction;
        p.valid = !p.spec.type.empty();
        if (!p.valid) p.given = k.shape;
        d.pellets.push_back(p);
    }
    return d;
}

} // namespace vdbpack::detail

namespace vdbpack {

std::vector<std::string> meshUnitWarnings(const Bed& bed)
{
    std::vector<std::string> out;
    for (size_t n = 0; n < bed.population.kinds.size(); ++n) {
        const PelletKind& k = bed.population.kinds[n];
        const auto* mesh = dynamic_cast<const MeshShape*>(k.shape.get());
        if (!mesh) continue;
        const std::string hint = mesh->unitHint();
        if (hint.empty()) continue;
        out.push_back((bed.sourcePath.empty() ? std::string("bed") : "bed file '" + bed.sourcePath + "'") +
                      ", [[pellets]] " + std::to_string(n + 1) + " (" + detail::quoteString(k.name) + "), mesh '" +
                      mesh->path() + "': " + hint);
    }
    return out;
}

} // namespace vdbpack
