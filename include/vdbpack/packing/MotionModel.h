/// @file packing/MotionModel.h
/// @brief Motion models: what one pellet does in one turn (spec section 5). The engine
/// (packing/Packer.h) feeds, steps, checks overlaps and commits; a model only decides
/// which unit moves and rotations to try, through a TurnContext. A new model is a new
/// subclass; the engine does not change.
#pragma once

#include <vdbpack/Types.h>
#include <vdbpack/packing/PackParams.h>
#include <vdbpack/packing/Random.h>

#include <memory>
#include <vector>

namespace vdbpack {

/// A collision point of a blocked trial.
struct Contact {
    Vec3d offset;  ///< centre of the colliding voxel minus the pellet's COM, in voxels
    Vec3d normal;  ///< normal of the contact face, pointing into the pellet (unit, axis-aligned)
};

/// The operations a motion model may use during one turn of one pellet. Every trial is
/// checked exactly against the container and all other pellets.
class TurnContext {
public:
    virtual ~TurnContext() = default;

    /// @return the random stream of this pellet in this step
    virtual StepRandom& random() = 0;
    /// @return the run's packing parameters
    virtual const PackParams& params() const = 0;

    /// Try a unit move of one voxel along @a axis (0 = x, 1 = y, 2 = z) in direction
    /// @a sign (+1 or -1). The rebounding rule is the model's business, not applied here.
    /// @param contacts  when not null and the move is blocked, receives every collision point
    /// @return true when the move was carried out
    virtual bool tryMove(int axis, int sign, std::vector<Contact>* contacts = nullptr) = 0;

    /// Try a rotation by @a angle (radians) about the world-space unit @a axis through the
    /// COM. @return true when carried out
    virtual bool tryRotate(const Vec3d& axis, double angle) = 0;

    /// The collision points that a gravity trial (one voxel down) from the pose the pellet
    /// had when this turn began finds, whatever the turn has done since, into @a out
    /// (cleared first; empty when that trial is free). Lets a model gather the contacts of
    /// its first, blocked gravity trial only once it needs them.
    virtual void startContactsBelow(std::vector<Contact>& out) = 0;

    /// @return the largest rotation angle (radians) for which no point of the pellet
    ///         sweeps more than params().rotationCap voxels
    virtual double maxRotationAngle() const = 0;

    /// @return the pellet's bounding radius in voxels
    virtual double boundingRadiusVoxels() const = 0;
};

class MotionModel {
public:
    virtual ~MotionModel() = default;
    /// @return the mode name ("walk", "cgp")
    virtual const char* name() const = 0;
    /// Play one turn of a pellet that has touched something before.
    virtual void turn(TurnContext& ctx) const = 0;
};

/// @return the model for @a mode
std::unique_ptr<MotionModel> makeMotionModel(PackMode mode);

/// One random-walk turn (spec 5.1): a random lattice direction split into unit moves, and
/// with walk_rotation_probability a random rotation. The walk model is this; cgp uses it
/// for its taps.
void walkTurn(TurnContext& ctx);

/// One slide trial of cgp in horizontal direction @a dir (0..7, counter-clockwise from +x:
/// the 8 neighbours in the xy plane): up to @a reach sideways steps, each followed by a
/// gravity trial; a slope of 1 in n is found within n steps. @return true when a gravity
/// trial succeeded (the pellet went down); otherwise the sideways steps are undone in
/// reverse order, back along the path taken. Every pose on that path was free against
/// the step's occupancy, so the undo always succeeds and the pellet ends where it began.
bool slideTrial(TurnContext& ctx, uint32_t dir, int reach);

/// Original DigiPac random walk (spec 5.1).
class WalkModel final : public MotionModel {
public:
    const char* name() const override { return "walk"; }
    void turn(TurnContext& ctx) const override;
};

/// DigiCGP collision-guided packing (spec 5.2).
class CgpModel final : public MotionModel {
public:
    const char* name() const override { return "cgp"; }
    void turn(TurnContext& ctx) const override;
};

} // namespace vdbpack
