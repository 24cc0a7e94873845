/// @file io/Checkpoint.h
/// @brief A pack's checkpoint file (OUT/checkpoint.vdbpack, docs/cli.md "Checkpoints and
/// resume"): the engine's whole state between two steps, and the run it belongs to (the
/// vdbpack version, the bed file's text, the overrides, the start poses, the pellet
/// shapes), so that `vdbpack pack --resume OUT` goes on from it and ends with the very
/// bed the uninterrupted run packs, and refuses a checkpoint of another run, saying what
/// differs.
///
/// The file is written atomically (a temporary file in the same folder, flushed to disk,
/// renamed over the last one): a kill during the write leaves the previous checkpoint.
/// It ends with a checksum of everything before it, so a damaged file is refused.
#pragma once

#include <vdbpack/io/BedFile.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vdbpack {

/// What a checkpoint must match to be resumed, and what the command was.
struct CheckpointRun {
    std::string version;                ///< vdbpack version that wrote it
    std::string bedFile;                ///< the bed file as the command named it
    std::string bedFileAbsolute;        ///< the same, absolute (to find it from another folder)
    std::string bedText;                ///< the bed file's text
    std::vector<std::string> overrides; ///< every override, --seed and --mode included
    std::string startPoses;             ///< `--from` as given, or ""
    std::string startPosesHash;         ///< hash of its text ("" without --from)
    std::string shapes;                 ///< fingerprint of the pellet shapes (pelletShapesFingerprint())
    std::string commandLine;            ///< the command that started the run
    bool analyze = true, report = true; ///< --no-analysis, --no-report
};

/// A checkpoint: the run, where it stands, and the engine's state.
struct Checkpoint {
    CheckpointRun run;
    int64_t step = 0;               ///< the step the state is the start of
    double wallSeconds = 0;         ///< packing wall time of every segment up to the checkpoint
    int resumes = 0;                ///< times the run has been resumed before this segment
    int64_t checkpoints = 0;        ///< checkpoints written so far, this one included
    std::string engineState;        ///< PackObserver::checkpoint()'s state
};

/// @return the path of the checkpoint in @a outDir (OUTDIR/checkpoint.vdbpack)
std::string checkpointPath(const std::string& outDir);

/// Write @a cp to checkpointPath(@a outDir) atomically.
/// @throws IoError naming the file and the reason (the previous checkpoint is kept)
void writeCheckpoint(const std::string& outDir, const Checkpoint& cp);

/// Read the checkpoint of @a outDir.
/// @throws IoError naming the file when there is none, or it is damaged or not a checkpoint
Checkpoint readCheckpoint(const std::string& outDir);

/// @return the CheckpointRun of a pack of @a bed (overrides applied) with @a overrides,
///         started from the pose table @a startPoses ("" for none) by @a commandLine
/// @throws IoError when @a startPoses cannot be read
CheckpointRun checkpointRun(const Bed& bed, const std::vector<std::string>& overrides, const std::string& startPoses,
                            const std::string& commandLine, bool analyze, bool report);

/// @return a fingerprint of @a bed's pellet shapes: kind, volume, bounding radius and
///         d_ps of each, and the text hash of each mesh file, so that a mesh file changed
///         between a checkpoint and its resume is found
std::string pelletShapesFingerprint(const Bed& bed);

/// @return a hash (16 hex digits, FNV-1a 64) of @a text
std::string textHash(const std::string& text);

/// Check that the checkpoint @a saved (read from @a path) belongs to the run @a now.
/// @throws Error naming what differs: the vdbpack version, the bed file's text, an
///         override, the start poses or the pellet shapes
void checkCheckpointMatches(const Checkpoint& saved, const CheckpointRun& now, const std::string& path);

} // namespace vdbpack
