/// @file grid/GridBuild.cpp
/// @brief OpenVDB set-up, the lattice transform shared by every grid, and the builders of
/// the pellet_id, container and density grids.
///
/// Every builder fills z-runs leaf by leaf (one leaf lookup per 8 voxels of a run, then
/// direct offsets into the leaf), builds partial trees in parallel with TBB and merges
/// them. The partial trees cover disjoint voxels, so the merged tree does not depend on
/// how TBB split the work: the output is deterministic.
#include <vdbpack/BedVdbKeys.h>
#include <vdbpack/grid/Grids.h>

#include <vdbpack/Error.h>

#include <openvdb/tree/ValueAccessor.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <tuple>

namespace vdbpack {

void initOpenVdb()
{
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr latticeTransform(double h)
{
    auto xform = openvdb::math::Transform::createLinearTransform(h);
    xform->postTranslate(openvdb::Vec3d(0.5 * h));
    return xform;
}

namespace detail {

/// Set voxels (i, j, z0..z1) active with @a value, one leaf lookup per leaf the run crosses.
template <typename AccessorT, typename ValueT>
void fillRun(AccessorT& acc, int32_t i, int32_t j, int32_t z0, int32_t z1, const ValueT& value)
{
    using LeafT = typename AccessorT::TreeType::LeafNodeType;
    constexpr int32_t MASK = int32_t(LeafT::DIM) - 1;
    for (int32_t z = z0; z <= z1;) {
        const openvdb::Coord xyz(i, j, z);
        LeafT* leaf = acc.touchLeaf(xyz);
        const int32_t zEnd = std::min(z1, (z & ~MASK) + MASK);
        // z is the fastest index inside a leaf: the run is contiguous in offsets.
        openvdb::Index offset = LeafT::coordToOffset(xyz);
        for (; z <= zEnd; ++z, ++offset) leaf->setValueOn(offset, value);
    }
}

/// Index box of a voxel set (inclusive).
struct IndexBox {
    int32_t i0, i1, j0, j1, k0, k1;
    bool overlaps(const IndexBox& o) const
    {
        return i0 <= o.i1 && o.i0 <= i1 && j0 <= o.j1 && o.j0 <= j1 && k0 <= o.k1 && o.k0 <= k1;
    }
};

struct OverlapPair {
    size_t a, b;  ///< indices into solids, a < b
    size_t count; ///< shared voxels
};

/// Throw Error naming the first pair (in index order) of solids that share a voxel.
void checkDisjoint(const std::vector<const VoxelSet*>& solids)
{
    // Boxes of the non-empty solids, swept along i.
    std::vector<size_t> order;
    std::vector<IndexBox> boxes(solids.size());
    for (size_t n = 0; n < solids.size(); ++n) {
        const VoxelSet* s = solids[n];
        if (!s || s->empty()) continue;
        boxes[n] = {s->i0(), s->i0() + s->ni() - 1, s->j0(), s->j0() + s->nj() - 1, s->kMin(), s->kMax()};
        order.push_back(n);
    }
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return std::tie(boxes[a].i0, a) < std::tie(boxes[b].i0, b);
    });

    tbb::enumerable_thread_specific<std::vector<OverlapPair>> found;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, order.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
        auto& local = found.local();
        for (size_t p = r.begin(); p != r.end(); ++p) {
            const size_t a = order[p];
            for (size_t q = p + 1; q < order.size() && boxes[order[q]].i0 <= boxes[a].i1; ++q) {
                const size_t b = order[q];
                if (!boxes[a].overlaps(boxes[b])) continue;
                const size_t count = solids[a]->overlapCount(*solids[b]);
                if (count > 0) local.push_back({std::min(a, b), std::max(a, b), count});
            }
        }
    });

    std::vector<OverlapPair> pairs;
    for (const auto& local : found) pairs.insert(pairs.end(), local.begin(), local.end());
    if (pairs.empty()) return;
    const OverlapPair first = *std::min_element(pairs.begin(), pairs.end(), [](const OverlapPair& x, const OverlapPair& y) {
        return std::tie(x.a, x.b) < std::tie(y.a, y.b);
    });
    std::string msg = "pellets " + std::to_string(first.a + 1) + " and " + std::to_string(first.b + 1) +
                      " share " + std::to_string(first.count) + " voxel" + (first.count == 1 ? "" : "s");
    if (pairs.size() > 1) msg += " (" + std::to_string(pairs.size() - 1) + " other pairs of pellets overlap too)";
    throw Error(msg + ": the pellet_id grid needs disjoint solids");
}

/// parallel_reduce body: each task fills its own tree with @a fill(range, tree); join
/// merges the trees. The parts must cover disjoint voxels (then the order of the joins
/// does not change the result).
template <typename TreeT, typename RangeT, typename FillT>
class TreeReducer {
public:
    TreeReducer(const FillT& fill, const typename TreeT::ValueType& background)
        : mFill(&fill), mTree(std::make_shared<TreeT>(background)) {}
    TreeReducer(TreeReducer& other, tbb::split)
        : mFill(other.mFill), mTree(std::make_shared<TreeT>(other.mTree->background())) {}

    void operator()(const RangeT& range) { (*mFill)(range, *mTree); }
    void join(TreeReducer& other)
    {
        // Merge the smaller tree into the larger one: merge moves whole leaves.
        if (mTree->leafCount() < other.mTree->leafCount()) std::swap(mTree, other.mTree);
        mTree->merge(*other.mTree, openvdb::MERGE_ACTIVE_STATES);
    }
    typename TreeT::Ptr tree() const { return mTree; }

private:
    const FillT* mFill;
    typename TreeT::Ptr mTree;
};

template <typename TreeT, typename RangeT, typename FillT>
typename TreeT::Ptr reduceTrees(const RangeT& range, const typename TreeT::ValueType& background, const FillT& fill)
{
    TreeReducer<TreeT, RangeT, FillT> reducer(fill, background);
    tbb::parallel_reduce(range, reducer);
    return reducer.tree();
}

} // namespace detail

openvdb::Int32Grid::Ptr buildPelletIdGrid(const std::vector<const VoxelSet*>& solids, double h)
{
    using TreeT = openvdb::Int32Tree;
    initOpenVdb();
    if (!(h > 0)) throw Error("buildPelletIdGrid: voxel size must be > 0 mm, got " + std::to_string(h));

    // Overlaps first: with disjoint solids every voxel has one value, whatever the order.
    detail::checkDisjoint(solids);

    // Partial trees over ranges of pellets, merged pairwise.
    using RangeT = tbb::blocked_range<size_t>;
    auto fill = [&](const RangeT& r, TreeT& part) {
        openvdb::tree::ValueAccessor<TreeT> acc(part);
        for (size_t n = r.begin(); n != r.end(); ++n) {
            if (!solids[n]) continue;
            const int32_t id = int32_t(n + 1);
            solids[n]->forEachRun([&](int32_t i, int32_t j, int32_t z0, int32_t z1) {
                detail::fillRun(acc, i, j, z0, z1, id);
            });
        }
    };
    auto tree = detail::reduceTrees<TreeT>(RangeT(0, solids.size(), 8), 0, fill);

    auto grid = openvdb::Int32Grid::create(tree);
    grid->setName(vdbkeys::PELLET_ID);
    grid->setTransform(latticeTransform(h));
    grid->setGridClass(openvdb::GRID_UNKNOWN);
    return grid;
}

openvdb::BoolGrid::Ptr buildObstacleGrid(const Container& container, double h)
{
    using TreeT = openvdb::BoolTree;
    initOpenVdb();
    if (!(h > 0)) throw Error("buildObstacleGrid: voxel size must be > 0 mm, got " + std::to_string(h));

    // Index range of the voxel centres inside the bounds, one voxel wider on each side
    // against rounding (obstacleRuns reports nothing outside the bounds anyway).
    const Bounds b = container.bounds();
    auto lo = [h](double x) { return int32_t(std::floor(x / h - 0.5)); };
    auto hi = [h](double x) { return int32_t(std::ceil(x / h - 0.5)); };
    const int32_t iLo = lo(b.min.x()), iHi = hi(b.max.x());
    const int32_t jLo = lo(b.min.y()), jHi = hi(b.max.y());
    const int32_t kLo = lo(b.min.z()), kHi = hi(b.max.z());
    const int n = kHi - kLo + 1;
    const double z0 = voxelCentre(kLo, h);

    // Slabs of whole leaves along i, so that the partial trees never share a leaf.
    constexpr int32_t SLAB = int32_t(TreeT::LeafNodeType::DIM);
    const int32_t slab0 = iLo >= 0 ? iLo / SLAB : -((-iLo + SLAB - 1) / SLAB);
    const int32_t slabCount = iHi >= iLo ? (iHi - slab0 * SLAB) / SLAB + 1 : 0;

    using RangeT = tbb::blocked_range<int32_t>;
    auto fill = [&](const RangeT& r, TreeT& part) {
        openvdb::tree::ValueAccessor<TreeT> acc(part);
        std::vector<Span> runs;
        const int32_t iBegin = std::max(iLo, (slab0 + r.begin()) * SLAB);
        const int32_t iEnd = std::min(iHi + 1, (slab0 + r.end()) * SLAB);
        for (int32_t i = iBegin; i < iEnd; ++i) {
            const double x = voxelCentre(i, h);
            for (int32_t j = jLo; j <= jHi; ++j) {
                runs.clear();
                container.obstacleRuns(x, voxelCentre(j, h), z0, h, n, runs);
                for (const Span& s : runs) {
                    const int32_t k0 = std::max(s.z0, 0), k1 = std::min(s.z1, n - 1);
                    if (k0 <= k1) detail::fillRun(acc, i, j, kLo + k0, kLo + k1, true);
                }
            }
        }
    };
    auto tree = detail::reduceTrees<TreeT>(RangeT(0, std::max(slabCount, 0), 1), false, fill);

    // Full leaves (the base, thick walls) become constant tiles.
    tree->prune();

    auto grid = openvdb::BoolGrid::create(tree);
    grid->setName(vdbkeys::CONTAINER);
    grid->setTransform(latticeTransform(h));
    grid->setGridClass(openvdb::GRID_UNKNOWN);
    return grid;
}

openvdb::FloatGrid::Ptr buildDensityGrid(const openvdb::Int32Grid& pelletId)
{
    initOpenVdb();
    // Topology copy: active tiles and voxels get 1, everything else the background 0.
    auto tree = std::make_shared<openvdb::FloatTree>(pelletId.tree(), 0.0f, 1.0f, openvdb::TopologyCopy());
    auto grid = openvdb::FloatGrid::create(tree);
    grid->setName(vdbkeys::DENSITY);
    grid->setTransform(pelletId.transform().copy());
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    return grid;
}

} // namespace vdbpack
