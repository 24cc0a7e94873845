/// @file packing/Turn.h
/// @brief The engine's TurnContext: the trials of one pellet in one step, checked exactly
/// against the occupancy at the start of the step (private to src/packing).
///
/// Unit moves probe only the voxels the pellet newly occupies; rotations re-voxelise the
/// shape at the new orientation and probe every voxel the pellet did not hold. The
/// pellet's own start voxels are still set in the occupancy and are skipped once the trial
/// pose differs from the start. Reads only: turns of different pellets run in parallel.
#pragma once

#include "packing/EngineState.h"
#include "packing/Occupancy.h"

#include <vdbpack/packing/MotionModel.h>

namespace vdbpack::detail {

class EngineTurn final : public TurnContext {
public:
    /// @param stepVoxels  unit moves of this step (stepVoxels())
    EngineTurn(const Occupancy& occ, const PelletState& st, Proposal& p, StepRandom& rng, const PackParams& params,
               double h, int stepVoxels);

    StepRandom& random() override { return mRng; }
    const PackParams& params() const override { return mParams; }
    double voxelSize() const override { return mH; }
    int stepVoxels() const override { return mStepVoxels; }
    double boundingRadiusVoxels() const override { return mSt.shape->boundingRadius() / mH; }

    bool tryMove(int axis, int sign, std::vector<Contact>* contacts) override;
    int moveAlongZ(int sign, int n, const std::function<bool()>& attempt) override;
    bool tryRotate(const Vec3d& axis, double angle, const Vec3d& pivot, int maxRise, Vec3d* blocker) override;
    bool tryTranslate(const Ijk& d) override;
    void contactsOf(int axis, int sign, std::vector<Contact>& out) override;

private:
    const VoxelSet& current() const { return mP.rotated ? mP.solid : mSt.solid; }
    /// The pellet's own start voxels must be skipped once the trial pose differs from the
    /// start (they are still set in the occupancy); before that the difference excludes them.
    const VoxelSet* selfOrNull() const { return (!mP.rotated && sameIjk(mP.anchor, mSt.anchor)) ? nullptr : &mSt.solid; }

    /// Remember a voxel that blocked a trial (a small ring buffer, no duplicates).
    void noteBlocker(const Ijk& b);
    /// @return a remembered blocker that lies in the trial pose (@a inTrial) and is
    /// occupied by another body now, or nullptr. The full probe would then find it (or another
    /// blocker first): it visits every occupied voxel of the trial pose that is not the
    /// current pose (free, so it holds no other body) and not this pellet's own voxels.
    template <typename InTrial>
    const Ijk* knownBlocker(InTrial&& inTrial) const;

    const Occupancy& mOcc;
    const PelletState& mSt;
    Proposal& mP;
    StepRandom& mRng;
    const PackParams& mParams;
    double mH;
    int mStepVoxels;
};

} // namespace vdbpack::detail
