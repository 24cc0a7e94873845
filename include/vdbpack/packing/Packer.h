/// @file packing/Packer.h
/// @brief The packing engine: feeds pellets into the container and steps them with a
/// motion model until the bed has settled (docs/engine.md).
///
/// Each step every mobile pellet gets one turn. Turns are computed in parallel (TBB)
/// against the state at the start of the step, each with its own counter-based random
/// stream, and committed in pellet-id order; a turn whose final voxels would collide
/// with a pellet committed earlier in the same step is rejected. The result therefore
/// depends only on the bed and the seed, never on the number of threads.
#pragma once

#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/packing/PackInput.h>
#include <vdbpack/PelletRecord.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vdbpack {

/// State of one pellet as an observer sees it.
enum class PelletStatus { Falling, Mobile, AtRest, Locked };

/// Why a run ended.
enum class StopReason {
    Complete,    ///< every pellet fed, and every pellet at rest or locked
    MaxSteps,    ///< packing.max_steps reached first
    Interrupted, ///< the observer asked to stop (SIGINT, SIGTERM)
    FeedBlocked, ///< a pellet found no free entry place for feed_block_limit steps
};

/// @return "complete", "max_steps", "interrupted" or "feed_blocked" (run.json's "stopped")
const char* toString(StopReason reason);

struct PackProgress {
    int64_t step = 0;
    long fed = 0;          ///< pellets in the column
    long target = 0;       ///< pellets to feed in all (0: until the fill height)
    long atRest = 0;       ///< mobile pellets currently at rest
    long locked = 0;       ///< pellets locked into the static bed
    double bedTop = 0;     ///< height (mm) of the highest COM of a resting or locked pellet
    double fillHeight = 0; ///< target fill height (mm), 0 when feeding by count
    double fillLevel = 0;  ///< bed surface (mm) that feeding compares with fillHeight: the median
                           ///< top of the landed pellets over the cross-section (0 when not used)
};

/// Receives progress and may stop a run (the CLI turns SIGINT into interrupted()).
class PackObserver {
public:
    virtual ~PackObserver() = default;
    /// Polled once per step; return true to stop the run cleanly.
    virtual bool interrupted() { return false; }
    /// Called after every step.
    virtual void progress(const PackProgress&) {}
    /// Called after every step with every pellet's pose and status (for tests and
    /// instrumentation; leave empty in production, it costs a copy).
    virtual void afterStep(int64_t /*step*/, const std::vector<PelletRecord>& /*pellets*/,
                           const std::vector<PelletStatus>& /*status*/) {}
    /// @return true when afterStep() should be called
    virtual bool wantsPoses() const { return false; }
    /// Polled at the start of every step but the run's first (or the first after a
    /// resume), and at a stop by interrupted(): return true to have checkpoint() called
    /// before the step. @param stopping  true when interrupted() has just returned true
    virtual bool checkpointDue(int64_t /*step*/, bool /*stopping*/) { return false; }
    /// Receives the engine's whole state at the start of step @a step (poses, statuses,
    /// settling windows, the feeder, the counters, the remembered blockers): a run given
    /// it as PackOptions::resumeState goes on exactly as this one would. May throw; the
    /// exception ends the run.
    virtual void checkpoint(int64_t /*step*/, const std::string& /*state*/) {}
};

/// A pellet placed at a given pose before the first step (instead of being fed).
struct StartPellet {
    int kind = 0;  ///< index into Population::kinds
    Pose pose;     ///< the COM is moved to the centre of the voxel that holds it
};

/// The most a start pellet is moved sideways or down from the voxel that holds its COM to
/// a free place (mm): a bed from another tool (exact contacts, another lattice) overlaps
/// its neighbours once its centres sit on voxel centres.
constexpr double START_NUDGE_MM = 1.0;

struct PackOptions {
    int threads = 0;                  ///< worker threads; 0 = all cores
    PackObserver* observer = nullptr; ///< may be null
    /// Pellets placed before the run starts (`pack --from`, tests), lowest centre first;
    /// they count as fed and are in free fall until they first touch something. One whose
    /// place is taken goes to the nearest free voxel centre within START_NUDGE_MM (ties:
    /// the higher one); where there is none (a pellet wedged with exact contacts, which
    /// the lattice cannot hold), it is lifted, by as little as frees it, up to one pellet
    /// diameter, within START_NUDGE_MM sideways; else the run is refused.
    std::vector<StartPellet> startPellets;
    /// Voxels above the highest touched pellet to which the container is written into
    /// the occupancy before each step; 0 = about twice what a pellet can rise in a turn.
    /// The bed does not depend on it (a step that reads higher is played again); tests
    /// set it small to make that happen.
    int readyMarginVoxels = 0;
    /// The state a checkpoint() received: the run goes on from it (startPellets are then
    /// ignored, the state holds every pellet), and ends with the very bed the run that
    /// wrote it would have packed. Only for the same PackInput: the engine checks the
    /// domain, the voxel size and the pellet kinds, the caller the rest (io/Checkpoint.h).
    const std::string* resumeState = nullptr;
};

struct PackResult {
    std::vector<PelletRecord> pellets; ///< final poses, ids 1..N in feeding order
    std::vector<VoxelSet> solids;      ///< solids[n] = voxels of pellet n + 1 (absolute index space)
    std::vector<PelletStatus> status;  ///< final status of each pellet
    int64_t steps = 0;                 ///< time steps run
    long fed = 0, atRest = 0, locked = 0;
    StopReason stopped = StopReason::Complete; ///< why the run ended
    std::string message;               ///< a sentence for the user about how it ended
    double bedTop = 0;                 ///< mm, as in PackProgress
    double fillLevel = 0;              ///< mm, as in PackProgress (0 when feeding by count)
    double wallSeconds = 0;
    size_t occupancyBytes = 0;         ///< memory of the occupancy bit grid
    int occupancyTopMm = 0;            ///< height (mm, rounded up) to which the container was written into it
    int64_t stepReplays = 0;           ///< steps whose turns were played again: they read above that height
    int64_t turns = 0;                 ///< pellet turns played
    int64_t rotationsTried = 0, rotationsDone = 0;
    int64_t commitConflicts = 0;       ///< turns rejected because of a neighbour's move in the same step
    int topUps = 0;                    ///< times feeding resumed after the bed settled below the fill height
    long startNudged = 0;              ///< start pellets moved within START_NUDGE_MM to a free place
    long startLifted = 0;              ///< start pellets lifted further to a free place
    double startLiftMaxMm = 0;         ///< the largest lift (mm)
    int64_t resumedFromStep = -1;      ///< the step the run went on from (PackOptions::resumeState), or -1
};

/// Pack @a bed (io's Bed is a PackInput). Never throws for a run that merely stops early (see PackResult::stopped);
/// throws vdbpack::Error for a bed that cannot be packed at all.
PackResult packBed(const PackInput& bed, const PackOptions& options = {});

/// @return the estimated memory (bytes) a run of packBed(@a bed) needs: the container's bounding
///         box at one bit per voxel up to the height the bed reaches with a margin
///         (its fill height, or its pellets at a solid fraction of 0.4), plus
///         (2 r_b / h)^2 * 16 bytes of voxel runs per pellet (r_b the bounding radius;
///         pellet number from the count, or estimated from the fill height at a solid
///         fraction of 0.7)
double estimateMemoryBytes(const PackInput& bed);

} // namespace vdbpack
