/// @file Files.h
/// @brief File helpers every layer uses. Writes never leave anything half-written under
/// the final name: they go to a temporary file in the same folder, renamed over the
/// target. Also whole-file reads, lines, and the check of an output folder.
#pragma once

#include <functional>
#include <string>

namespace vdbpack {

/// Write @a text to @a path atomically. @throws IoError naming the file and the reason
void writeFileAtomic(const std::string& path, const std::string& text);

/// Call @a writer with a temporary path in the folder of @a path, then rename it to
/// @a path. On any exception the temporary file is removed and the exception rethrown;
/// an existing @a path is left untouched. @throws IoError when the rename fails
void writeAtomic(const std::string& path, const std::function<void(const std::string& tmpPath)>& writer);

/// Read a whole file. @throws IoError naming the file and the reason
std::string readFile(const std::string& path);

/// Call @a fn(line, lineNo) for each line of @a text (numbered from 1), with a trailing
/// '\r' removed, so that files written on Windows read the same.
void forEachLine(const std::string& text, const std::function<void(std::string& line, size_t lineNo)>& fn);

/// Check that @a outDir can be created and written, before a long run starts.
/// @throws IoError naming the folder and the reason
void checkOutputDirectory(const std::string& outDir);

} // namespace vdbpack
