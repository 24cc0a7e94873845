#include "io/MemoryLimit.h"

#include <unistd.h>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace vdbpack {
namespace {

std::string readText(const std::string& path)
{
    std::ifstream is(path);
    std::ostringstream os;
    os << is.rdbuf();
    return is ? os.str() : std::string();
}

std::vector<std::string> split(const std::string& s, char sep)
{
    std::vector<std::string> parts;
    std::string part;
    std::istringstream is(s);
    while (std::getline(is, part, sep)) parts.push_back(part);
    return parts;
}

/// A cgroup hierarchy mounted in this process's view: where, and which group is its root.
struct Mount
{
    std::string point, root;
    bool found = false;
};

/// The folder of group @a path under @a m (a mount of a group above the process's, as in
/// a container, shows the process's group at its mount point).
std::string groupFolder(const Mount& m, const std::string& path)
{
    if (m.root == "/") return m.point + (path == "/" ? "" : path);
    if (path.compare(0, m.root.size(), m.root) == 0 && (path.size() == m.root.size() || path[m.root.size()] == '/'))
        return m.point + path.substr(m.root.size());
    return m.point;
}

/// A limit file's value in bytes, 0 for none: "max" (v2) or a v1 "unlimited" value (the
/// largest page-aligned signed 64-bit number, about 9.2e18) is no limit.
double limitValue(const std::string& text)
{
    const std::string t = text.substr(0, text.find_first_of(" \n"));
    if (t.empty() || t == "max") return 0;
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || !(v > 0) || v >= 4.0e18) return 0;
    return v;
}

} // namespace

MemoryLimit cgroupMemoryLimit(const std::string& mountinfo, const std::string& cgroups, const std::string& fsRoot)
{
    // mountinfo: "ID PARENT MAJ:MIN ROOT POINT OPTIONS [TAGS...] - TYPE SOURCE SUPEROPTIONS".
    Mount v2, v1;
    for (const std::string& line : split(mountinfo, '\n')) {
        const std::vector<std::string> f = split(line, ' ');
        size_t dash = 0;
        while (dash < f.size() && f[dash] != "-") ++dash;
        if (f.size() < 5 || dash + 1 >= f.size()) continue;
        const std::string& type = f[dash + 1];
        const std::string super = dash + 3 < f.size() ? f[dash + 3] : "";
        if (type == "cgroup2" && !v2.found) v2 = {f[4], f[3], true};
        if (type == "cgroup" && !v1.found)
            for (const std::string& o : split(super, ','))
                if (o == "memory") v1 = {f[4], f[3], true};
    }
    // cgroup: "ID:CONTROLLERS:PATH", "0::PATH" for v2.
    MemoryLimit best;
    auto consider = [&](const Mount& m, const std::string& path, const char* file) {
        if (!m.found || path.empty() || path[0] != '/') return;
        std::string dir = groupFolder(m, path);
        // This group and every group above it, up to the mount point: the tightest wins.
        for (;;) {
            const std::string limitFile = dir + "/" + file;
            const double v = limitValue(readText(fsRoot + limitFile));
            if (v > 0 && (best.bytes == 0 || v < best.bytes))
                best = {v, "memory limit of its control group (" + limitFile + ")"};
            if (dir.size() <= m.point.size()) break;
            const size_t slash = dir.find_last_of('/');
            if (slash == std::string::npos || slash < m.point.size()) break;
            dir = dir.substr(0, slash);
        }
    };
    for (const std::string& line : split(cgroups, '\n')) {
        const size_t a = line.find(':'), b = a == std::string::npos ? a : line.find(':', a + 1);
        if (b == std::string::npos) continue;
        const std::string controllers = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
        if (line.compare(0, a, "0") == 0 && controllers.empty()) consider(v2, path, "memory.max");
        for (const std::string& c : split(controllers, ','))
            if (c == "memory") consider(v1, path, "memory.limit_in_bytes");
    }
    return best;
}

MemoryLimit memoryLimit()
{
    MemoryLimit limit;
    const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && pageSize > 0) limit = {double(pages) * double(pageSize), "physical memory"};
    const MemoryLimit group = cgroupMemoryLimit(readText("/proc/self/mountinfo"), readText("/proc/self/cgroup"), "");
    if (group.bytes > 0 && (limit.bytes == 0 || group.bytes < limit.bytes)) limit = group;
    return limit;
}

} // namespace vdbpack
