/// @file io/VdbFile.cpp
/// @brief Writing and reading the bed .vdb (layout and metadata: docs/vdb-format.md).
#include <vdbpack/BedVdbKeys.h>
#include <vdbpack/io/VdbFile.h>

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/Version.h>
#include <vdbpack/Files.h>

#include "io/VdbStructure.h"

#include <openvdb/io/File.h>

#include <tbb/parallel_invoke.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <type_traits>

namespace vdbpack {

namespace {

/// openvdb::io::File's writer on a stream of ours: the same bytes (a seekable archive,
/// with grid offsets), and the stream's state is ours to check.
class CheckedArchive final : public openvdb::io::Archive {
public:
    void writeTo(std::ostream& os, const openvdb::GridCPtrVec& grids, const openvdb::MetaMap& meta) const
    {
        Archive::write(os, grids, /*seekable=*/true, meta);
    }
};

using vdbkeys::CONTAINER;
using vdbkeys::DENSITY;
using vdbkeys::PELLET_ID;
/// File metadata keys the writer always sets itself (map entries of these names are ignored).
using vdbkeys::VOXEL_SIZE;
using vdbkeys::VERSION;
/// Per-grid metadata copied onto each grid, so a grid extracted from the file keeps them.
using vdbkeys::GRID_VERSION;
using vdbkeys::GRID_VOXEL_SIZE_MM;

/// @return a shallow copy of @a grid (sharing its tree) named @a name, with the per-grid
///         vdbpack metadata; the caller's grid is left untouched
template <typename GridT>
openvdb::GridBase::Ptr gridForWriting(const typename GridT::Ptr& grid, const char* name, double h)
{
    auto copy = grid->copy();
    copy->setName(name);
    copy->insertMeta(GRID_VOXEL_SIZE_MM, openvdb::DoubleMetadata(h));
    copy->insertMeta(GRID_VERSION, openvdb::StringMetadata(version()));
    return copy;
}

/// Check that a grid's transform has one voxel edge on all three axes; @return the edge
double uniformVoxelSize(const std::string& path, const openvdb::GridBase& grid)
{
    const openvdb::Vec3d vs = grid.voxelSize();
    const double h = vs[0];
    const double tol = VOXEL_SIZE_TOLERANCE * std::abs(h);
    if (!grid.transform().isLinear() || !grid.hasUniformVoxels() || std::abs(vs[1] - h) > tol ||
        std::abs(vs[2] - h) > tol || !(h > 0)) {
        throw IoError("cannot read " + path + ": grid \"" + grid.getName() + "\" has non-uniform voxels (voxel size " +
                      formatNumber(vs[0], 17) + " x " + formatNumber(vs[1], 17) + " x " + formatNumber(vs[2], 17) +
                      "); vdbpack grids have cubic voxels");
    }
    return h;
}

/// Grid @a name of @a path as a GridT.
template <typename GridT>
typename GridT::Ptr readTypedGrid(const std::string& path, const char* name)
{
    openvdb::GridBase::Ptr base = readVdbGrid(path, name);
    auto grid = openvdb::gridPtrCast<GridT>(base);
    if (!grid)
        throw IoError("cannot read " + path + ": grid \"" + name + "\" has type " + base->valueType() +
                      ", expected " + openvdb::typeNameAsString<typename GridT::ValueType>());
    return grid;
}

/// Run @a f, turning OpenVDB and standard exceptions into IoError naming @a path.
template <typename F>
void withIoErrors(const std::string& path, F&& f)
{
    try {
        f();
    } catch (const Error&) {
        throw;
    } catch (const openvdb::Exception& e) {
        throw IoError("cannot read " + path + ": not a readable OpenVDB file (" + e.what() + ")");
    } catch (const std::exception& e) {
        throw IoError("cannot read " + path + ": " + e.what());
    }
}

} // namespace

std::string metadataText(const openvdb::Metadata& meta)
{
    if (auto* s = dynamic_cast<const openvdb::StringMetadata*>(&meta)) return s->value();
    if (auto* d = dynamic_cast<const openvdb::DoubleMetadata*>(&meta)) return formatNumber(d->value(), 17);
    if (auto* f = dynamic_cast<const openvdb::FloatMetadata*>(&meta)) return formatNumber(f->value(), 17);
    if (auto* b = dynamic_cast<const openvdb::BoolMetadata*>(&meta)) return b->value() ? "true" : "false";
    return meta.str(); // integers, vectors, ...
}

const openvdb::GridBase* VdbHeader::grid(const std::string& name) const
{
    for (const openvdb::GridBase::Ptr& g : grids)
        if (g && g->getName() == name) return g.get();
    return nullptr;
}

VdbHeader readVdbHeader(const std::string& path)
{
    initOpenVdb();
    // A readable regular file first, for a message better than OpenVDB's.
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw IoError("cannot read " + path + ": no such file");
    if (std::filesystem::is_directory(path, ec)) throw IoError("cannot read " + path + ": it is a folder, not a .vdb file");
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        std::fclose(f);
    } else {
        throw IoError("cannot read " + path + ": " + std::strerror(errno));
    }
    detail::checkVdbStructure(path); // lengths and counts OpenVDB would trust
    VdbHeader hdr;
    withIoErrors(path, [&] {
        openvdb::io::File file(path);
        file.open(/*delayLoad=*/false);
        hdr.metadata = file.getMetadata();
        openvdb::GridPtrVecPtr grids = file.readAllGridMetadata();
        if (grids) hdr.grids.assign(grids->begin(), grids->end());
        file.close();
    });
    if (!hdr.metadata) hdr.metadata = std::make_shared<openvdb::MetaMap>();
    return hdr;
}

openvdb::GridBase::Ptr readVdbGrid(const std::string& path, const std::string& name)
{
    initOpenVdb();
    detail::checkVdbStructure(path);
    openvdb::GridBase::Ptr grid;
    withIoErrors(path, [&] {
        openvdb::io::File file(path);
        file.open(/*delayLoad=*/false);
        grid = file.readGrid(name);
        file.close();
    });
    return grid;
}

void writeBedVdb(const std::string& path, const BedVdb& bed)
{
    initOpenVdb();
    if (!(bed.voxelSize > 0) || !std::isfinite(bed.voxelSize))
        throw IoError("cannot write " + path + ": the voxel size must be a positive number of mm, got " +
                      formatNumber(bed.voxelSize, 17));

    // Grids under their canonical names (shallow copies: the trees are shared, not copied).
    openvdb::GridCPtrVec grids;
    if (bed.pelletId) grids.push_back(gridForWriting<openvdb::Int32Grid>(bed.pelletId, PELLET_ID, bed.voxelSize));
    if (bed.container) grids.push_back(gridForWriting<openvdb::BoolGrid>(bed.container, CONTAINER, bed.voxelSize));
    if (bed.density) grids.push_back(gridForWriting<openvdb::FloatGrid>(bed.density, DENSITY, bed.voxelSize));

    // File metadata: the caller's text entries, then the entries the writer owns.
    openvdb::MetaMap meta;
    for (const auto& [key, value] : bed.metadata) {
        if (key == VOXEL_SIZE || key == VERSION || key.empty()) continue;
        meta.insertMeta(key, openvdb::StringMetadata(value));
    }
    meta.insertMeta(VOXEL_SIZE, openvdb::DoubleMetadata(bed.voxelSize));
    meta.insertMeta(VERSION, openvdb::StringMetadata(version()));

    writeAtomic(path, [&](const std::string& tmp) {
        // Our own stream, checked once written: openvdb::io::File::write() ignores a failed
        // write (a full disk) and would leave a cut-short file for the rename.
        std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
        if (!os) throw IoError("cannot write " + path + ": " + std::strerror(errno));
        try {
            CheckedArchive().writeTo(os, grids, meta);
        } catch (const openvdb::Exception& e) {
            throw IoError("cannot write " + path + ": " + e.what());
        } catch (const std::ios_base::failure& e) {
            throw IoError("cannot write " + path + ": " + e.what());
        }
        errno = 0;
        os.flush();
        os.close();
        if (!os) throw IoError("cannot write " + path + ": " + (errno ? std::strerror(errno) : "the write failed"));
    });
}

BedVdb readBedVdb(const std::string& path)
{
    // Header, file metadata and the names of the grids.
    const VdbHeader hdr = readVdbHeader(path);
    BedVdb bed;
    const openvdb::MetaMap::Ptr& meta = hdr.metadata;
    const bool has[3] = {hdr.grid(PELLET_ID) != nullptr, hdr.grid(CONTAINER) != nullptr, hdr.grid(DENSITY) != nullptr};

    // The grids in parallel; errors are rethrown in grid order, so the message does
    // not depend on the threads.
    std::exception_ptr errors[3];
    auto read = [&](int n, auto& target, const char* name) {
        using GridT = typename std::decay_t<decltype(target)>::element_type;
        if (!has[n]) return;
        try {
            target = readTypedGrid<GridT>(path, name);
        } catch (...) {
            errors[n] = std::current_exception();
        }
    };
    tbb::parallel_invoke([&] { read(0, bed.pelletId, PELLET_ID); }, [&] { read(1, bed.container, CONTAINER); },
                         [&] { read(2, bed.density, DENSITY); });
    for (const auto& e : errors)
        if (e) std::rethrow_exception(e);

    if (!bed.pelletId && !bed.container && !bed.density)
        throw IoError("cannot read " + path + ": the file holds none of the grids pellet_id, container, density");

    // One cubic voxel size for every grid.
    double h = 0;
    std::string hGrid;
    for (const openvdb::GridBase* g : {static_cast<const openvdb::GridBase*>(bed.pelletId.get()),
                                       static_cast<const openvdb::GridBase*>(bed.container.get()),
                                       static_cast<const openvdb::GridBase*>(bed.density.get())}) {
        if (!g) continue;
        const double gh = uniformVoxelSize(path, *g);
        if (hGrid.empty()) {
            h = gh;
            hGrid = g->getName();
        } else if (std::abs(gh - h) > VOXEL_SIZE_TOLERANCE * h) {
            throw IoError("cannot read " + path + ": grid \"" + g->getName() + "\" has voxel size " +
                          formatNumber(gh, 17) + " but grid \"" + hGrid + "\" has " + formatNumber(h, 17));
        }
    }
    bed.voxelSize = h;

    // File metadata: voxel_size into bed.voxelSize (checked against the grids), the rest as text.
    if (meta) {
        for (auto it = meta->beginMeta(); it != meta->endMeta(); ++it) {
            if (!it->second) continue;
            if (it->first == VOXEL_SIZE) {
                const auto* d = dynamic_cast<const openvdb::DoubleMetadata*>(it->second.get());
                if (!d)
                    throw IoError("cannot read " + path + ": metadata voxel_size has type " +
                                  it->second->typeName() + ", expected double");
                if (std::abs(d->value() - h) > VOXEL_SIZE_TOLERANCE * h)
                    throw IoError("cannot read " + path + ": metadata voxel_size " + formatNumber(d->value(), 17) +
                                  " differs from the voxel size " + formatNumber(h, 17) + " of the grids");
                bed.voxelSize = d->value();
                continue;
            }
            bed.metadata[it->first] = metadataText(*it->second);
        }
    }
    return bed;
}

} // namespace vdbpack
