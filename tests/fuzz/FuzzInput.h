/// @file tests/fuzz/FuzzInput.h
/// @brief What the libFuzzer harnesses share: the input as a file (the readers take
/// paths, as the program does), and the rule of what counts as a finding.
///
/// A harness feeds one input to a reader of outside input. A vdbpack::Error is the
/// reader's answer to a bad input (the message the user would see) and is expected; any
/// other exception would reach the user as "internal error" and is a finding, as is a
/// crash, a sanitizer report, a hang (-timeout) or an allocation over -malloc_limit_mb.
#pragma once

#include <vdbpack/Error.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace vdbpack::fuzz {

/// The process's scratch folder (under TMPDIR), removed at exit.
inline const std::string& scratchDir()
{
    struct Scratch {
        std::string path;
        Scratch()
        {
            namespace fs = std::filesystem;
            const fs::path d = fs::temp_directory_path() / ("vdbpack-fuzz-" + std::to_string(::getpid()));
            fs::create_directories(d);
            path = d.string();
        }
        ~Scratch()
        {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Scratch scratch;
    return scratch.path;
}

/// Write @a size bytes of @a data to scratchDir()/@a name and return its path.
inline std::string writeInput(const uint8_t* data, size_t size, const std::string& name)
{
    const std::string path = scratchDir() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    out.close();
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
    return path;
}

/// Run @a f; a vdbpack::Error is the expected answer to a bad input, any other exception
/// is a finding (abort, so that libFuzzer keeps the input).
template <typename F>
void expectOnlyVdbpackErrors(const char* what, F&& f)
{
    try {
        f();
    } catch (const vdbpack::Error&) {
        // a clear message for the user: fine
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz: %s threw a %s that is not a vdbpack::Error: %s\n", what, typeid(e).name(), e.what());
        std::abort();
    }
}

} // namespace vdbpack::fuzz
