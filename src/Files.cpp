/// @file Files.cpp
/// @brief File helpers. Atomic replacement: write "<name>.tmp-<pid>-<counter>" next to the target,
/// flush it to disk, then rename it over the target (rename is atomic within a folder).
#include <vdbpack/Files.h>

#include <vdbpack/Error.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace vdbpack {

namespace fs = std::filesystem;

namespace {

/// @return a temporary path in the folder of @a path, unique within the machine
///         (process id) and within the process (counter)
std::string temporaryPath(const std::string& path)
{
    static std::atomic<unsigned long> counter{0};
    return path + ".tmp-" + std::to_string(long(::getpid())) + "-" +
           std::to_string(counter.fetch_add(1));
}

std::string reason(int err) { return std::strerror(err); }

} // namespace

void writeAtomic(const std::string& path, const std::function<void(const std::string& tmpPath)>& writer)
{
    if (path.empty()) throw IoError("cannot write a file with an empty name");
    const std::string tmp = temporaryPath(path);
    try {
        writer(tmp);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec); // best effort: the original exception matters more
        throw;
    }

    // Flush the new contents to disk before the rename makes them visible, so that a
    // crash cannot leave an empty file under the final name.
    const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        const int err = errno;
        std::error_code ec;
        fs::remove(tmp, ec);
        throw IoError("cannot write " + path + ": the temporary file " + tmp +
                      " was not created (" + reason(err) + ")");
    }
    const bool synced = ::fsync(fd) == 0;
    const int syncErr = errno;
    ::close(fd);
    if (!synced) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw IoError("cannot write " + path + ": flushing " + tmp + " to disk failed (" + reason(syncErr) + ")");
    }

    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw IoError("cannot write " + path + ": renaming " + tmp + " failed (" + ec.message() + ")");
    }
}

void writeFileAtomic(const std::string& path, const std::string& text)
{
    writeAtomic(path, [&](const std::string& tmp) {
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f) throw IoError("cannot write " + path + ": " + reason(errno));
        errno = 0;
        const bool writeOk = text.empty() || std::fwrite(text.data(), 1, text.size(), f) == text.size();
        int err = errno;
        const bool closeOk = std::fclose(f) == 0;
        if (writeOk && !closeOk) err = errno;
        if (!writeOk || !closeOk)
            throw IoError("cannot write " + path + ": " + (err ? reason(err) : std::string("write failed")));
    });
}

std::string readFile(const std::string& path)
{
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw IoError("cannot read " + path + ": " + reason(errno));
    std::string text;
    char buffer[1 << 16];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    // fopen succeeds on a folder; reading it then fails here with EISDIR.
    const bool failed = std::ferror(f) != 0;
    const int err = errno;
    std::fclose(f);
    if (failed) throw IoError("cannot read " + path + ": " + (err ? reason(err) : std::string("read failed")));
    return text;
}

void forEachLine(const std::string& text, const std::function<void(std::string& line, size_t lineNo)>& fn)
{
    size_t pos = 0, lineNo = 0;
    while (pos < text.size()) {
        size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(pos, end - pos);
        pos = end + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        fn(line, ++lineNo);
    }
}

void checkOutputDirectory(const std::string& outDir)
{
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (ec) throw IoError("cannot create output folder '" + outDir + "': " + ec.message());
    if (!fs::is_directory(outDir)) throw IoError("output path '" + outDir + "' exists and is not a folder");
    if (::access(outDir.c_str(), W_OK) != 0)
        throw IoError("output folder '" + outDir + "' is not writable: " + std::string(std::strerror(errno)));
}

} // namespace vdbpack
