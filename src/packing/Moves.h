/// @file packing/Moves.h
/// @brief Moves the motion models share (private to src/packing): lattice moves split
/// vertical first, the random walk's turn, slide trials, taps, and rotations with their
/// caps and retries. Each works through a TurnContext only, so the tests drive them with a
/// hand-made context (tests/packing/MotionModelTest.cpp).
#pragma once

#include <vdbpack/packing/MotionModel.h>

#include <cstdint>
#include <vector>

namespace vdbpack::detail {

/// The 8 sideways (horizontal) lattice directions, counter-clockwise from +x.
constexpr int SIDE_X[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int SIDE_Y[8] = {0, 1, 1, 1, 0, -1, -1, -1};

/// A unit move with the rebounding rule: an upward (+z) move is carried out only with p_r.
/// @param contacts  receives the collision points when the move is blocked (may be null)
/// @return true when the pellet moved
bool moveWithRebound(TurnContext& ctx, int axis, int sign, std::vector<Contact>* contacts = nullptr);

/// Move @a voxels times along the lattice direction @a dir (components -1, 0 or 1). Each
/// voxel of the move is split into its orthogonal unit moves, the vertical one first (the
/// paper splits a move into a vertical move followed by the horizontal one); upward moves
/// follow the rebounding rule; a blocked component is dropped for the rest of the move.
/// @param contacts  receives the collision points of blocked horizontal moves (may be null)
void latticeMove(TurnContext& ctx, const int dir[3], int voxels, std::vector<Contact>* contacts = nullptr);

/// One random-walk turn (docs/engine.md, "The walk turn"): one of the 26 lattice directions at random, moved one
/// step (stepVoxels() voxels) by latticeMove(), and with @a rotationProbability a random
/// rotation about the COM.
void walkTurn(TurnContext& ctx, double rotationProbability);

/// One slide trial in horizontal direction @a dir (0..7, SIDE_X/SIDE_Y): up to @a reach
/// sideways steps, each followed by a gravity trial; a slope of 1 in n is found within n
/// steps. @return true when a gravity trial succeeded (the pellet went down); otherwise the
/// sideways steps are undone in reverse order, back along the path taken. Every pose on
/// that path was free against the step's occupancy, so the undo always succeeds and the
/// pellet ends where it began.
bool slideTrial(TurnContext& ctx, uint32_t dir, int reach);

/// A tap as vibration (cgp): lift by up to tap_amplitude (each upward voxel with p_r, the
/// first blocked one ends the lift), a shift in a random horizontal direction by up to
/// tap_amplitude, with tap_rotation_probability a random turn in the air, then the fall
/// (as far as the lift and shift can have opened, and one step more).
void vibrationTap(TurnContext& ctx);

/// @return the largest rotation angle (radians) about a pivot @a pivotDistance voxels from
///         the COM for which no point of the pellet sweeps more than rotation_cap
double capAngle(const TurnContext& ctx, double pivotDistance);

/// A random rotation about the COM: uniform axis, angle uniform in [-cap, cap].
/// @return true when carried out
bool randomRotation(TurnContext& ctx);

/// Rotate about @a axis through @a pivot by @a angle, halving the angle when blocked, at
/// most rotation_retries times. With cgp's pivots on, a blocked trial is first retried
/// about the voxel that blocked it (a pellet leaning on a neighbour pivots about the
/// contact it leans on), accepted when the COM does not rise (a rise only with p_r).
/// @param maxRise  the most the COM may rise in the first trial of each retry (voxels)
/// @return true when one of the trials was carried out
bool rotateWithRetries(TurnContext& ctx, const Vec3d& axis, const Vec3d& pivot, double angle, int maxRise);

} // namespace vdbpack::detail
