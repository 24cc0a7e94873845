/// @file io/VdbStructure.cpp
/// @brief checkVdbStructure(): a .vdb's header, metadata and grid descriptors against
/// the file's size, in OpenVDB's file format (format version 222 and later, OpenVDB 3
/// to 10; little-endian, as OpenVDB writes it on every platform we build on):
///
///     int64 magic 0x56444220, uint32 format version, uint32 library major, minor,
///     char has-grid-offsets, char[36] UUID,
///     file metadata: int32 count, then per entry string name, string type,
///                    uint32 size and that many bytes,
///     int32 grid count, then per grid (at the end offset of the previous one)
///         string name, string type, string instance parent,
///         int64 grid offset, block offset, end offset;
///     at the grid offset: uint32 compression, the grid metadata (as above), string
///     transform type (then the map's numbers, a fixed size).
///
/// A string is a uint32 length and that many bytes.
#include "io/VdbStructure.h"

#include <vdbpack/Error.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

namespace vdbpack::detail {

namespace {

constexpr int64_t VDB_MAGIC = 0x56444220;
constexpr uint32_t OLDEST_FORMAT = 222;
/// The metadata types OpenVDB reads by their size, not by the size in the file (a
/// mismatch would have it read the rest of the file out of step).
const std::map<std::string, uint32_t> FIXED_SIZES = {
    {"bool", 1},   {"int32", 4},  {"int64", 8},   {"float", 4},  {"double", 8},  {"vec2i", 8},
    {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12},  {"vec3s", 12}, {"vec3d", 24},  {"vec4i", 16},
    {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64},  {"mat4d", 128}};
/// Delayed-load metadata holds a mask byte and a size per leaf node of its grid: 16 M
/// leaves are 8.6 billion voxels, and 150 MB for OpenVDB to allocate.
constexpr uint32_t MAX_DELAYED_LOAD_LEAVES = 1u << 24;

class Scanner {
public:
    Scanner(const std::string& path, uint64_t size) : mPath(path), mSize(size), mIn(path, std::ios::binary) {}

    [[noreturn]] void fail(const std::string& what) const
    {
        throw IoError("cannot read " + mPath + ": not a readable OpenVDB file (" + what + " at byte " +
                      std::to_string(mPos) + " of " + std::to_string(mSize) + ")");
    }

    uint64_t pos() const { return mPos; }
    uint64_t left() const { return mSize - mPos; }

    void seek(uint64_t pos, const char* what)
    {
        if (pos > mSize) fail(std::string(what) + " " + std::to_string(pos) + " beyond the end of the file");
        mPos = pos;
        mIn.clear();
        mIn.seekg(std::streamoff(pos));
    }

    template <typename T>
    T get(const char* what)
    {
        if (left() < sizeof(T)) fail(std::string("the file ends inside the ") + what);
        char bytes[sizeof(T)];
        mIn.read(bytes, sizeof(T));
        if (!mIn) fail(std::string("cannot read the ") + what);
        mPos += sizeof(T);
        T v;
        std::memcpy(&v, bytes, sizeof(T));
        return v;
    }

    void skip(uint64_t n, const char* what)
    {
        if (n > left()) fail(std::string("a ") + what + " of " + std::to_string(n) + " bytes, more than the file has left");
        seek(mPos + n, what);
    }

    /// A string: its length must fit in what is left.
    void string(const char* what) { skip(get<uint32_t>(what), what); }

    /// Metadata: a count, then name, type and value of each entry.
    void metaMap(const char* what)
    {
        const int32_t count = get<int32_t>(what);
        // Each entry holds at least three 4-byte lengths.
        if (count < 0 || uint64_t(count) > left() / 12)
            fail(std::string("a ") + what + " count of " + std::to_string(count) + " entries, more than the file can hold");
        for (int32_t n = 0; n < count; ++n) {
            string("metadata name");
            const std::string type = text("metadata type name");
            const uint32_t size = get<uint32_t>("metadata value size");
            // OpenVDB reads a value of a known type by its type, whatever the size says.
            const auto fixed = FIXED_SIZES.find(type);
            if (fixed != FIXED_SIZES.end() && size != fixed->second)
                fail("a " + type + " metadata value of " + std::to_string(size) + " bytes, not " +
                     std::to_string(fixed->second));
            if (type == "bool") {
                // OpenVDB reads the byte into a bool: anything but 0 or 1 is no bool
                // (undefined behaviour where it is used; found by fuzz_vdb_header).
                const uint64_t at = mPos;
                const auto byte = get<unsigned char>("bool metadata value");
                if (byte > 1) fail("a bool metadata value " + std::to_string(byte) + ", not 0 or 1");
                seek(at, "metadata value");
            }
            if (type == "__delayedload" && size >= 4) {
                // It allocates per leaf node what the first number says.
                const uint64_t at = mPos;
                const uint32_t leaves = get<uint32_t>("delayed-load leaf count");
                if (leaves > MAX_DELAYED_LOAD_LEAVES)
                    fail("delayed-load metadata for " + std::to_string(leaves) + " leaf nodes, more than " +
                         std::to_string(MAX_DELAYED_LOAD_LEAVES));
                seek(at, "metadata value");
            }
            skip(size, "metadata value");
        }
    }

    /// A string read whole (type names: short).
    std::string text(const char* what)
    {
        const uint32_t n = get<uint32_t>(what);
        if (n > left() || n > 4096) fail(std::string("a ") + what + " of " + std::to_string(n) + " bytes");
        std::string t(n, '\0');
        mIn.read(t.data(), std::streamsize(n));
        if (!mIn) fail(std::string("cannot read the ") + what);
        mPos += n;
        return t;
    }

private:
    std::string mPath;
    uint64_t mSize;
    std::ifstream mIn;
    uint64_t mPos = 0;
};

} // namespace

void checkVdbStructure(const std::string& path)
{
    std::error_code ec;
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) throw IoError("cannot read " + path + ": " + ec.message());
    Scanner s(path, size);

    // File header.
    if (size < 8 || s.get<int64_t>("magic number") != VDB_MAGIC) {
        throw IoError("cannot read " + path + ": not an OpenVDB file (it does not start with OpenVDB's magic number)");
    }
    const uint32_t version = s.get<uint32_t>("file format version");
    if (version < OLDEST_FORMAT)
        s.fail("file format version " + std::to_string(version) + ", older than " + std::to_string(OLDEST_FORMAT) +
               " (OpenVDB 3), which vdbpack does not read");
    s.get<uint32_t>("library major version");
    s.get<uint32_t>("library minor version");
    if (s.get<char>("grid offsets flag") != 1)
        s.fail("a file without grid offsets (an OpenVDB stream), which vdbpack does not read");
    s.skip(36, "UUID");

    // File metadata, then the grids.
    s.metaMap("file metadata");
    const int32_t grids = s.get<int32_t>("grid count");
    // A descriptor holds three strings and three offsets: at least 36 bytes.
    if (grids < 0 || uint64_t(grids) > s.left() / 36)
        s.fail("a grid count of " + std::to_string(grids) + ", more than the file can hold");
    for (int32_t n = 0; n < grids; ++n) {
        s.string("grid name");
        s.string("grid type name");
        s.string("grid instance parent name");
        const uint64_t here = s.pos() + 24;
        const int64_t gridPos = s.get<int64_t>("grid offset");
        const int64_t blockPos = s.get<int64_t>("grid block offset");
        const int64_t endPos = s.get<int64_t>("grid end offset");
        if (gridPos < int64_t(here) || blockPos < gridPos || endPos < blockPos || uint64_t(endPos) > size)
            s.fail("grid " + std::to_string(n + 1) + "'s offsets " + std::to_string(gridPos) + ", " +
                   std::to_string(blockPos) + ", " + std::to_string(endPos) + " out of order or beyond the file");
        s.seek(uint64_t(gridPos), "grid offset");
        s.get<uint32_t>("grid compression flags");
        s.metaMap("grid metadata");
        s.string("transform type name");
        s.seek(uint64_t(endPos), "grid end offset");
    }
}

} // namespace vdbpack::detail
