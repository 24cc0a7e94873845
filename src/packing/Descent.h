/// @file packing/Descent.h
/// @brief The descent move (cgp; private to src/packing): gravity's motion of a pellet held
/// by frictionless contacts. Each contact pushes along the line from the contact to the
/// COM (the paper's translation force); the pellet moves along the projection of gravity
/// onto the motions that move it away from no contact: down when it is free, along a
/// slope when one contact holds it, along a groove when two do, not at all when its
/// contacts cradle it.
#pragma once

#include <vdbpack/packing/MotionModel.h>

#include <vector>

namespace vdbpack::detail {

/// @return the projection of gravity (-z, unit) onto the cone of motions v with v . n >= 0
///         for every unit normal n of @a normals; zero when the contacts hold the pellet
Vec3d descentDirection(const std::vector<Vec3d>& normals);

/// The unit contact normals of @a contacts, one per contact patch (colliding voxels that
/// touch, 26-neighbours, are one patch): along the line from the patch's centroid, the
/// contact point, to the COM; appended to @a out. A normal per voxel instead would spread
/// over the patch (a few voxels wide wherever two digitised surfaces meet) and hold a
/// pellet as friction would.
void contactNormals(const std::vector<Contact>& contacts, std::vector<Vec3d>& out);

/// One descent move: the contacts below (@a below, the blocked gravity trial) and those of
/// the four sideways unit moves (appended to @a side, with the normal of the face each move
/// pushed against) give the direction (descentDirection()); the pellet moves along it by a
/// step times its length (a free fall's step on a vertical path, less on a slope), each
/// component rounded at random with the odds that keep its mean.
/// @return true when the pellet moved
bool descend(TurnContext& ctx, const std::vector<Contact>& below, std::vector<Contact>& side);

} // namespace vdbpack::detail
