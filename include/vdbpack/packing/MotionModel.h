/// @file packing/MotionModel.h
/// @brief Motion models: what one pellet does in one turn (docs/engine.md, "The cgp turn" and "The walk turn"). The engine
/// (packing/Packer.h) feeds, steps, checks overlaps and commits; a model only decides
/// which unit moves and rotations to try, through a TurnContext. A new model is a new
/// subclass and one row of motionModels(); the engine does not change.
#pragma once

#include <vdbpack/Types.h>
#include <vdbpack/packing/PackParams.h>
#include <vdbpack/packing/Random.h>

#include <climits>
#include <functional>
#include <memory>
#include <string>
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
    /// No limit on how far a rotation may raise the COM.
    static constexpr int ANY_RISE = INT_MAX;

    virtual ~TurnContext() = default;

    /// @return the random stream of this pellet in this step
    virtual StepRandom& random() = 0;
    /// @return the run's packing parameters
    virtual const PackParams& params() const = 0;
    /// @return the voxel edge h (mm)
    virtual double voxelSize() const = 0;
    /// @return the unit moves a pellet makes in this step (stepVoxels(): step_length / h)
    virtual int stepVoxels() const = 0;
    /// @return the pellet's bounding radius in voxels
    virtual double boundingRadiusVoxels() const = 0;

    /// Try a unit move of one voxel along @a axis (0 = x, 1 = y, 2 = z) in direction
    /// @a sign (+1 or -1). The rebounding rule is the model's business, not applied here.
    /// @param contacts  when not null and the move is blocked, receives (appended) every
    ///                  collision point, with the normal of the face the move pushed against
    /// @return true when the move was carried out
    virtual bool tryMove(int axis, int sign, std::vector<Contact>* contacts = nullptr) = 0;

    /// Up to @a n unit moves along z in direction @a sign, one after another, stopping at
    /// the first blocked one: tryMove(2, sign) at each of the n places of the sequence
    /// where @a attempt (when given; it is called once per place, in order, until the first
    /// blocked move) returns true, the others skipped (a tap's lift, whose upward moves
    /// each happen with p_r). The engine finds how far the pellet can go in one pass over
    /// its columns, with the same outcome.
    /// @return the moves made
    virtual int moveAlongZ(int sign, int n, const std::function<bool()>& attempt = {})
    {
        int moved = 0;
        for (int s = 0; s < n; ++s) {
            if (attempt && !attempt()) continue;
            if (!tryMove(2, sign)) break;
            ++moved;
        }
        return moved;
    }

    /// Try a rotation by @a angle (radians) about the world-space unit @a axis through the
    /// point @a pivot (offset from the COM, voxels; zero: about the COM). The new COM is
    /// rounded to the nearest voxel centre (the COM always sits on one).
    /// @param maxRise  the trial is refused when the COM would rise more than this (voxels)
    /// @param blocker  when not null and the trial is blocked by another body, receives the
    ///                 offset (voxels, from the COM) of a voxel that blocked it
    /// @return true when carried out
    virtual bool tryRotate(const Vec3d& axis, double angle, const Vec3d& pivot = Vec3d::Zero(),
                           int maxRise = ANY_RISE, Vec3d* blocker = nullptr) = 0;

    /// Try moving the pellet by @a d voxels at once (a small displacement: each component a
    /// few voxels at most), checked exactly against every other body.
    /// @return true when carried out
    virtual bool tryTranslate(const Ijk& d) = 0;

    /// The collision points of a unit move along @a axis in direction @a sign from the
    /// current pose, into @a out (cleared first; empty when that move is free); the move is
    /// not carried out. Their normals are those of the face the move pushes against
    /// (-sign along the axis).
    virtual void contactsOf(int axis, int sign, std::vector<Contact>& out) = 0;

    /// The collision points of a gravity trial (one voxel down) from the current pose, into
    /// @a out (cleared first; empty when that trial is free). Their normals are +z.
    void contactsBelow(std::vector<Contact>& out) { contactsOf(2, -1, out); }
};

class MotionModel {
public:
    virtual ~MotionModel() = default;
    /// Play one turn of a pellet that has touched something before.
    virtual void turn(TurnContext& ctx) const = 0;
};

/// One row of the motion-model table: the only place a model's name is written down.
struct MotionModelInfo {
    PackMode mode;
    const char* name;     ///< bed-file value of packing.mode
    const char* summary;  ///< one line for the help
    std::unique_ptr<MotionModel> (*make)();
};

/// @return every motion model, in the order of the documentation
const std::vector<MotionModelInfo>& motionModels();
/// @return the row of @a mode
const MotionModelInfo& motionModel(PackMode mode);
/// @return the row named @a name, or nullptr
const MotionModelInfo* findMotionModel(const std::string& name);
/// @return a new model for @a mode
std::unique_ptr<MotionModel> makeMotionModel(PackMode mode);

} // namespace vdbpack
