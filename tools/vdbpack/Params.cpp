/// @file tools/vdbpack/Params.cpp
/// @brief `vdbpack params [TOPIC]`: every bed-file key with its unit, default, valid range
/// and meaning (docs/bed-file.md, "Parameter reference"), or those of one section, container
/// type or pellet shape.
#include "Commands.h"

#include <vdbpack/Error.h>
#include <vdbpack/io/BedFile.h>

#include <cstdio>
#include <memory>

namespace vdbpack::cli {

Runner addParamsCommand(CLI::App& app)
{
    auto topic = std::make_shared<std::string>();
    std::string topics;
    for (const std::string& t : parameterHelpTopics()) topics += (topics.empty() ? "" : ", ") + t;
    CLI::App* sub = app.add_subcommand("params", "Print the bed-file keys: unit, default, valid range, meaning");
    sub->add_option("topic", *topic, "a section, container type or pellet shape (" + topics + "); all when omitted");
    return [topic] {
        try {
            const std::string text = parameterHelp(*topic);
            std::fputs(text.c_str(), stdout);
            return int(EXIT_OK);
        } catch (const BedFileError& e) {
            std::fprintf(stderr, "vdbpack params: %s\n", e.what());
            return int(EXIT_USAGE);
        }
    };
}

} // namespace vdbpack::cli
