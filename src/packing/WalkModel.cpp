/// @file packing/WalkModel.cpp
/// @brief The random walk of DigiPac (docs/engine.md, "The walk turn").
#include "packing/Models.h"
#include "packing/Moves.h"

namespace vdbpack::detail {

namespace {

class WalkModel final : public MotionModel {
public:
    void turn(TurnContext& ctx) const override { walkTurn(ctx, ctx.params().walk.rotationProbability); }
};

} // namespace

std::unique_ptr<MotionModel> makeWalkModel() { return std::make_unique<WalkModel>(); }

} // namespace vdbpack::detail
