/// @file io/AnalyzeVdb.cpp
/// @brief analyzeBed(): read a bed .vdb (ours or foreign), pick the solid grid, find the
/// column geometry and lattice, and measure it with measureSolidGrid() (which also draws
/// the pictures of the report).
#include <vdbpack/io/Analyze.h>

#include <vdbpack/BedVdbKeys.h>
#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/analysis/GridMeasure.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/VdbFile.h>
#include <vdbpack/shape/Shape.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

namespace fs = std::filesystem;

namespace vdbpack {

namespace {

/// The header of a .vdb as the analysis reads it: file metadata as text, the voxel_size
/// metadata as a number, and the grids' names and types (no trees).
struct VdbHeaderText {
    std::map<std::string, std::string> meta; ///< file metadata as text
    double voxelSizeMeta = 0;                ///< file metadata voxel_size (0: absent)
    std::vector<std::pair<std::string, std::string>> grids; ///< (name, value type)
    std::map<std::string, double> gridVoxelSizeMeta;         ///< grid metadata voxel_size_mm
};

/// @return true when all of @a text is a number, into @a v (metadataText() writes doubles
///         and floats with 17 digits, so a number reads back exactly)
bool parseNumber(const std::string& text, double& v)
{
    char* end = nullptr;
    v = std::strtod(text.c_str(), &end);
    return end != text.c_str() && *end == '\0';
}

VdbHeaderText readHeader(const std::string& path)
{
    const VdbHeader file = readVdbHeader(path);
    VdbHeaderText hdr;
    for (auto it = file.metadata->beginMeta(); it != file.metadata->endMeta(); ++it) {
        if (!it->second) continue;
        const std::string text = metadataText(*it->second);
        if (it->first == vdbkeys::VOXEL_SIZE && (!parseNumber(text, hdr.voxelSizeMeta) || !(hdr.voxelSizeMeta > 0)))
            throw AnalysisError(path + ": the file metadata voxel_size is not a positive number (" + text + ")");
        hdr.meta[it->first] = text;
    }
    for (const openvdb::GridBase::Ptr& g : file.grids) {
        hdr.grids.emplace_back(g->getName(), g->valueType());
        if (auto m = g->getMetadata<openvdb::DoubleMetadata>(vdbkeys::GRID_VOXEL_SIZE_MM))
            hdr.gridVoxelSizeMeta[g->getName()] = m->value();
    }
    return hdr;
}

bool measurableType(const std::string& type)
{
    return type == "int32" || type == "float" || type == "double" || type == "bool" || type == "mask";
}

/// The solid grid: the option, else pellet_id, else density, else the only measurable grid.
std::pair<std::string, std::string> chooseGrid(const std::string& path, const VdbHeaderText& hdr, const std::string& wanted)
{
    std::string list;
    for (const auto& [name, type] : hdr.grids) list += (list.empty() ? "" : ", ") + name + " (" + type + ")";
    if (list.empty()) list = "none";
    auto find = [&](const std::string& name) -> const std::pair<std::string, std::string>* {
        for (const auto& g : hdr.grids)
            if (g.first == name) return &g;
        return nullptr;
    };
    if (!wanted.empty()) {
        const auto* g = find(wanted);
        if (!g) throw AnalysisError(path + ": there is no grid \"" + wanted + "\" (grids: " + list + ")");
        if (!measurableType(g->second))
            throw AnalysisError(path + ": grid \"" + wanted + "\" has type " + g->second +
                                "; the solid must be an int32 (pellet ids), float/double (solid > 0.5), bool or mask grid");
        return *g;
    }
    if (const auto* g = find(vdbkeys::PELLET_ID); g && g->second == "int32") return *g;
    if (const auto* g = find(vdbkeys::DENSITY); g && (g->second == "float" || g->second == "double")) return *g;
    std::vector<std::pair<std::string, std::string>> candidates;
    for (const auto& g : hdr.grids)
        if (g.first != vdbkeys::CONTAINER && measurableType(g.second)) candidates.push_back(g);
    if (candidates.size() == 1) return candidates[0];
    if (candidates.empty())
        throw AnalysisError(path + ": not a bed: it holds no grid that can be the solid (grids: " + list +
                            "); expected pellet_id (int32 pellet ids), a float or double grid (solid where > 0.5, "
                            "e.g. density or a CT scan) or a bool/mask grid; container is never solid");
    std::string names;
    for (const auto& g : candidates) names += (names.empty() ? "" : ", ") + g.first;
    throw AnalysisError(path + ": several grids could be the solid (" + names + "): choose one with --grid NAME");
}

/// Lattice of the solid grid in mm: voxel edge and centre offset; checks the transform.
void latticeFromTransform(const std::string& path, const openvdb::GridBase& grid, const VdbHeaderText& hdr,
                          double optionVoxelSize, BedGeometry& g, std::vector<std::string>& notes)
{
    const openvdb::math::Transform& xf = grid.transform();
    const std::string what = path + ": grid \"" + grid.getName() + "\"";
    if (!xf.isLinear()) throw AnalysisError(what + " has a non-linear (frustum) transform; the analysis needs cubic voxels");
    const openvdb::Vec3d w0 = xf.indexToWorld(openvdb::Vec3d(0, 0, 0));
    const openvdb::Vec3d e[3] = {xf.indexToWorld(openvdb::Vec3d(1, 0, 0)) - w0, xf.indexToWorld(openvdb::Vec3d(0, 1, 0)) - w0,
                                 xf.indexToWorld(openvdb::Vec3d(0, 0, 1)) - w0};
    const double ht = e[0].length();
    for (int a = 0; a < 3; ++a) {
        if (std::abs(e[a].length() - ht) > VOXEL_SIZE_TOLERANCE * ht)
            throw AnalysisError(what + " has non-uniform voxels (" + formatNumber(e[0].length()) + " x " +
                                formatNumber(e[1].length()) + " x " + formatNumber(e[2].length()) +
                                "); the analysis needs cubic voxels");
        for (int b = 0; b < 3; ++b)
            if (a != b && std::abs(e[a][b]) > VOXEL_SIZE_TOLERANCE * ht)
                throw AnalysisError(what + " has a rotated or sheared transform; the analysis needs the grid's axes "
                                    "along x, y and z (z up)");
    }
    double metaH = hdr.voxelSizeMeta;
    if (!(metaH > 0)) {
        auto it = hdr.gridVoxelSizeMeta.find(grid.getName());
        if (it != hdr.gridVoxelSizeMeta.end()) metaH = it->second;
    }
    double scale = 1; // mm per world unit of the transform
    if (metaH > 0) {
        if (std::abs(metaH - ht) > VOXEL_SIZE_TOLERANCE * ht)
            throw AnalysisError(what + ": the metadata voxel_size " + formatNumber(metaH) +
                                " mm differs from the voxel size " + formatNumber(ht) + " of the grid's transform");
        if (optionVoxelSize > 0 && std::abs(optionVoxelSize - metaH) > VOXEL_SIZE_TOLERANCE * metaH)
            throw AnalysisError(path + ": the file gives the voxel size " + formatNumber(metaH) + " mm; --voxel-size " +
                                formatNumber(optionVoxelSize) + " is only for files without voxel_size metadata");
    } else if (optionVoxelSize > 0) {
        scale = optionVoxelSize / ht;
        notes.push_back("voxel size " + formatNumber(optionVoxelSize) + " mm from the options (the file has no voxel_size)");
    } else {
        notes.push_back("the file has no voxel_size metadata: the grid's transform is taken to be in mm (voxel size " +
                        formatNumber(ht) + " mm)");
    }
    g.voxelSize = ht * scale;
    g.centreOffset = Vec3d(w0[0] / ht, w0[1] / ht, w0[2] / ht);
}

double metaNumberKey(const std::string& path, const VdbHeaderText& hdr, const char* key, bool& present)
{
    auto it = hdr.meta.find(key);
    present = it != hdr.meta.end();
    if (!present) return 0;
    double v = 0;
    if (!parseNumber(it->second, v) || !std::isfinite(v))
        throw AnalysisError(path + ": the metadata " + key + " is not a number (\"" + it->second + "\")");
    return v;
}

/// The bed file stored in the metadata, parsed (null when absent or unreadable).
std::unique_ptr<Bed> storedBed(const std::string& path, const VdbHeaderText& hdr, std::string* problem)
{
    for (const char* key : {vdbkeys::EFFECTIVE_BED, vdbkeys::BED_FILE}) {
        auto it = hdr.meta.find(key);
        if (it == hdr.meta.end() || it->second.empty()) continue;
        try {
            const std::string dir = fs::path(path).parent_path().string();
            // Bed text from a file that may come from elsewhere: it opens no mesh file
            // outside that file's folder unless the user names the bed file (--bed).
            return std::make_unique<Bed>(parseStoredBed(it->second, path + " [" + key + "]", dir.empty() ? "." : dir));
        } catch (const Error& e) {
            if (problem) *problem = std::string("the bed file stored in the metadata (") + key + ") cannot be read: " + e.what();
            return nullptr;
        }
    }
    return nullptr;
}

/// Column geometry from the options and the file metadata.
void geometryFromFile(const std::string& path, const VdbHeaderText& hdr, const GeometryOptions& opt, BedGeometry& g,
                      std::string& source, std::vector<std::string>& notes)
{
    std::vector<std::string> parts;
    bool present = false;
    auto kind = hdr.meta.find(vdbkeys::CONTAINER_KIND);
    if (opt.columnDiameter > 0) {
        g.innerRadius = 0.5 * opt.columnDiameter;
        parts.push_back("diameter from --column-diameter");
    } else {
        if (kind != hdr.meta.end() && kind->second != "column")
            throw AnalysisError(path + ": the container is a " + kind->second + " (" +
                                (hdr.meta.count(vdbkeys::CONTAINER_TEXT) ? hdr.meta.at(vdbkeys::CONTAINER_TEXT) : std::string("?")) +
                                "); the analysis measures cylindrical columns: give --column-diameter MM to measure "
                                "the cylinder of that diameter about the axis x = y = 0");
        g.innerRadius = metaNumberKey(path, hdr, vdbkeys::CONTAINER_INNER_RADIUS_MM, present);
        if (!present)
            throw AnalysisError(path + ": no column geometry: the metadata container_inner_radius_mm is missing; give "
                                "the column with --column-diameter MM (and --tubes x,y,d;... if it has internal tubes)");
        parts.push_back("diameter from metadata container_inner_radius_mm");
    }
    if (opt.columnHeight > 0) {
        g.height = opt.columnHeight;
        parts.push_back("height from --column-height");
    } else {
        g.height = metaNumberKey(path, hdr, vdbkeys::CONTAINER_HEIGHT_MM, present);
        if (present) parts.push_back("height from metadata container_height_mm");
        else notes.push_back("column height unknown: the packing height is not checked against it");
    }
    if (opt.tubes) {
        g.tubes = *opt.tubes;
        parts.push_back("tubes from --tubes");
    } else if (auto it = hdr.meta.find(vdbkeys::CONTAINER_TUBES); it != hdr.meta.end()) {
        try {
            const nlohmann::json j = nlohmann::json::parse(it->second);
            for (const auto& t : j) g.tubes.push_back(Tube{t.at("x").get<double>(), t.at("y").get<double>(), t.at("diameter").get<double>()});
        } catch (const std::exception& e) {
            throw AnalysisError(path + ": the metadata container_tubes is not a JSON list of {\"x\", \"y\", \"diameter\"} (" +
                                e.what() + ")");
        }
        parts.push_back("tubes from metadata container_tubes");
    }
    source.clear();
    for (const std::string& p : parts) source += (source.empty() ? "" : "; ") + p;
}

std::string gridTypeRule(const std::string& name, const std::string& type)
{
    if (type == "int32") return name + " (int32): active voxels with value > 0, the value is the pellet id";
    if (type == "float" || type == "double") return name + " (" + type + "): active voxels with value > 0.5";
    return name + " (" + type + "): active voxels that are on";
}

} // namespace

VoidageResult analyzeBed(const std::string& path, const AnalysisParams& params, const AnalyzeOptions& opt)
{
    initOpenVdb();
    const auto start = std::chrono::steady_clock::now();
    const VdbHeaderText hdr = readHeader(path);
    const auto [gridName, gridType] = chooseGrid(path, hdr, opt.gridName);

    // The solid grid (and the container grid for the pictures).
    openvdb::GridBase::Ptr grid;
    openvdb::BoolGrid::Ptr container;
    const bool wantContainer = opt.images && gridName != vdbkeys::CONTAINER &&
                               std::any_of(hdr.grids.begin(), hdr.grids.end(), [](const auto& g) {
                                   return g.first == vdbkeys::CONTAINER && g.second == "bool";
                               });
    grid = readVdbGrid(path, gridName);
    if (wantContainer) container = openvdb::gridPtrCast<openvdb::BoolGrid>(readVdbGrid(path, vdbkeys::CONTAINER));

    // Lattice and column.
    BedGeometry g;
    std::vector<std::string> notes;
    latticeFromTransform(path, *grid, hdr, opt.geometry.voxelSize, g, notes);
    std::string geometrySource;
    geometryFromFile(path, hdr, opt.geometry, g, geometrySource, notes);

    // The bed file (--bed, else the one stored in the metadata): the pellet shapes.
    std::string problem;
    std::unique_ptr<Bed> loaded;
    if (!opt.bed && !opt.bedFile.empty()) loaded = std::make_unique<Bed>(loadBedFile(opt.bedFile));
    else if (!opt.bed) loaded = storedBed(path, hdr, &problem);
    const Bed* bed = opt.bed ? opt.bed : loaded.get();
    if (!problem.empty()) notes.push_back(problem);
    std::vector<PelletKindShape> kinds;
    if (bed)
        for (const PelletKind& k : bed->population.kinds) kinds.push_back({k.name, k.shape});

    // Pellet diameters: options, metadata, or the bed file's largest pellet kind.
    const PelletKind* largest = bed ? bed->population.largestKind() : nullptr;
    bool present = false;
    if (opt.geometry.dpv > 0) {
        g.dpv = opt.geometry.dpv;
    } else {
        g.dpv = metaNumberKey(path, hdr, vdbkeys::PELLET_DIAMETER_DPV_MM, present);
        if (!present && largest) g.dpv = largest->shape->dpv();
    }
    if (opt.geometry.dps > 0) {
        g.dps = opt.geometry.dps;
    } else {
        g.dps = metaNumberKey(path, hdr, vdbkeys::PELLET_DIAMETER_DPS_MM, present);
        if (!present && largest) g.dps = largest->shape->dps();
    }
    if (bed && bed->population.kinds.size() > 1)
        notes.push_back("several pellet kinds: lengths are in d_pv and d_ps of the largest kind (" + largest->name + ")");
    if (!(g.dpv > 0)) notes.push_back("pellet diameter d_pv unknown: positions are given in mm only");
    if (!(g.dps > 0)) notes.push_back("surface-volume diameter d_ps unknown");

    // Poses for the orientations: the option, else pellets.csv next to the file.
    const bool ids = gridType == "int32";
    std::vector<PelletRecord> poses;
    std::string posesPath = opt.pelletsCsv;
    if (posesPath.empty()) {
        const fs::path sibling = fs::path(path).parent_path() / "pellets.csv";
        std::error_code ec;
        if (ids && fs::exists(sibling, ec)) posesPath = sibling.string();
    }
    if (!posesPath.empty()) poses = readPoseTable(posesPath).pellets;
    const std::vector<PelletRecord>* posesPtr = posesPath.empty() ? nullptr : &poses;

    GridMeasureInput in;
    in.what = path;
    in.geometry = g;
    in.params = params;
    in.poses = posesPtr;
    in.kinds = kinds.empty() ? nullptr : &kinds;
    in.orientationBins = opt.orientationBins;
    in.images = opt.images;
    in.container = container;
    VoidageResult res = measureSolidGrid(grid, gridType, in);

    res.source = path;
    res.solidGrid = gridTypeRule(gridName, gridType);
    res.geometrySource = geometrySource;
    res.pelletsSource = posesPath;
    if (posesPtr && res.contacts.available) {
        const long inGrid = res.contacts.pellets + res.contacts.pelletsAbove;
        if (long(poses.size()) != inGrid)
            notes.push_back(posesPath + " lists " + std::to_string(poses.size()) + " pellets but the grid holds " +
                            std::to_string(inGrid));
    }
    res.notes.insert(res.notes.begin(), notes.begin(), notes.end());
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - res.imageSeconds;
    return res;
}

std::optional<AnalysisParams> storedAnalysisParams(const std::string& path)
{
    initOpenVdb();
    const VdbHeaderText hdr = readHeader(path);
    std::unique_ptr<Bed> bed = storedBed(path, hdr, nullptr);
    if (!bed) return std::nullopt;
    return bed->analysis;
}

} // namespace vdbpack
