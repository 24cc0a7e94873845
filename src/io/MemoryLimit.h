// The memory a run may use: the machine's physical memory, or less when the process's
// control group (a Slurm job, a container, a systemd unit) sets a limit.
#pragma once

#include <string>

namespace vdbpack {

struct MemoryLimit
{
    double bytes = 0;  ///< 0: not known
    std::string what;  ///< "physical memory", or "memory limit of its control group (FILE)"
};

/// The limit of this process: the smaller of the physical memory and every memory limit
/// of its control group and the groups above it (cgroup v2 memory.max, v1
/// memory.limit_in_bytes), found through /proc/self/mountinfo and /proc/self/cgroup.
MemoryLimit memoryLimit();

/// The smallest cgroup memory limit of a process, from the text of its /proc/PID/mountinfo
/// and /proc/PID/cgroup, with each mount point read under @a fsRoot ("" for the real
/// file system; a test gives a folder that mimics one). @return {0, ""} when no group
/// sets a limit (or none can be read).
MemoryLimit cgroupMemoryLimit(const std::string& mountinfo, const std::string& cgroups, const std::string& fsRoot);

} // namespace vdbpack
