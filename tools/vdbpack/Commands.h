/// @file tools/vdbpack/Commands.h
/// @brief The subcommands of the vdbpack program. Each registers its options on the
/// CLI11 app and returns the function that runs it (returning the exit code).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace vdbpack::cli {

using Runner = std::function<int()>;

/// Exit codes of the program (also in README.md and docs/cli.md).
enum ExitCode : int {
    EXIT_OK = 0,
    EXIT_ERROR = 1,          ///< bad input or a failed operation; the message says which
    EXIT_USAGE = 2,          ///< bad command line
    EXIT_FEED_BLOCKED = 3,   ///< the container could not take the requested pellets (bed written)
    EXIT_NOT_SETTLED = 4,    ///< max_steps reached before the bed settled (bed written)
    EXIT_INTERRUPTED = 130,  ///< stopped by SIGINT/SIGTERM (bed written, marked interrupted)
};

Runner addVoxelizeCommand(CLI::App& app);
Runner addInfoCommand(CLI::App& app);
Runner addPackCommand(CLI::App& app);
Runner addAnalyzeCommand(CLI::App& app);
Runner addAggregateCommand(CLI::App& app);
Runner addCompareCommand(CLI::App& app);
Runner addExportCommand(CLI::App& app);
Runner addParamsCommand(CLI::App& app);

/// The whole command line as one string, for the reproducibility record.
std::string commandLine();
void setCommandLine(int argc, char** argv);

} // namespace vdbpack::cli
