/// @file src/OpenVdbTool.h
/// @brief A call into the parallel tools compiled into Debian's libopenvdb.so
/// (tools::meshToVolume and its meshToLevelSet, meshToSignedDistanceField;
/// tools::volumeToMesh), run on the calling thread alone in a ThreadSanitizer build.
///
/// libopenvdb.so is not instrumented. The task bodies and the task completions of its own
/// parallel code are invisible to ThreadSanitizer, while the inline templates they call
/// (the tree's accessor registry, its nodes) resolve to our instrumented copies: their
/// threads' accesses are seen without the synchronisation between them, and each mesh
/// conversion gave hundreds of false reports, also at the destruction of the grid it made.
/// In a ThreadSanitizer build (VDBPACK_TSAN) the call runs in a task arena of one thread,
/// so that what it writes is written by the calling thread; every other build calls it as
/// it is. Our own parallel code is checked in full either way.
#pragma once

#ifdef VDBPACK_TSAN
#include <tbb/task_arena.h>
#endif
#include <utility>

namespace vdbpack::detail {

/// @return @a tool(), called as described above
template <class F>
decltype(auto) openVdbTool(F&& tool)
{
#ifdef VDBPACK_TSAN
    tbb::task_arena oneThread(1);
    return oneThread.execute(std::forward<F>(tool));
#else
    return std::forward<F>(tool)();
#endif
}

} // namespace vdbpack::detail
