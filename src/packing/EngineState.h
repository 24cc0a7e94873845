/// @file packing/EngineState.h
/// @brief The engine's per-pellet state and per-turn proposal (private to src/packing),
/// shared by the turn (Turn.h), the commit phase (Commit.h), the feeder (Feeder.h) and
/// the run loop (Packer.cpp).
#pragma once

#include <vdbpack/Types.h>
#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/packing/Packer.h>
#include <vdbpack/shape/Shape.h>

#include <algorithm>
#include <array>
#include <cstdint>

namespace vdbpack::detail {

inline bool sameIjk(const Ijk& a, const Ijk& b) { return a.i == b.i && a.j == b.j && a.k == b.k; }

/// The columns lo .. hi about the anchor, along x and along y alike, that the bounding
/// sphere of a pellet at its anchor pose reaches (PosedColumns' index box; the same for
/// every rotation). The lock test and the feeder's orifice use this box, not the solid's
/// (which spans only the columns the body's box reaches, and turns with the pellet).
struct Reach {
    int32_t lo = 0, hi = -1;
};

/// One pellet in the column.
struct PelletState {
    int id = 0;
    int kind = 0;
    const Shape* shape = nullptr;
    Ijk anchor;                 ///< voxel holding the COM (the COM is at its centre)
    Quatd rotation = Quatd::Identity();
    VoxelSet solid;             ///< voxels relative to the anchor
    PelletStatus status = PelletStatus::Falling;
    int32_t refK = 0;           ///< settling reference height (voxel index of the COM)
    Reach reach;                ///< columns about the anchor that the bounding sphere reaches
    int still = 0;              ///< steps since the pellet last sank below the reference
};

/// One turn's outcome, computed against the state at the start of the step.
struct Proposal {
    Ijk anchor;
    Quatd rotation;
    bool rotated = false;
    bool touched = false;
    VoxelSet solid;    ///< new solid when rotated
    VoxelSet scratch;  ///< rotation trial storage
    int64_t rotationsTried = 0, rotationsDone = 0;
    /// Voxels that blocked this pellet's recent trials (kept across steps). A trial pose
    /// that holds one of them while it is still occupied by another body is blocked, and
    /// is rejected without the full probe: the answer is the probe's, only sooner.
    std::array<Ijk, 8> blockers{};
    int blockerCount = 0, blockerNext = 0;
};

/// An inclusive index box.
struct Box {
    int32_t lo[3], hi[3];
    /// @return true when the boxes overlap or touch (a face apart)
    bool touches(const Box& o) const
    {
        for (int a = 0; a < 3; ++a)
            if (hi[a] + 1 < o.lo[a] || o.hi[a] + 1 < lo[a]) return false;
        return true;
    }
};

/// @return the index box of @a s placed at @a at
inline Box boxOf(const VoxelSet& s, const Ijk& at)
{
    return Box{{s.i0() + at.i, s.j0() + at.j, s.kMin() + at.k},
               {s.i0() + s.ni() - 1 + at.i, s.j0() + s.nj() - 1 + at.j, s.kMax() + at.k}};
}

/// @return the pose (in the lattice frame, COM at the anchor voxel's centre) that a
///         body's solid relative to its anchor is voxelised at
inline Pose anchorPose(const Quatd& rotation, double h)
{
    Pose pose;
    pose.com = Vec3d::Constant(voxelCentre(0, h));
    pose.rotation = rotation;
    return pose;
}

/// @return the Reach of @a shape on the lattice of edge @a h
inline Reach sphereReach(const Shape& shape, double h)
{
    const PosedColumns cols(shape, anchorPose(Quatd::Identity(), h), h);
    return {cols.i0(), cols.i1()};
}

/// @return the box of the columns that the pellet's bounding sphere reaches, over the
///         heights of its solid
inline Box reachBoxOf(const PelletState& st)
{
    return Box{{st.anchor.i + st.reach.lo, st.anchor.j + st.reach.lo, st.solid.kMin() + st.anchor.k},
               {st.anchor.i + st.reach.hi, st.anchor.j + st.reach.hi, st.solid.kMax() + st.anchor.k}};
}

} // namespace vdbpack::detail
