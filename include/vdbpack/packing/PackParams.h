/// @file packing/PackParams.h
/// @brief Parameters of feeding and motion (spec sections 4-5). Defaults are the spec's
/// (or our documented choice where the spec is silent); docs/bed-file.md lists them all.
#pragma once

#include <cstdint>
#include <string>

namespace vdbpack {

enum class PackMode { Walk, Cgp };

/// @return "walk" or "cgp"
const char* toString(PackMode mode);

struct PackParams {
    PackMode mode = PackMode::Cgp;      ///< motion model
    double reboundProbability = 0.4;    ///< p_r in [0, 1]: chance that a +z move component is carried out
    double feedRate = 3.0;              ///< pellets fed per 100 time steps at voxel size feedRateVoxel, > 0
    double feedRateVoxel = 0.2;         ///< mm: voxel size at which feedRate holds (see effectiveFeedRate); 0 = at any
    double orificeRatio = 1.0;          ///< fraction (0, 1] of the column diameter pellets enter over
    double dropHeight = 1.0;            ///< release gap above the bed top, in pellet diameters (largest d_pv), >= 0
    uint64_t seed = 1;                  ///< random seed
    int settleSteps = 500;              ///< turns without sinking after which a pellet counts as at rest
    double settleDistance = 1.5;        ///< voxels: a pellet sinking more than this restarts its settling window
    double lockDepth = 3.0;             ///< pellet diameters (largest d_pv) below the bed top at which resting pellets lock
    int64_t maxSteps = 200000;          ///< the run stops after this many steps
    double rotationCap = 2.0;           ///< voxels: largest distance any point may sweep in one rotation
    int rotationRetries = 3;            ///< blocked rotations are retried this often at half the angle
    double torqueThreshold = 0.1;       ///< cgp: no rotation when |torque| < this x contacts x bounding radius (voxels)
    double tapProbability = 0.8;        ///< cgp: chance per blocked turn of a random-walk turn instead (a tap)
    double slideProbability = 1.0;      ///< cgp: chance per blocked turn without a tap of a slide trial
    int slideReach = 8;                 ///< cgp: most sideways steps of a slide trial, each followed by a gravity trial
    double hopDrift = 1.0;              ///< cgp: chance of a random sideways step after a hop
    double walkRotationProbability = 0.5; ///< walk mode: chance per turn of a random rotation trial
    int64_t feedBlockLimit = 5000;      ///< steps a pellet may wait for a free entry position before the run stops
};

/// Pellets fed per 100 time steps at voxel size @a h (mm): feedRate x h / feedRateVoxel,
/// or feedRate when feedRateVoxel is 0. A pellet falls one voxel per step, so this keeps
/// the pour the same in mm of fall per pellet at every voxel size (docs/engine.md); at
/// h == feedRateVoxel it is feedRate exactly.
double effectiveFeedRate(const PackParams& params, double h);

} // namespace vdbpack
