/// @file io/PackOutput.h
/// @brief The output folder of a packing run: bed.vdb, pellets.csv, run.json and a copy
/// of the bed file. The files are written into a staging folder inside the output folder
/// and renamed into place once all are written, so nothing already in the folder is ever
/// left half-overwritten, and a failed write (a full disk) leaves all of it as it was.
#pragma once

#include <vdbpack/Files.h> // checkOutputDirectory()
#include <vdbpack/io/BedFile.h>
#include <vdbpack/packing/Packer.h>

#include <map>
#include <string>
#include <vector>

namespace vdbpack {

/// What the caller knows about the run beyond the engine's result.
struct RunInfo {
    std::string commandLine;             ///< the command that made the run
    std::vector<std::string> overrides;  ///< key=value overrides applied to the bed file
    int threads = 0;                     ///< worker threads used
    double cpuSeconds = 0;               ///< process CPU time of the run
    long peakMemoryKb = 0;               ///< peak resident memory of the process when packBed() returned (kB)
    std::string startPoses;              ///< the pose table the run started from (`pack --from`), or ""
    double checkpointEverySeconds = 0;   ///< `pack --checkpoint-every` (0: no checkpoints by time)
    int64_t checkpointsWritten = 0;      ///< checkpoints written by the run, all segments
    double checkpointSeconds = 0;        ///< wall time this segment spent writing its checkpoints
    // A resumed run (`pack --resume`): its record names the command that started it.
    int resumes = 0;                     ///< times the run was resumed
    int64_t resumedFromStep = -1;        ///< the step this segment went on from
    double wallSecondsAllSegments = 0;   ///< packing wall time of every segment, this one included
    std::string resumeCommandLine;       ///< the command that resumed it
};

/// @return the peak resident memory of this process so far (kB, getrusage's ru_maxrss)
long processPeakMemoryKb();

/// Create @a outDir if needed and write the run into it.
/// @throws IoError naming the folder or file that cannot be written
void writePackOutput(const std::string& outDir, const Bed& bed, const PackResult& result, const RunInfo& info);

/// Set run.json's "peak_memory_mb" in @a outDir to the process's peak resident memory
/// now: call it when the command has done everything it does with the run (writing the
/// grids, the analysis), so that the figure is the whole process's peak.
/// @throws IoError naming run.json when it cannot be read or rewritten
void recordProcessPeakMemory(const std::string& outDir);

/// @return the run.json document of a run (also written by writePackOutput)
nlohmann::json runRecord(const Bed& bed, const PackResult& result, const RunInfo& info);

/// @return the file metadata of a bed .vdb that describes the bed rather than the run:
///         bed_file, bed_file_path, effective_bed, pellet_diameter_dpv_mm and the
///         container_* keys (docs/vdb-format.md); writePackOutput() adds the run's keys
std::map<std::string, std::string> bedVdbMetadata(const Bed& bed);

} // namespace vdbpack
