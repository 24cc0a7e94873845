/// @file io/VdbStructure.h
/// @brief The layout of a .vdb checked before OpenVDB reads it (private to src/io).
#pragma once

#include <string>

namespace vdbpack::detail {

/// Check the parts of the .vdb @a path that OpenVDB reads before the grids' trees: the
/// file header, the file metadata, each grid's descriptor and, at its offset, the grid's
/// metadata and transform name. Every length and count must fit in the file and every
/// offset lie inside it. OpenVDB trusts them: a 3 kB file whose metadata names a string
/// of 2 GB had it allocate 2 GB, and a count of 2 billion entries had it loop over them
/// (found by tests/fuzz/fuzz_vdb_header).
/// @throws IoError naming the file, the part and the offset of the first problem
void checkVdbStructure(const std::string& path);

} // namespace vdbpack::detail
