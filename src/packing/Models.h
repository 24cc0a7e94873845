/// @file packing/Models.h
/// @brief Factories of the motion models, for the table in MotionModels.cpp (private).
#pragma once

#include <vdbpack/packing/MotionModel.h>

#include <memory>

namespace vdbpack::detail {

/// The random walk of DigiPac: WalkModel.cpp.
std::unique_ptr<MotionModel> makeWalkModel();
/// Collision-guided packing, DigiCGP: CgpModel.cpp.
std::unique_ptr<MotionModel> makeCgpModel();

} // namespace vdbpack::detail
