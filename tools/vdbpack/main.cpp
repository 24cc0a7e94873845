/// @file tools/vdbpack/main.cpp
/// @brief The vdbpack command-line program: parses, dispatches to a subcommand, reports.
#include "Commands.h"

#include <vdbpack/Error.h>
#include <vdbpack/Version.h>
#include <vdbpack/io/VdbFile.h>

#include <iostream>
#include <map>

int main(int argc, char** argv)
{
    using namespace vdbpack;
    cli::setCommandLine(argc, argv);
    CLI::App app{"vdbpack: digital packing of pellets into columns on a voxel lattice (OpenVDB)"};
    app.set_version_flag("--version", std::string("vdbpack ") + version() + " (OpenVDB " + openvdbVersion() + ")");
    app.require_subcommand(1);
    std::map<CLI::App*, cli::Runner> runners;
    auto add = [&](cli::Runner r) { runners[app.get_subcommands({}).back()] = std::move(r); };
    add(cli::addVoxelizeCommand(app));
    add(cli::addInfoCommand(app));
    add(cli::addPackCommand(app));
    add(cli::addAnalyzeCommand(app));
    add(cli::addAggregateCommand(app));
    add(cli::addCompareCommand(app));
    add(cli::addExportCommand(app));
    add(cli::addParamsCommand(app));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : cli::EXIT_USAGE;
    }
    try {
        initOpenVdb();
        for (auto& [sub, run] : runners)
            if (sub->parsed()) return run();
    } catch (const vdbpack::Error& e) {
        std::cerr << "vdbpack: error: " << e.what() << "\n";
        return cli::EXIT_ERROR;
    } catch (const std::exception& e) {
        std::cerr << "vdbpack: internal error: " << e.what() << "\n";
        return cli::EXIT_ERROR;
    }
    return cli::EXIT_USAGE;
}
