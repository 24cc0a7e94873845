/// @file packing/Moves.cpp
/// @brief Lattice moves, the walk's turn, slide trials, taps and rotations (docs/engine.md).
#include "packing/Moves.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace vdbpack::detail {

bool moveWithRebound(TurnContext& ctx, int axis, int sign, std::vector<Contact>* contacts)
{
    if (axis == 2 && sign > 0 && !ctx.random().chance(ctx.params().reboundProbability)) return false;
    return ctx.tryMove(axis, sign, contacts);
}

void latticeMove(TurnContext& ctx, const int dir[3], int voxels, std::vector<Contact>* contacts)
{
    bool open[3] = {dir[0] != 0, dir[1] != 0, dir[2] != 0};
    static constexpr int ORDER[3] = {2, 0, 1}; // vertical first
    for (int v = 0; v < voxels; ++v) {
        for (int axis : ORDER) {
            if (!open[axis]) continue;
            // An upward move refused by the rebounding rule is not a blocked one: only a
            // collision closes the component.
            if (axis == 2 && dir[2] > 0 && !ctx.random().chance(ctx.params().reboundProbability)) continue;
            if (!ctx.tryMove(axis, dir[axis], axis == 2 ? nullptr : contacts)) open[axis] = false;
        }
    }
}

void walkTurn(TurnContext& ctx, double rotationProbability)
{
    // One of the 26 lattice directions, moved one step.
    StepRandom& rng = ctx.random();
    uint32_t d = rng.below(26);
    if (d >= 13) ++d; // skip (0, 0, 0), the 14th of the 27 offsets
    const int dir[3] = {int(d % 3) - 1, int((d / 3) % 3) - 1, int(d / 9) - 1};
    latticeMove(ctx, dir, ctx.stepVoxels());
    if (rng.chance(rotationProbability)) randomRotation(ctx);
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

void vibrationTap(TurnContext& ctx)
{
    StepRandom& rng = ctx.random();
    const PackParams& params = ctx.params();
    // The amplitude in voxels, rounded at random to a neighbouring whole number with the
    // odds that keep its mean (a fixed rounding would make 0.75 and 1 mm the same tap at
    // 0.5 mm voxels).
    const double av = params.cgp.tapAmplitude / ctx.voxelSize();
    const int a = rng.roundAtRandom(av);
    // Lift.
    const int up = ctx.moveAlongZ(+1, a, [&] { return rng.chance(params.reboundProbability); });
    // Shift along the lattice line nearest to a random horizontal direction.
    const double phi = 2 * M_PI * rng.uniform(), dist = rng.uniform() * av;
    const int tx = int(std::lround(dist * std::cos(phi))), ty = int(std::lround(dist * std::sin(phi)));
    const int steps = std::max(std::abs(tx), std::abs(ty));
    for (int t = 1, x = 0, y = 0; t <= steps; ++t) {
        const int nx = int(std::lround(double(t) * tx / steps)), ny = int(std::lround(double(t) * ty / steps));
        if (nx != x && !ctx.tryMove(0, nx > x ? 1 : -1)) break;
        x = nx;
        if (ny != y && !ctx.tryMove(1, ny > y ? 1 : -1)) break;
        y = ny;
    }
    // Turn in the air, then fall.
    if (rng.chance(params.cgp.tapRotationProbability)) randomRotation(ctx);
    ctx.moveAlongZ(-1, up + steps + ctx.stepVoxels());
}

double capAngle(const TurnContext& ctx, double pivotDistance)
{
    const double r = pivotDistance + std::max(ctx.boundingRadiusVoxels(), 1.0);
    return ctx.params().rotationCap / ctx.voxelSize() / r;
}

bool randomRotation(TurnContext& ctx)
{
    StepRandom& rng = ctx.random();
    const Vec3d axis = rng.unitVector();
    const double angle = (2.0 * rng.uniform() - 1.0) * capAngle(ctx, 0.0);
    return angle != 0.0 && ctx.tryRotate(axis, angle);
}

bool rotateWithRetries(TurnContext& ctx, const Vec3d& axis, const Vec3d& pivot, double angle, int maxRise)
{
    const PackParams& params = ctx.params();
    const bool pivots = params.mode == PackMode::Cgp && params.cgp.pivots;
    for (int attempt = 0; attempt <= params.rotationRetries && angle > 0; ++attempt, angle *= 0.5) {
        Vec3d blocker(NAN, NAN, NAN);
        if (ctx.tryRotate(axis, angle, pivot, maxRise, &blocker)) return true;
        if (!pivots || std::isnan(blocker.x())) continue;
        const int rise = ctx.random().chance(params.reboundProbability) ? TurnContext::ANY_RISE : 0;
        if (ctx.tryRotate(axis, angle, blocker, rise)) return true;
    }
    return false;
}

} // namespace vdbpack::detail
