/// @file packing/MotionModels.cpp
/// @brief The walk and cgp motion models of spec section 5.
#include <vdbpack/packing/MotionModel.h>

#include <cassert>
#include <cmath>

namespace vdbpack {

std::unique_ptr<MotionModel> makeMotionModel(PackMode mode)
{
    if (mode == PackMode::Walk) return std::make_unique<WalkModel>();
    return std::make_unique<CgpModel>();
}

namespace {

/// Carry out a unit move, applying the rebounding rule to upward moves.
bool moveWithRebound(TurnContext& ctx, int axis, int sign)
{
    if (axis == 2 && sign > 0 && !ctx.random().chance(ctx.params().reboundProbability)) return false;
    return ctx.tryMove(axis, sign);
}

/// The 8 sideways (horizontal) lattice directions.
constexpr int SIDE_X[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int SIDE_Y[8] = {0, 1, 1, 1, 0, -1, -1, -1};

} // namespace

void WalkModel::turn(TurnContext& ctx) const
{
    walkTurn(ctx);
}

void walkTurn(TurnContext& ctx)
{
    // Pick one of the 26 lattice directions and split it into orthogonal unit moves.
    StepRandom& rng = ctx.random();
    uint32_t d = rng.below(26);
    if (d >= 13) ++d; // skip (0, 0, 0), the 14th of the 27 offsets
    const int comp[3] = {int(d % 3) - 1, int((d / 3) % 3) - 1, int(d / 9) - 1};
    for (int axis = 0; axis < 3; ++axis)
        if (comp[axis] != 0) moveWithRebound(ctx, axis, comp[axis]);

    // Random rotation: random axis, angle uniform up to the swept-distance cap.
    if (rng.chance(ctx.params().walkRotationProbability)) {
        const Vec3d axis = rng.unitVector();
        const double angle = (2.0 * rng.uniform() - 1.0) * ctx.maxRotationAngle();
        if (angle != 0.0) ctx.tryRotate(axis, angle);
    }
}

bool slideTrial(TurnContext& ctx, uint32_t dir, int reach)
{
    const int d[2] = {SIDE_X[dir], SIDE_Y[dir]};
    // The path is derived from two counts: each whole sideways step is an x move then a
    // y move (either absent when that component is 0), and a blocked diagonal step may
    // have made its x move only.
    int steps = 0;
    bool xOnly = false;
    while (steps < reach) {
        if (d[0] != 0 && !ctx.tryMove(0, d[0])) break;
        if (d[1] != 0 && !ctx.tryMove(1, d[1])) {
            xOnly = d[0] != 0;
            break;
        }
        ++steps;
        if (ctx.tryMove(2, -1)) return true;
    }
    auto back = [&](int axis) {
        if (d[axis] == 0) return;
        [[maybe_unused]] const bool ok = ctx.tryMove(axis, -d[axis]);
        assert(ok && "a slide undo step was blocked on the way it came");
    };
    if (xOnly) back(0);
    for (; steps > 0; --steps) {
        back(1);
        back(0);
    }
    return false;
}

void CgpModel::turn(TurnContext& ctx) const
{
    // 1. Gravity trial; success is the whole translation of the turn (free fall). Its
    //    contacts are gathered only when the guided move below needs them.
    if (ctx.tryMove(2, -1)) return;

    StepRandom& rng = ctx.random();
    // Taps and slides (our choices, docs/engine.md). The contact forces alone make a quench:
    // a pellet stops in the first seat where they balance and a hop brings it straight
    // back, so beds stay far too loose. A tap is a random-walk turn (the tapping of the
    // experiments); a slide trial is gravity's sideways part, which the contact forces
    // lack when they balance (a pellet balanced on a point, on a shallow slope).
    if (rng.chance(ctx.params().tapProbability)) {
        walkTurn(ctx);
        return;
    }
    if (rng.chance(ctx.params().slideProbability) && slideTrial(ctx, rng.below(8), ctx.params().slideReach)) return;

    // 2. Forces along contact-to-COM lines from the contacts of the gravity trial, torques
    //    from the contact-face normals.
    thread_local std::vector<Contact> contacts;
    ctx.startContactsBelow(contacts);
    Vec3d force = Vec3d::Zero(), torque = Vec3d::Zero();
    for (const Contact& c : contacts) {
        const double len = c.offset.norm();
        if (len > 0) force -= c.offset / len;
        torque += c.offset.cross(c.normal);
    }

    // 3. Rotation about the torque axis, random angle up to the cap, halved on failure.
    //    It is tried first, at the pose whose contacts made the torque: after an upward
    //    hop the pellet would turn freely in the air (our choice, docs/engine.md).
    //    Torques below torque_threshold (relative to contacts x bounding radius) are the
    //    noise of a digitised face lying flat on another, not a real lever: no rotation.
    const double tn = torque.norm();
    const double lever = double(contacts.size()) * ctx.boundingRadiusVoxels();
    if (tn > 0 && tn > ctx.params().torqueThreshold * lever) {
        const Vec3d axis = torque / tn;
        double angle = rng.uniform() * ctx.maxRotationAngle();
        for (int attempt = 0; attempt <= ctx.params().rotationRetries && angle > 0; ++attempt) {
            if (ctx.tryRotate(axis, angle)) break;
            angle *= 0.5;
        }
    }

    // 4. Move probabilities: the net force divided by its largest component.
    const double largest = force.cwiseAbs().maxCoeff();
    bool hopped = false;
    if (largest > 0) {
        for (int axis = 0; axis < 3; ++axis) {
            const double p = force[axis] / largest;
            const double u = rng.uniform(); // drawn for every axis: streams stay aligned
            if (u < std::abs(p) && moveWithRebound(ctx, axis, p > 0 ? 1 : -1) && axis == 2 && p > 0) hopped = true;
        }
    }
    // Hop drift (our choice): a pellet that hopped is off its seat for a moment; one random
    // sideways step lets it come down elsewhere, as p_r's tapping should (without it p_r
    // barely changes a cgp bed).
    if (hopped && rng.chance(ctx.params().hopDrift)) {
        const uint32_t dir = rng.below(8);
        if (SIDE_X[dir] == 0 || ctx.tryMove(0, SIDE_X[dir])) {
            if (SIDE_Y[dir] != 0) ctx.tryMove(1, SIDE_Y[dir]);
        }
    }
}

} // namespace vdbpack
