/// @file packing/CgpModel.cpp
/// @brief Collision-guided packing, DigiCGP: gravity, taps, support-based tipping, the
/// descent along what the contacts allow (or the paper's guided move), slides, and the
/// turns that the contacts to the sides steer (docs/engine.md, "The cgp turn").
#include "packing/Models.h"
#include "packing/Descent.h"
#include "packing/Moves.h"
#include "packing/Support.h"

#include <algorithm>
#include <cmath>

namespace vdbpack::detail {

namespace {

/// @return the sum of r x n over @a contacts (voxels)
Vec3d torqueOf(const std::vector<Contact>& contacts)
{
    Vec3d t = Vec3d::Zero();
    for (const Contact& c : contacts) t += c.offset.cross(c.normal);
    return t;
}

/// Turn about the COM along @a torque by a random angle up to the cap (with retries).
void turnAlong(TurnContext& ctx, const Vec3d& torque)
{
    const double tn = torque.norm();
    if (tn == 0) return;
    const double angle = ctx.random().uniform() * capAngle(ctx, 0.0);
    rotateWithRetries(ctx, torque / tn, Vec3d::Zero(), angle, TurnContext::ANY_RISE);
}

/// The paper's guided move: the net force of the contacts below (each along the line from
/// the contact to the COM), divided by its largest component, gives each axis the chance of
/// a unit move, one step of them, the vertical one first (an upward one with p_r). The
/// contacts of the sideways moves that are blocked are appended to @a side.
void guidedMove(TurnContext& ctx, const std::vector<Contact>& below, std::vector<Contact>& side)
{
    Vec3d force = Vec3d::Zero();
    for (const Contact& c : below) {
        const double len = c.offset.norm();
        if (len > 0) force -= c.offset / len;
    }
    const double largest = force.cwiseAbs().maxCoeff();
    if (largest == 0) return;
    static constexpr int ORDER[3] = {2, 0, 1};
    for (int v = 0; v < ctx.stepVoxels(); ++v)
        for (int axis : ORDER) {
            const double p = force[axis] / largest;
            if (ctx.random().uniform() < std::abs(p)) moveWithRebound(ctx, axis, p > 0 ? 1 : -1, axis == 2 ? nullptr : &side);
        }
}

class CgpModel final : public MotionModel {
public:
    void turn(TurnContext& ctx) const override;
};

void CgpModel::turn(TurnContext& ctx) const
{
    const PackParams& params = ctx.params();
    const CgpParams& cgp = params.cgp;
    const double h = ctx.voxelSize();

    // 1. Gravity trial: a fall of up to one step. Any fall is the turn's whole translation
    //    (free fall, or sliding down what was just uncovered).
    const int n = ctx.stepVoxels();
    if (ctx.moveAlongZ(-1, n) > 0) return;

    // 2. A tap: the gentle tapping of the experiments, as a vibration of the pellet.
    StepRandom& rng = ctx.random();
    if (rng.chance(cgp.tapProbability)) {
        vibrationTap(ctx);
        return;
    }

    // 3. The contacts below. With support-based tipping a pellet tips over about the edge
    //    of its support when its COM lies outside it; the paper read literally turns it
    //    along the torque of every contact below instead, about the COM.
    thread_local std::vector<Contact> below, side;
    ctx.contactsBelow(below);
    if (cgp.tipping == CgpTipping::Support) {
        const Tip tip = supportTip(below, cgp.tipMargin / h, rng);
        if (tip.needed && tipOver(ctx, tip)) return;
    } else {
        turnAlong(ctx, torqueOf(below));
    }

    // 4. The descent: gravity projected onto the motions the contacts allow (below and to
    //    the four sides), so that a pellet rolls down a slope, along a wall or a groove,
    //    and stops where its contacts cradle it. The paper read literally moves it along
    //    the net push of its contacts below instead, after the slide (guidedMove()).
    side.clear();
    if (cgp.translation == CgpTranslation::Descent && descend(ctx, below, side)) return;

    // 5. A slide trial: gravity's sideways part where the digitised contacts balance it
    //    (a flat face on a shallow slope).
    const int reach = std::max(1, int(std::lround(cgp.slideReach / h)));
    if (rng.chance(cgp.slideProbability) && slideTrial(ctx, rng.below(8), reach)) return;
    if (cgp.translation == CgpTranslation::Guided) guidedMove(ctx, below, side);

    // 6. The contacts to the sides (walls, tubes, neighbours) turn the pellet about its
    //    COM along their torque, so that it comes to lie flush.
    turnAlong(ctx, torqueOf(side));
}

} // namespace

std::unique_ptr<MotionModel> makeCgpModel() { return std::make_unique<CgpModel>(); }

} // namespace vdbpack::detail
