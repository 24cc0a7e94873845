/// @file io/BedFile.h
/// @brief The bed description file (TOML): grid, container, pellet population, packing
/// and analysis parameters. docs/bed-file.md documents every key, unit and default.
///
/// Every error is a BedFileError whose message names the file, the line, the key, what
/// was expected and what the key means; all errors of one file are reported together.
/// Unknown keys are errors (they are usually typos).
#pragma once

#include <vdbpack/analysis/AnalysisParams.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/packing/PackInput.h>
#include <vdbpack/shape/Shape.h>

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace vdbpack {

/// The parameters a shape or a container was made from, as the bed file gives them
/// (defaults filled in). effectiveBedToml() writes them back; re-validation after
/// overrides rebuilds the shape or container from them.
struct GeometrySpec {
    std::string type;                      ///< "column", "box", "mesh"; "sphere", "ring", ...
    std::map<std::string, double> numbers; ///< numeric keys by bed-file name (mm, counts, scale)
    std::map<std::string, std::string> texts; ///< choice keys given in the file (e.g. axes)
    std::string file;                      ///< mesh file as an absolute path ("" when none)
    std::vector<Tube> tubes;               ///< internal tubes of a column

    /// @return numbers[key], or @a fallback when the key is absent
    double number(const std::string& key, double fallback = 0) const;
    /// @return texts[key], or @a fallback when the key is absent
    std::string text(const std::string& key, const std::string& fallback = "") const;
};

/// A complete, validated bed description: what the engine needs (PackInput), where it
/// came from, the keys its container and pellet shapes were made from, and the
/// [analysis] section.
struct Bed : PackInput {
    std::string sourcePath;   ///< file it was read from ("" for text)
    std::string sourceText;   ///< the file's text, stored in outputs for reproducibility
    GeometrySpec containerSpec; ///< the [container] keys the container was made from
    /// pelletSpecs[n]: the [[pellets]] keys population.kinds[n] was made from (shorter
    /// than the kinds, or with an empty type, for kinds made in code)
    std::vector<GeometrySpec> pelletSpecs;
    AnalysisParams analysis;

    /// @return pelletSpecs[n], or an empty spec (type "") for a kind made in code
    const GeometrySpec& pelletSpec(size_t n) const;
};

/// @return mm per unit of a mesh file's length unit as the bed file's unit key names it
///         ("mm", "cm", "m", "in", "um")
/// @throws Error for another name, listing the names
double meshUnitScale(const std::string& unit);

/// @return one warning per mesh pellet kind whose size suggests that its file is in
///         another unit than the bed file says (MeshShape::unitHint()), naming the bed
///         file, the kind and the unit to set
std::vector<std::string> meshUnitWarnings(const Bed& bed);

/// Read and validate a bed file. Relative mesh paths are resolved against the file's folder.
/// @throws BedFileError (all problems of the file in one message)
Bed loadBedFile(const std::string& path);

/// Parse and validate bed text; @a sourceName names it in messages, @a baseDir resolves
/// relative mesh paths.
Bed parseBed(const std::string& text, const std::string& sourceName, const std::string& baseDir = ".");

/// As parseBed(), for bed text stored in a file from elsewhere (a .vdb's metadata): a mesh
/// file it names is opened only when it lies inside @a folder (the stored file's folder),
/// symbolic links followed; one outside is an error of its `file` key, and is not opened.
Bed parseStoredBed(const std::string& text, const std::string& sourceName, const std::string& folder);

/// Apply command-line overrides "section.key=value" (e.g. "packing.rebound_probability=0.3",
/// "grid.voxel_size=0.4") and re-validate.
/// @throws BedFileError naming the override that is unknown or invalid
void applyOverrides(Bed& bed, const std::vector<std::string>& overrides);

/// Apply "analysis.key=value" overrides to @a params with the keys, types, ranges and
/// messages of applyOverrides() (`vdbpack analyze` takes them as `pack` does). The checks
/// that need a bed (rings at least a voxel wide, H inside the column) are the analysis's.
/// @param source  names the input in messages
/// @throws BedFileError naming every override that is unknown, of another section or invalid
void applyAnalysisOverrides(AnalysisParams& params, const std::vector<std::string>& overrides,
                            const std::string& source);

/// @return the effective parameters (after overrides) as JSON with the same keys as the
///         bed file; fed back as a bed file it reproduces the run
nlohmann::json effectiveParameters(const Bed& bed);

/// @return the effective bed as TOML text (every key explicit, overrides applied), which
///         loadBedFile() reads back to the same Bed
std::string effectiveBedToml(const Bed& bed);

/// @return a help text listing the bed-file keys with unit, default, valid range and
///         meaning: all of them, or those of @a topic: a section (`grid`, `feed`,
///         `packing`, `analysis`, `container`, `pellets`), a container type (`column`,
///         `box`, `mesh`) or a pellet shape (`ring`, `trilobe`, ...; `mesh` gives both)
/// @throws BedFileError naming the topic, the closest valid one and every valid one
std::string parameterHelp(const std::string& topic = "");

/// @return the topics parameterHelp(topic) takes, in the order of the help
std::vector<std::string> parameterHelpTopics();

/// @return the same reference as Markdown tables (docs/bed-file.md holds this text)
std::string parameterReferenceMarkdown();

} // namespace vdbpack
