// pour.cpp - pour equilateral solid cylinders, rings or spheres into a cylindrical column
// with the Bullet rigid-body library, every contact between convex pieces.
//
// A reference harness for the structure of ring beds (docs/engine.md, "Rings"), not part
// of vdbpack: the Blender harness (../shared/peers/blender/pack_bed.py) can make a ring
// only a triangle mesh (GImpact), whose contacts let neighbours sink 0.1-0.3 mm into each
// other, and its convex-compound rings break with its animated release in Blender 3.4.
// Here a ring is a compound of convex annular sectors and a solid cylinder one convex
// prism, both with the same contact model (Bullet's convex-convex GJK/EPA with a margin
// that the pieces are shrunk by, so that the effective surface is the true one with
// edges rounded by the margin), so solid and ring beds compare like for like. A sphere
// (--shape sphere) is Bullet's exact sphere (btSphereShape), with a sphere's inertia.
//
//   tools/reference/bullet-pour/build.sh            (installs libbullet-dev, builds ./pour)
//   pour --hole 6 --n 205 --seed 1 --out DIR
//   pour --shape sphere --diameter 10 --column 50 --n 130 --seed 1 --out DIR
//
// Writes DIR/poses.csv (id,x_mm,y_mm,z_mm,qw,qx,qy,qz; body +z is the pellet axis, the
// centre is the centre of mass) and DIR/meta.json (every setting, timings, the stop).
// `vdbpack analyze --poses DIR/poses.csv --bed BED.toml --voxel-size 0.2 -o OUT` measures
// a bed as vdbpack measures its own. The same arguments give the same poses.
#include <btBulletDynamicsCommon.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr double MM_PER_UNIT = 10.0; // 1 unit = 10 mm: Bullet's tolerances suit bodies of 0.1-10 units
constexpr double PI = 3.14159265358979323846;

struct Args {
    bool sphere = false;                               // --shape sphere (else a cylinder or ring)
    double diameter = 12.7, height = 12.7, hole = 0.0; // mm
    double column = 103.0;                             // inner diameter, mm
    struct Tube {
        double x, y, d; // mm: axis position and diameter of an internal tube (shell-side beds)
    };
    std::vector<Tube> tubes;
    int n = 180;
    unsigned seed = 1;
    std::string out;
    std::string from; // --from POSES.csv: settle this bed instead of pouring one
    double dt = 1.0 / 1200.0;         // s, one solver step (Blender harness: 60 fps x 20 substeps)
    int iterations = 30;              // solver iterations per step
    double friction = 0.5;            // effective pellet-pellet and pellet-wall (Bullet multiplies the two bodies')
    double restitution = 0.1;         // effective
    double linDamping = 0.04, angDamping = 0.1; // Blender's defaults
    double margin = 0.4;              // mm: Bullet's default 0.04 units, the Blender harness's rounding
    int segments = 32;                // chords around a pellet
    int sectors = 16;                 // convex pieces of a ring
    int wallSegments = 96;
    double density = 11.34e-3;        // g/mm^3, lead (only ratios matter)
    int batch = 5;                    // pellets released together
    double interval = 0.2;            // s between batches
    double releaseZ = 100.0, releaseJitter = 15.0; // mm, centre height of a released pellet
    double releaseGap = -1;           // mm: when >= 0, release the centre this far above the highest pellet top instead
    double releaseRadius = -1;        // mm, largest centre radius (default: column radius - 9.1 mm, the Blender
                                      // harness's 42.4 mm; a sphere: column radius - its radius - 0.5 mm)
    double settleMin = 1.0, settleFor = 0.5, settleMax = 4.0, settleTol = 0.1; // s, s, s, mm
    // Taps after the pour: the column (base and wall) moves up and down by tapAmplitude
    // (mm) in one sine period of 1 / tapFrequency, tapCount times, tapPause apart; the bed
    // then settles again (settleMax).
    int tapCount = 0;
    double tapAmplitude = 0.5, tapFrequency = 30.0, tapPause = 0.2;
};

[[noreturn]] void usage(const std::string& why)
{
    std::fprintf(why.empty() ? stdout : stderr,
                 "%s%s%s"
                 "usage: pour --out DIR [--shape cylinder|sphere] [--hole MM] [--n N] [--seed S] [--diameter MM] [--height MM]\n"
                 "            [--column MM] [--dt S] [--iterations N] [--friction F] [--restitution E]\n"
                 "            [--margin MM] [--segments N] [--sectors N] [--batch N] [--interval S]\n"
                 "            [--settle-max S] [--settle-tol MM] [--release-gap MM] [--release-jitter MM]\n"
                 "            [--linear-damping D] [--angular-damping D] [--tube X,Y,D ...] [--from POSES.csv]\n"
                 "            [--taps N] [--tap-amplitude MM] [--tap-frequency HZ] [--tap-pause S]\n",
                 why.empty() ? "" : "pour: ", why.c_str(), why.empty() ? "" : "\n");
    std::exit(why.empty() ? 0 : 2);
}

double number(const char* key, const char* text)
{
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(v)) usage(std::string(key) + ": not a number: '" + text + "'");
    return v;
}

Args parse(int argc, char** argv)
{
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string k = argv[i];
        if (k == "-h" || k == "--help") usage("");
        if (i + 1 >= argc) usage(k + " needs a value");
        const char* v = argv[++i];
        auto positive = [&](double x) {
            if (!(x > 0)) usage(k + " must be > 0, got " + v);
            return x;
        };
        auto count = [&](double x, int lo) {
            if (x != std::floor(x) || x < lo) usage(k + " must be a whole number >= " + std::to_string(lo) + ", got " + v);
            return int(x);
        };
        if (k == "--out") a.out = v;
        else if (k == "--shape") {
            const std::string shape = v;
            if (shape != "cylinder" && shape != "sphere") usage("--shape must be cylinder or sphere, got " + shape);
            a.sphere = shape == "sphere";
        }
        else if (k == "--hole") a.hole = number(k.c_str(), v);
        else if (k == "--n") a.n = count(number(k.c_str(), v), 1);
        else if (k == "--seed") a.seed = unsigned(count(number(k.c_str(), v), 0));
        else if (k == "--diameter") a.diameter = positive(number(k.c_str(), v));
        else if (k == "--height") a.height = positive(number(k.c_str(), v));
        else if (k == "--column") a.column = positive(number(k.c_str(), v));
        else if (k == "--dt") a.dt = positive(number(k.c_str(), v));
        else if (k == "--iterations") a.iterations = count(number(k.c_str(), v), 1);
        else if (k == "--friction") a.friction = number(k.c_str(), v);
        else if (k == "--restitution") a.restitution = number(k.c_str(), v);
        else if (k == "--margin") a.margin = positive(number(k.c_str(), v));
        else if (k == "--segments") a.segments = count(number(k.c_str(), v), 8);
        else if (k == "--sectors") a.sectors = count(number(k.c_str(), v), 4);
        else if (k == "--batch") a.batch = count(number(k.c_str(), v), 1);
        else if (k == "--interval") a.interval = positive(number(k.c_str(), v));
        else if (k == "--settle-max") a.settleMax = positive(number(k.c_str(), v));
        else if (k == "--tube") {
            double x, y, d;
            char tail;
            if (std::sscanf(v, "%lf,%lf,%lf%c", &x, &y, &d, &tail) != 3 || !(d > 0))
                usage("--tube takes X,Y,D in mm (D > 0), got " + std::string(v));
            a.tubes.push_back({x, y, d});
        }
        else if (k == "--from") a.from = v;
        else if (k == "--release-gap") a.releaseGap = number(k.c_str(), v);
        else if (k == "--release-jitter") a.releaseJitter = number(k.c_str(), v);
        else if (k == "--linear-damping") a.linDamping = number(k.c_str(), v);
        else if (k == "--angular-damping") a.angDamping = number(k.c_str(), v);
        else if (k == "--settle-tol") a.settleTol = positive(number(k.c_str(), v));
        else if (k == "--taps") a.tapCount = count(number(k.c_str(), v), 0);
        else if (k == "--tap-amplitude") a.tapAmplitude = positive(number(k.c_str(), v));
        else if (k == "--tap-frequency") a.tapFrequency = positive(number(k.c_str(), v));
        else if (k == "--tap-pause") {
            a.tapPause = number(k.c_str(), v);
            if (a.tapPause < 0) usage(k + " must be >= 0, got " + v);
        }
        else usage("unknown option " + k);
    }
    if (a.out.empty()) usage("--out is required");
    if (a.hole < 0 || a.hole >= a.diameter - 4 * a.margin)
        usage("--hole must be >= 0 and leave a wall thicker than twice the margin, got " + std::to_string(a.hole));
    if (a.friction < 0 || a.restitution < 0 || a.restitution > 1) usage("--friction must be >= 0 and --restitution in [0, 1]");
    if (a.segments % a.sectors != 0) usage("--segments must be a multiple of --sectors");
    if (a.sphere && a.hole != 0) usage("--hole does not apply to --shape sphere");
    if (a.releaseRadius < 0) a.releaseRadius = a.sphere ? a.column / 2 - a.diameter / 2 - 0.5 : a.column / 2 - 9.1;
    if (a.releaseRadius <= 0) usage("the column is too narrow for the pellet: --column must exceed the pellet's diameter");
    return a;
}

/// Vertex radius of the regular n-gon with the area of a circle of radius r.
double equalAreaRadius(double r, int n) { return r * std::sqrt(2.0 * PI / (n * std::sin(2.0 * PI / n))); }

/// A convex polygon (counter-clockwise) offset inwards by d: each edge moved d along its
/// inward normal, a vertex where its two edges' offset lines meet.
std::vector<btVector3> inset(const std::vector<btVector3>& poly, double d)
{
    const size_t m = poly.size();
    std::vector<btVector3> out;
    for (size_t k = 0; k < m; ++k) {
        const btVector3& prev = poly[(k + m - 1) % m];
        const btVector3& cur = poly[k];
        const btVector3& next = poly[(k + 1) % m];
        auto outward = [](const btVector3& a, const btVector3& b) {
            const btVector3 e = (b - a).normalized();
            return btVector3(e.y(), -e.x(), 0); // right of a counter-clockwise edge
        };
        const btVector3 n1 = outward(prev, cur), n2 = outward(cur, next);
        out.push_back(cur - btScalar(d) * (n1 + n2) / (1 + n1.dot(n2)));
    }
    return out;
}

/// A convex prism of @a poly (xy, mm) from z = -h/2 to h/2, in units, shrunk by the margin.
btConvexHullShape* prism(const std::vector<btVector3>& poly, double h, double margin)
{
    auto* shape = new btConvexHullShape();
    const double s = 1.0 / MM_PER_UNIT;
    for (const btVector3& p : inset(poly, margin))
        for (double z : {-h / 2 + margin, h / 2 - margin}) shape->addPoint(btVector3(p.x() * s, p.y() * s, z * s), false);
    shape->recalcLocalAabb();
    shape->setMargin(btScalar(margin * s));
    return shape;
}

} // namespace

int main(int argc, char** argv)
{
    Args a = parse(argc, argv);
    const double s = 1.0 / MM_PER_UNIT;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::unique_ptr<btCollisionShape>> shapes;

    // The pellet: one convex prism, or a compound of convex annular sectors (an outer arc of
    // segments / sectors chords and one inner chord: the hole is a sectors-gon).
    const double ro = a.diameter / 2, ri = a.hole / 2, h = a.height;
    btCollisionShape* pelletShape = nullptr;
    if (a.sphere) {
        pelletShape = new btSphereShape(btScalar(ro * s)); // exact: Bullet's whole sphere is its margin
        shapes.emplace_back(pelletShape);
    } else if (a.hole == 0) {
        std::vector<btVector3> poly;
        const double rv = equalAreaRadius(ro, a.segments);
        for (int k = 0; k < a.segments; ++k) {
            const double t = 2 * PI * k / a.segments;
            poly.emplace_back(rv * std::cos(t), rv * std::sin(t), 0);
        }
        pelletShape = prism(poly, h, a.margin);
        shapes.emplace_back(pelletShape);
    } else {
        auto* compound = new btCompoundShape();
        shapes.emplace_back(compound);
        const int sub = a.segments / a.sectors;
        const double rvo = equalAreaRadius(ro, a.segments), rvi = equalAreaRadius(ri, a.sectors);
        for (int k = 0; k < a.sectors; ++k) {
            const double t0s = 2 * PI * k / a.sectors, t1s = 2 * PI * (k + 1) / a.sectors;
            std::vector<btVector3> poly;
            for (int j = 0; j <= sub; ++j) {
                const double t = t0s + (t1s - t0s) * j / sub;
                poly.emplace_back(rvo * std::cos(t), rvo * std::sin(t), 0);
            }
            poly.emplace_back(rvi * std::cos(t1s), rvi * std::sin(t1s), 0);
            poly.emplace_back(rvi * std::cos(t0s), rvi * std::sin(t0s), 0);
            btConvexHullShape* piece = prism(poly, h, a.margin);
            shapes.emplace_back(piece);
            btTransform id;
            id.setIdentity();
            compound->addChildShape(id, piece);
        }
        pelletShape = compound;
    }
    // Mass and inertia of the true pellet (the pieces' shapes only carry the contacts).
    const double volume = a.sphere ? 4.0 / 3.0 * PI * ro * ro * ro : PI * (ro * ro - ri * ri) * h; // mm^3
    const double mass = a.density * volume;                                                        // g
    const double rr = (ro * ro + ri * ri) * s * s;
    const btVector3 inertia = a.sphere ? btVector3(1, 1, 1) * btScalar(0.4 * mass * ro * ro * s * s)
                                       : btVector3(btScalar(mass * (3 * rr + h * h * s * s) / 12),
                                                   btScalar(mass * (3 * rr + h * h * s * s) / 12), btScalar(mass * rr / 2));

    // The world.
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher(&config);
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
    world.setGravity(btVector3(0, 0, btScalar(-9810.0 * s)));
    world.getSolverInfo().m_numIterations = a.iterations;
    world.getSolverInfo().m_splitImpulse = 1;
    const btScalar bodyFriction = btScalar(std::sqrt(a.friction)), bodyRestitution = btScalar(std::sqrt(a.restitution));

    // The column: a flat base (a box whose top is z = 0) and a wall of wallSegments boxes
    // whose inner faces make the equal-area polygon of the inner circle, 200 mm high.
    auto* column = new btCompoundShape();
    shapes.emplace_back(column);
    const double R = a.column / 2, wallH = 200.0, thick = 10.0;
    {
        auto* base = new btBoxShape(btVector3(btScalar((R + thick + 5) * s), btScalar((R + thick + 5) * s), btScalar(5 * s)));
        shapes.emplace_back(base);
        btTransform t;
        t.setIdentity();
        t.setOrigin(btVector3(0, 0, btScalar(-5 * s)));
        column->addChildShape(t, base);
        const double rv = equalAreaRadius(R, a.wallSegments), apothem = rv * std::cos(PI / a.wallSegments);
        const double halfChord = rv * std::sin(PI / a.wallSegments);
        auto* wall = new btBoxShape(btVector3(btScalar(thick / 2 * s), btScalar((halfChord + 0.5) * s), btScalar(wallH / 2 * s)));
        shapes.emplace_back(wall);
        for (int k = 0; k < a.wallSegments; ++k) {
            const double t = 2 * PI * (k + 0.5) / a.wallSegments; // face normals between the polygon's vertices
            btTransform w;
            w.setIdentity();
            w.setRotation(btQuaternion(btVector3(0, 0, 1), btScalar(t)));
            w.setOrigin(btVector3(btScalar((apothem + thick / 2) * std::cos(t) * s), btScalar((apothem + thick / 2) * std::sin(t) * s),
                                  btScalar(wallH / 2 * s)));
            column->addChildShape(w, wall);
        }
    }
    // Internal tubes (shell-side beds): convex cylinders standing on the base, as high as the wall.
    for (const Args::Tube& t : a.tubes) {
        auto* tube = new btCylinderShapeZ(btVector3(btScalar(t.d / 2 * s), btScalar(t.d / 2 * s), btScalar(wallH / 2 * s)));
        shapes.emplace_back(tube);
        btTransform w;
        w.setIdentity();
        w.setOrigin(btVector3(btScalar(t.x * s), btScalar(t.y * s), btScalar(wallH / 2 * s)));
        column->addChildShape(w, tube);
    }
    btDefaultMotionState columnState;
    btRigidBody columnBody(btRigidBody::btRigidBodyConstructionInfo(0, &columnState, column));
    columnBody.setFriction(bodyFriction);
    columnBody.setRestitution(bodyRestitution);
    world.addRigidBody(&columnBody);

    std::mt19937_64 rng(a.seed);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const double rBound = a.sphere ? ro : std::hypot(ro, h / 2); // mm
    std::vector<std::unique_ptr<btRigidBody>> bodies;
    std::vector<std::unique_ptr<btDefaultMotionState>> states;
    int released = 0, placementRetries = 0;

    // A released pellet: at rest, at a random place of the orifice and height, uniformly
    // random orientation, its bounding sphere clear of every other pellet's.
    auto addBody = [&](const btVector3& p, const btQuaternion& q) {
        btTransform t(q, p * btScalar(s));
        states.emplace_back(new btDefaultMotionState(t));
        btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), states.back().get(), pelletShape, inertia);
        info.m_friction = bodyFriction;
        info.m_restitution = bodyRestitution;
        info.m_linearDamping = btScalar(a.linDamping);
        info.m_angularDamping = btScalar(a.angDamping);
        bodies.emplace_back(new btRigidBody(info));
        bodies.back()->setActivationState(DISABLE_DEACTIVATION);
        world.addRigidBody(bodies.back().get());
    };
    auto release = [&]() {
        btVector3 p;
        for (int attempt = 0;; ++attempt) {
            const double r = a.releaseRadius * std::sqrt(uni(rng)), phi = 2 * PI * uni(rng);
            double base = a.releaseZ;
            if (a.releaseGap >= 0) {
                base = rBound + a.releaseGap;
                for (const auto& b : bodies)
                    base = std::max(base, double(b->getWorldTransform().getOrigin().z()) * MM_PER_UNIT + 2 * rBound + a.releaseGap);
            }
            const double z = base + a.releaseJitter * uni(rng) + (attempt / 50) * 2 * rBound;
            p = btVector3(btScalar(r * std::cos(phi)), btScalar(r * std::sin(phi)), btScalar(z));
            bool clear = true;
            for (const Args::Tube& t : a.tubes)
                if (std::hypot(p.x() - t.x, p.y() - t.y) < t.d / 2 + rBound + 0.5) clear = false;
            for (const auto& b : bodies) {
                const btVector3 q = b->getWorldTransform().getOrigin() * btScalar(MM_PER_UNIT);
                if ((q - p).length() < 2 * rBound + 0.5) {
                    clear = false;
                    break;
                }
            }
            if (clear) break;
            ++placementRetries;
        }
        btQuaternion q(btScalar(gauss(rng)), btScalar(gauss(rng)), btScalar(gauss(rng)), btScalar(gauss(rng)));
        q.normalize();
        addBody(p, q);
        ++released;
    };
    // --from: the bed of a pose table (id,x_mm,y_mm,z_mm,qw,qx,qy,qz, then any columns; a
    // vdbpack pellets.csv has id,kind,shape first), every pellet at rest where it is.
    if (!a.from.empty()) {
        std::ifstream in(a.from);
        if (!in) {
            std::fprintf(stderr, "pour: cannot read %s\n", a.from.c_str());
            return 1;
        }
        std::string line;
        std::getline(in, line);
        std::vector<std::string> cols;
        for (size_t b = 0, e; b <= line.size(); b = e + 1) {
            e = line.find(',', b);
            if (e == std::string::npos) e = line.size();
            cols.push_back(line.substr(b, e - b));
        }
        int at[7];
        const char* names[7] = {"x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz"};
        for (int c = 0; c < 7; ++c) {
            at[c] = -1;
            for (size_t k = 0; k < cols.size(); ++k)
                if (cols[k] == names[c]) at[c] = int(k);
            if (at[c] < 0) {
                std::fprintf(stderr, "pour: %s: no column %s in the header\n", a.from.c_str(), names[c]);
                return 1;
            }
        }
        for (int row = 2; std::getline(in, line); ++row) {
            if (line.empty()) continue;
            std::vector<double> v;
            for (size_t b = 0, e; b <= line.size(); b = e + 1) {
                e = line.find(',', b);
                if (e == std::string::npos) e = line.size();
                v.push_back(std::atof(line.substr(b, e - b).c_str()));
            }
            if (v.size() < cols.size()) {
                std::fprintf(stderr, "pour: %s:%d: %zu fields, the header has %zu\n", a.from.c_str(), row, v.size(), cols.size());
                return 1;
            }
            btQuaternion q(btScalar(v[size_t(at[4])]), btScalar(v[size_t(at[5])]), btScalar(v[size_t(at[6])]), btScalar(v[size_t(at[3])]));
            q.normalize();
            addBody(btVector3(btScalar(v[size_t(at[0])]), btScalar(v[size_t(at[1])]), btScalar(v[size_t(at[2])])), q);
        }
        a.n = int(bodies.size());
        released = a.n;
    }

    std::string cmd = "mkdir -p '" + a.out + "'";
    if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "pour: cannot create %s\n", a.out.c_str());
        return 1;
    }
    auto writePoses = [&](const std::string& path) {
        std::ofstream csv(path);
        csv << "id,x_mm,y_mm,z_mm,qw,qx,qy,qz\n";
        char line[256];
        for (size_t i = 0; i < bodies.size(); ++i) {
            const btTransform& t = bodies[i]->getWorldTransform();
            const btVector3 p = t.getOrigin() * btScalar(MM_PER_UNIT);
            const btQuaternion q = t.getRotation();
            std::snprintf(line, sizeof line, "%zu,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f\n", i, double(p.x()), double(p.y()),
                          double(p.z()), double(q.w()), double(q.x()), double(q.y()), double(q.z()));
            csv << line;
        }
        if (!csv) {
            std::fprintf(stderr, "pour: cannot write %s\n", path.c_str());
            std::exit(1);
        }
    };

    // Run: a batch every interval; after the last one, stop when no point of any pellet has
    // moved more than settleTol over the last settleFor (tested from settleMin on), or at settleMax
    // (a sphere's centre: its spin changes nothing of the bed).
    const int stepsPerFrame = std::max(1, int(std::lround((1.0 / 60.0) / a.dt)));
    const int framesFor = int(std::lround(a.settleFor * 60));
    double time = 0, lastRelease = 0;
    long steps = 0;
    // The column's height offset at time t (mm), the taps' motion; 0 outside the taps.
    double tapStart = -1;
    const double tapPeriod = 1.0 / a.tapFrequency;
    auto columnOffset = [&](double t) {
        if (tapStart < 0 || t < tapStart) return 0.0;
        const double u = t - tapStart, cycle = tapPeriod + a.tapPause;
        const int k = int(u / cycle);
        if (k >= a.tapCount) return 0.0;
        const double v = u - k * cycle;
        return v < tapPeriod ? a.tapAmplitude * std::sin(2 * PI * v / tapPeriod) : 0.0;
    };
    auto step = [&]() {
        for (int k = 0; k < stepsPerFrame; ++k, ++steps) {
            if (tapStart >= 0) {
                btTransform t;
                t.setIdentity();
                t.setOrigin(btVector3(0, 0, btScalar(columnOffset(time + (k + 1) * a.dt) * s)));
                columnState.setWorldTransform(t);
            }
            world.stepSimulation(btScalar(a.dt), 0);
        }
        time += stepsPerFrame * a.dt;
    };
    // Frames until settled (or settleMax after @a from): "settled" or "settle-max".
    auto settle = [&](double from) {
        std::vector<std::vector<btTransform>> history; // the poses of the last framesFor + 1 frames
        for (;; step()) {
            std::vector<btTransform> now;
            for (const auto& b : bodies) now.push_back(b->getWorldTransform());
            history.push_back(now);
            if (int(history.size()) > framesFor + 1) history.erase(history.begin());
            const double after = time - from;
            if (after >= a.settleMin && int(history.size()) == framesFor + 1) {
                double moved = 0;
                for (size_t i = 0; i < bodies.size(); ++i) {
                    const btTransform& x0 = history.front()[i];
                    const btTransform& x1 = now[i];
                    const double d = (x1.getOrigin() - x0.getOrigin()).length() * MM_PER_UNIT;
                    const double ang = x1.getRotation().angleShortestPath(x0.getRotation());
                    moved = std::max(moved, d + (a.sphere ? 0.0 : ang * rBound)); // a sphere's spin moves no surface
                }
                if (moved <= a.settleTol) return std::string("settled");
            }
            if (after >= a.settleMax) return std::string("settle-max");
        }
    };
    while (released < a.n) {
        while (released < a.n && time + 1e-9 >= (released / a.batch) * a.interval) {
            for (int b = 0; b < a.batch && released < a.n; ++b) release();
            lastRelease = time;
        }
        step();
    }
    std::string stop = settle(lastRelease);
    double pouredTop = -1e9;
    for (const auto& b : bodies) pouredTop = std::max(pouredTop, double(b->getWorldTransform().getOrigin().z()) * MM_PER_UNIT);
    if (a.tapCount > 0) {
        writePoses(a.out + "/poses-before-taps.csv");
        columnBody.setCollisionFlags(columnBody.getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
        columnBody.setActivationState(DISABLE_DEACTIVATION);
        tapStart = time;
        const double tapsEnd = tapStart + a.tapCount * (tapPeriod + a.tapPause);
        while (time < tapsEnd) step();
        stop += ", then " + std::to_string(a.tapCount) + " taps and " + settle(tapsEnd);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    writePoses(a.out + "/poses.csv");
    double top = -1e9;
    for (const auto& b : bodies) top = std::max(top, double(b->getWorldTransform().getOrigin().z()) * MM_PER_UNIT);
    std::ofstream meta(a.out + "/meta.json");
    meta << "{\n  \"tool\": \"tools/reference/bullet-pour (Bullet " << BT_BULLET_VERSION << ")\",\n"
         << "  \"pellet\": {\"shape\": \"" << (a.sphere ? "sphere" : a.hole > 0 ? "ring" : "cylinder") << "\", \"diameter_mm\": "
         << a.diameter << ", \"height_mm\": " << (a.sphere ? a.diameter : a.height) << ", \"hole_mm\": " << a.hole
         << ", \"contact\": \"" << (a.sphere ? "sphere" : a.hole > 0 ? "compound of convex annular sectors" : "convex prism")
         << "\", \"sectors\": "
         << (a.hole > 0 ? a.sectors : 1) << ", \"segments\": " << a.segments << ", \"edge_rounding_mm\": " << (a.sphere ? 0.0 : a.margin) << "},\n"
         << "  \"column_inner_diameter_mm\": " << a.column << ", \"wall_segments\": " << a.wallSegments << ", \"tubes\": [";
    for (size_t k = 0; k < a.tubes.size(); ++k)
        meta << (k ? ", " : "") << "{\"x\": " << a.tubes[k].x << ", \"y\": " << a.tubes[k].y << ", \"diameter\": " << a.tubes[k].d << "}";
    meta << "],\n"
         << "  \"from\": \"" << a.from << "\", \"n\": " << a.n << ", \"seed\": " << a.seed << ", \"dt_s\": " << a.dt << ", \"iterations\": " << a.iterations
         << ",\n  \"friction\": " << a.friction << ", \"restitution\": " << a.restitution << ", \"linear_damping\": "
         << a.linDamping << ", \"angular_damping\": " << a.angDamping << ",\n"
         << "  \"release\": {\"batch\": " << a.batch << ", \"interval_s\": " << a.interval << ", \"z_mm\": [" << a.releaseZ
         << ", " << a.releaseZ + a.releaseJitter << "], \"radius_mm\": " << a.releaseRadius
         << ", \"placement_retries\": " << placementRetries << "},\n"
         << "  \"stop\": \"" << stop << "\", \"simulated_s\": " << time << ", \"steps\": " << steps
         << ", \"top_centre_mm\": " << top << ", \"top_centre_before_taps_mm\": " << pouredTop
         << ",\n  \"taps\": {\"count\": " << a.tapCount << ", \"amplitude_mm\": " << a.tapAmplitude << ", \"frequency_hz\": "
         << a.tapFrequency << ", \"pause_s\": " << a.tapPause << ", \"peak_acceleration_g\": "
         << a.tapAmplitude * 1e-3 * std::pow(2 * PI * a.tapFrequency, 2) / 9.81 << "}, \"wall_s\": " << wall << "\n}\n";
    std::printf("pour: %d pellets, %s after %.2f s simulated (%ld steps), top centre %.1f mm, %.1f s wall -> %s\n", a.n,
                stop.c_str(), time, steps, top, wall, a.out.c_str());
    for (auto& b : bodies) world.removeRigidBody(b.get());
    world.removeRigidBody(&columnBody);
    return 0;
}
