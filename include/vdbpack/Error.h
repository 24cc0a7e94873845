/// @file Error.h
/// @brief The exception hierarchy of the library. The library throws, never exits or
/// prints; only the command-line program catches, prints the message and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace vdbpack {

/// Base of every error vdbpack throws. what() is a complete message for a user.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& msg) : std::runtime_error(msg) {}
};

/// Invalid shape or container parameters (negative sizes, a hole wider than its pellet, ...).
class GeometryError : public Error { using Error::Error; };
/// A bed file that cannot be read or is invalid. The message names file, key and expectation.
class BedFileError : public Error { using Error::Error; };
/// A mesh file that is missing, unreadable, empty or not closed.
class MeshError : public Error { using Error::Error; };
/// Reading or writing a file failed (.vdb, .csv, .json, output directories).
class IoError : public Error { using Error::Error; };
/// The packing run cannot go on (e.g. feeding blocked); what was packed may still be written.
class PackError : public Error { using Error::Error; };
/// Analysis input that is not a bed, or analysis options that make no sense.
class AnalysisError : public Error { using Error::Error; };
/// Export options that make no sense for the bed (vdbpack export).
class ExportError : public Error { using Error::Error; };

} // namespace vdbpack
