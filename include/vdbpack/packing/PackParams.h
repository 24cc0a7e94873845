/// @file packing/PackParams.h
/// @brief Parameters of feeding and motion (docs/engine.md): those every motion model
/// shares (PackParams) and each model's own (WalkParams, CgpParams). docs/bed-file.md
/// lists them all with their bed-file keys.
///
/// Units: every length is in mm (or in pellet diameters d_pv, where the bed's geometry
/// sets it), never in voxels, so that a bed does not depend on the voxel size once the
/// pellet is resolved. Time is counted in steps, and a step is the time in which a
/// free-falling pellet falls step_length mm; a pellet's translation in one step is made
/// of unit moves of one voxel, as many as step_length holds (docs/engine.md, "Time and
/// lengths").
#pragma once

#include <cstdint>
#include <string>

namespace vdbpack {

/// The motion models (their names and factories: packing/MotionModel.h, motionModels()).
enum class PackMode { Walk, Cgp };

/// @return the mode's name ("walk", "cgp"), from the motion-model table
const char* toString(PackMode mode);

/// Parameters of the random walk, DigiPac (docs/engine.md, "The walk turn").
struct WalkParams {
    double rotationProbability = 0.5; ///< chance per turn of a random rotation trial
};

/// How cgp turns a pellet whose contacts below do not hold it up.
enum class CgpTipping {
    Support, ///< tips about the support edge when the COM lies outside the support (physics)
    Torque,  ///< rotates about the COM along the torque of every contact below (the paper read literally)
};

/// @return "support" or "torque"
const char* toString(CgpTipping tipping);

/// Where cgp's contacts move a pellet that gravity alone cannot move straight down.
enum class CgpTranslation {
    Descent, ///< gravity projected onto the motions its contacts allow (physics)
    Guided,  ///< the paper read literally: along the net push of its contacts below, an axis at a time
};

/// @return "descent" or "guided"
const char* toString(CgpTranslation translation);

/// Parameters of collision-guided packing, DigiCGP (docs/engine.md, "The cgp turn").
struct CgpParams {
    double tapProbability = 0.8;          ///< chance per blocked turn of a tap
    double tapAmplitude = 1.05;           ///< mm: a tap lifts and shifts a pellet by up to this (fitted on HC1, docs/calibration.md)
    double tapRotationProbability = 1.0;  ///< chance that a tap also turns the pellet in the air
    CgpTipping tipping = CgpTipping::Support;
    double tipMargin = 0.25;              ///< mm: the COM within this of the support's edge tips (edge rounding)
    bool pivots = true;                   ///< a blocked rotation is retried about the voxel that blocked it
    CgpTranslation translation = CgpTranslation::Descent;
    double slideProbability = 1.0;        ///< chance per blocked turn without a tap or a tip of a slide trial
    double slideReach = 4.0;              ///< mm: the longest sideways path of a slide trial
};

struct PackParams {
    PackMode mode = PackMode::Cgp;      ///< motion model
    double reboundProbability = 0.4;    ///< p_r in [0, 1]: chance that an upward (+z) unit move is carried out
    double feedRate = 3.0;              ///< pellets fed per 100 steps of feedRateVoxel mm of fall, > 0
    double feedRateVoxel = 0.2;         ///< mm: the fall per step at which feedRate holds (the paper's voxel); 0 = per step as it is
    double orificeRatio = 1.0;          ///< fraction (0, 1] of the column diameter pellets enter over
    double dropHeight = 1.0;            ///< release gap above the bed top, in pellet diameters (largest d_pv), >= 0
    uint64_t seed = 1;                  ///< random seed
    double stepLength = 0.5;            ///< mm a free-falling pellet falls in one step; 0 = one voxel (the paper)
    int settleSteps = 500;              ///< steps without sinking after which a pellet counts as at rest
    double settleDistance = 0.75;       ///< mm: a pellet sinking more than this restarts its settling window
    double lockDepth = 3.0;             ///< pellet diameters (largest d_pv) below the bed top at which resting pellets lock
    int64_t maxSteps = 200000;          ///< the run stops after this many steps
    double rotationCap = 1.0;           ///< mm: largest distance any point of a pellet sweeps in one rotation
    int rotationRetries = 3;            ///< blocked rotations are retried this often at half the angle
    int64_t feedBlockLimit = 5000;      ///< steps a pellet may wait for a free entry position before the run stops
    /// A pellet at rest takes no turns while no pellet that is not at rest comes within
    /// reach of it (as rigid-body solvers let resting bodies sleep): about half the cost,
    /// beds about 0.01 looser than the calibrated defaults (docs/engine.md). Off by default.
    bool sleep = false;
    WalkParams walk;                    ///< mode "walk", and cgp's taps where the paper reads them as walk turns
    CgpParams cgp;                      ///< mode "cgp"
};

/// @return the fall (mm) of one step at voxel size @a h (mm): stepLength, but at least one
///         voxel (a step never moves a free-falling pellet less than one voxel)
double stepFall(const PackParams& params, double h);

/// Unit moves a free-falling pellet makes in step @a step at voxel size @a h: stepFall / h
/// on average, as a whole number per step (2, 3, 2, 3, ... for 2.5), the same for every
/// pellet, so that the fall over many steps is exact.
int stepVoxels(const PackParams& params, double h, int64_t step);

/// Pellets fed per 100 steps at voxel size @a h (mm): feedRate x stepFall / feedRateVoxel,
/// or feedRate when feedRateVoxel is 0. The pour is the same in mm of fall between two
/// entries at every voxel size and step length (docs/engine.md).
double effectiveFeedRate(const PackParams& params, double h);

} // namespace vdbpack
