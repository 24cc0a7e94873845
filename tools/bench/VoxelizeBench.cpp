/// @file tools/bench/VoxelizeBench.cpp
/// @brief Time per pose of the voxeliser the engine's rotation trials use, for a mesh
/// pellet against analytic pellets of about the same voxel count.
///
/// usage: vdbpack_voxelize_bench MESH [--voxel MM] [--poses N] [--repeats N] [--seed S]
///
/// The analytic pellets are a ring with the mesh's outer diameter (largest xy extent)
/// and height (z extent) and the hole that gives it the mesh's volume, and an
/// equilateral solid cylinder of that volume. For every shape and each of N random
/// orientations (COM on a voxel centre, as the engine keeps it) it times, on one thread:
///   full     voxelizeInto() of the whole pose, reusing one VoxelSet;
///   trial    what EngineTurn::tryRotate() does for a free rotation with remembered
///            blockers: a PosedColumns, one contains() query, then voxelizeInto() with a
///            ColumnCheck that accepts every column;
///   blocked  a trial whose ColumnCheck stops at a random non-empty column (most
///            rotation trials are blocked), the random fraction the same for all shapes;
///   known    a trial ended by a remembered blocker: a PosedColumns and one contains()
///            query of a voxel of the pose.
/// The shapes take turns pose by pose, so that the load of a shared machine weighs on all
/// alike; each pose is timed --repeats times (after voxelising another pose: a shape may
/// keep the last pose it was asked for) and the fastest kept. The table gives the median
/// and the mean over poses, in microseconds of the thread's CPU time, and the mesh's
/// medians over the ring's. Figures, not pass/fail.
/// Only the public API is used, so the same file builds against an older library for a
/// before/after comparison. Target: tools/bench/CMakeLists.txt.
#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/shape/AnalyticShapes.h>
#include <vdbpack/shape/MeshShape.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <time.h>

using namespace vdbpack;

namespace {

struct Options {
    std::string mesh;
    double voxel = 0.25;
    int poses = 400, repeats = 3;
    unsigned seed = 1;
};

bool parse(int argc, char** argv, Options& o)
{
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        const bool hasValue = a + 1 < argc;
        if (arg == "--voxel" && hasValue) o.voxel = std::atof(argv[++a]);
        else if (arg == "--poses" && hasValue) o.poses = std::atoi(argv[++a]);
        else if (arg == "--repeats" && hasValue) o.repeats = std::atoi(argv[++a]);
        else if (arg == "--seed" && hasValue) o.seed = unsigned(std::atoi(argv[++a]));
        else if (!arg.empty() && arg[0] != '-' && o.mesh.empty()) o.mesh = arg;
        else return false;
    }
    return !o.mesh.empty() && o.voxel > 0 && o.poses > 0 && o.repeats > 0;
}

double medianOf(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double meanOf(const std::vector<double>& v)
{
    double s = 0;
    for (double x : v) s += x;
    return s / double(v.size());
}

/// @return this thread's CPU time in microseconds (not the wall clock: the machines are shared)
double threadMicroseconds()
{
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e6 * double(t.tv_sec) + 1e-3 * double(t.tv_nsec);
}

/// Fastest of @a repeats calls of @a f, in microseconds of CPU time, each after an
/// untimed call of @a before (which voxelises another pose: a shape may keep the last
/// pose it was asked for, and a repeat must not find it).
template <typename B, typename F>
double fastest(int repeats, B&& before, F&& f)
{
    double best = 1e300;
    for (int r = 0; r < repeats; ++r) {
        before();
        const double t0 = threadMicroseconds();
        f();
        best = std::min(best, threadMicroseconds() - t0);
    }
    return best;
}

/// The timings of one shape, microseconds per pose.
struct Timings {
    std::string name;
    const Shape* shape = nullptr;
    std::vector<double> full, trial, blocked, known;
    double voxels = 0;
};

/// Time the four kinds of trial of one shape at pose @a p; @a stopAt is the fraction of
/// the non-empty columns after which a blocked trial stops.
void measure(Timings& t, const std::vector<Pose>& poses, size_t p, double stopAt, double h, int repeats)
{
    const Shape& shape = *t.shape;
    const Pose& pose = poses[p];
    thread_local VoxelSet set, other;
    const auto elsewhere = [&] { voxelizeInto(other, shape, poses[(p + 1) % poses.size()], h); };
    t.full.push_back(fastest(repeats, elsewhere, [&] { voxelizeInto(set, shape, pose, h); }));
    t.voxels += double(set.voxelCount());
    // A voxel of the pose to query, as a remembered blocker would be.
    int32_t qi = 0, qj = 0, qk = 0;
    size_t columns = 0;
    set.forEachRun([&](int32_t i, int32_t j, int32_t z0, int32_t) { qi = i, qj = j, qk = z0, ++columns; });
    bool hit = true;
    t.trial.push_back(fastest(repeats, elsewhere, [&] {
        const PosedColumns posed(shape, pose, h);
        hit = posed.contains(qi, qj, qk);
        voxelizeInto(set, shape, pose, h, [](int32_t, int32_t, const Span*, const Span*) { return true; });
    }));
    t.known.push_back(fastest(repeats, elsewhere, [&] {
        const PosedColumns posed(shape, pose, h);
        hit = hit && posed.contains(qi, qj, qk);
    }));
    if (!hit) std::fprintf(stderr, "%s: pose %zu: PosedColumns::contains disagrees\n", t.name.c_str(), p);
    const size_t stop = size_t(stopAt * double(columns));
    t.blocked.push_back(fastest(repeats, elsewhere, [&] {
        size_t seen = 0;
        voxelizeInto(set, shape, pose, h, [&](int32_t, int32_t, const Span*, const Span*) { return ++seen <= stop; });
    }));
}

void printRow(const Timings& t, size_t poses)
{
    std::printf("| %-34s | %7.0f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f |\n",
                t.name.c_str(), t.voxels / double(poses), medianOf(t.full), meanOf(t.full), medianOf(t.trial),
                meanOf(t.trial), medianOf(t.blocked), meanOf(t.blocked), medianOf(t.known), meanOf(t.known));
}

} // namespace

int main(int argc, char** argv)
{
    Options o;
    if (!parse(argc, argv, o)) {
        std::fprintf(stderr, "usage: %s MESH [--voxel MM] [--poses N] [--repeats N] [--seed S]\n", argv[0]);
        return 2;
    }
    try {
        const auto t0 = std::chrono::steady_clock::now();
        const MeshShape mesh(o.mesh);
        const double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

        // Analytic pellets of the mesh's volume: a ring of its outer size, a cylinder d = h.
        const Bounds box = loadMesh(o.mesh).bounds();
        const double D = std::max(box.max.x() - box.min.x(), box.max.y() - box.min.y());
        const double H = box.max.z() - box.min.z(), V = mesh.volume();
        const double hole2 = D * D - 4 * V / (M_PI * H);
        const double dCyl = std::cbrt(4 * V / M_PI);

        std::mt19937 rng(o.seed);
        std::normal_distribution<double> g(0.0, 1.0);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<Pose> poses(size_t(o.poses));
        std::vector<double> stopAt(poses.size());
        for (size_t p = 0; p < poses.size(); ++p) {
            poses[p].com = Vec3d::Constant(voxelCentre(0, o.voxel));
            poses[p].rotation = Quatd(g(rng), g(rng), g(rng), g(rng)).normalized();
            stopAt[p] = u(rng);
        }

        std::printf("mesh %s (loaded in %.2f s), voxel %g mm, %d poses, fastest of %d each, 1 thread\n\n",
                    mesh.describe().c_str(), load, o.voxel, o.poses, o.repeats);
        std::printf("| %-34s | %7s | %8s | %8s | %8s | %8s | %8s | %8s | %8s | %8s |\n", "shape", "voxels",
                    "full med", "full avg", "trial med", "trial avg", "blkd med", "blkd avg", "known med",
                    "known avg");
        const std::string dashes(10, '-');
        std::printf("|%s|%s", std::string(36, '-').c_str(), std::string(9, '-').c_str());
        for (int c = 0; c < 8; ++c) std::printf("|%s", dashes.c_str());
        std::printf("|\n");
        // Every pose of every shape in turn, so that the load of a shared machine weighs
        // on all of them alike.
        std::vector<ShapePtr> analytic;
        std::vector<Timings> timings(1);
        char label[96];
        std::snprintf(label, sizeof label, "mesh (%zu triangles)", mesh.triangleCount());
        timings[0].name = label;
        timings[0].shape = &mesh;
        if (hole2 > 0) {
            std::snprintf(label, sizeof label, "ring %.2f x %.2f, hole %.2f", D, H, std::sqrt(hole2));
            analytic.push_back(makeRing(D, H, std::sqrt(hole2)));
            timings.push_back({label, analytic.back().get(), {}, {}, {}, {}, 0});
        }
        std::snprintf(label, sizeof label, "cylinder %.2f x %.2f", dCyl, dCyl);
        analytic.push_back(std::make_shared<Cylinder>(dCyl, dCyl));
        timings.push_back({label, analytic.back().get(), {}, {}, {}, {}, 0});
        for (size_t p = 0; p < poses.size(); ++p)
            for (Timings& t : timings) measure(t, poses, p, stopAt[p], o.voxel, o.repeats);
        for (const Timings& t : timings) printRow(t, poses.size());
        std::printf("\n");
        for (size_t k = 1; k < timings.size(); ++k)
            std::printf("median mesh / median %s: full %.2f, trial %.2f, blocked %.2f, known %.2f\n",
                        timings[k].name.c_str(), medianOf(timings[0].full) / medianOf(timings[k].full),
                        medianOf(timings[0].trial) / medianOf(timings[k].trial),
                        medianOf(timings[0].blocked) / medianOf(timings[k].blocked),
                        medianOf(timings[0].known) / medianOf(timings[k].known));
        std::printf("\n(microseconds of CPU time per pose: median and mean over poses)\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vdbpack_voxelize_bench: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
