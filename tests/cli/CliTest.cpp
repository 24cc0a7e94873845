/// @file tests/cli/CliTest.cpp
/// @brief End-to-end tests of the vdbpack program (VDBPACK_BINARY) on the beds in data/:
/// what each subcommand prints and writes, the exit codes, the reproducibility of a run,
/// errors on bad input (and that they leave no half-written output), SIGINT, and the
/// atomic replacement of an existing output folder's files.
///
/// Packing runs use the demo bed with few pellets (feed.count=8), so that each test takes
/// well under a second; the SIGINT test packs a slower bed for about two seconds.
#include <vdbpack/Error.h>
#include <vdbpack/Version.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/Checkpoint.h>
#include <vdbpack/io/VdbFile.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string BINARY = VDBPACK_BINARY;
const double PI = 3.14159265358979323846;
const fs::path SOURCE_DIR = VDBPACK_SOURCE_DIR;

/// What `vdbpack pack` writes by default: the bed, then its analysis (sorted by name).
const std::vector<std::string> PACK_OUTPUTS = {"axial.csv",   "bed-3d.png",  "bed.toml",     "bed.vdb",
                                               "effective-bed.toml", "pellets.csv", "radial.csv",  "report.html",
                                               "run.json",    "section-horizontal.png", "section-vertical.png",
                                               "summary.json"};
/// The bed alone: what `pack --no-analysis` writes, and an interrupted run.
const std::vector<std::string> BED_OUTPUTS = {"bed.toml", "bed.vdb", "effective-bed.toml", "pellets.csv", "run.json"};

std::string bedPath(const std::string& name) { return (SOURCE_DIR / "data" / "beds" / name).string(); }

std::string readText(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeText(const fs::path& path, const std::string& text)
{
    std::ofstream out(path, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << "cannot write " << path;
}

/// Sorted names of the entries of a folder (empty when it does not exist).
std::vector<std::string> listFolder(const fs::path& dir)
{
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

/// Every file of a folder with its contents.
std::map<std::string, std::string> snapshot(const fs::path& dir)
{
    std::map<std::string, std::string> files;
    for (const std::string& name : listFolder(dir)) files[name] = readText(dir / name);
    return files;
}

json readJson(const fs::path& path)
{
    const std::string text = readText(path);
    return json::parse(text, nullptr, /*allow_exceptions=*/false);
}

/// How a child process ended: exit code, or the signal that killed it.
struct Exit {
    int code = -1;   ///< exit status when the program returned
    int signal = 0;  ///< signal number when it was killed by one
    std::string out, err;
};

std::ostream& operator<<(std::ostream& os, const Exit& e)
{
    if (e.signal) os << "killed by signal " << e.signal;
    else os << "exit code " << e.code;
    return os << "\n--- stdout ---\n" << e.out << "--- stderr ---\n" << e.err;
}

/// Starts vdbpack with @a args, its stdout and stderr going to files; stdin is /dev/null.
pid_t spawn(const std::vector<std::string>& args, const fs::path& outFile, const fs::path& errFile)
{
    // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
    std::vector<std::string> argvStore;
    argvStore.push_back(BINARY);
    argvStore.insert(argvStore.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argvStore) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string outPath = outFile.string(), errPath = errFile.string();

    const pid_t pid = ::fork();
    if (pid == 0) {
        const int in = ::open("/dev/null", O_RDONLY);
        const int out = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || out < 0 || err < 0) ::_exit(125);
        ::dup2(in, STDIN_FILENO);
        ::dup2(out, STDOUT_FILENO);
        ::dup2(err, STDERR_FILENO);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

/// Waits for @a pid, killing it after @a timeout (the test then fails).
Exit waitFor(pid_t pid, const fs::path& outFile, const fs::path& errFile,
             std::chrono::seconds timeout = std::chrono::seconds(180))
{
    Exit e;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    for (;;) {
        const pid_t r = ::waitpid(pid, &status, WNOHANG);
        if (r == pid) break;
        if (r < 0) {
            ADD_FAILURE() << "waitpid failed";
            return e;
        }
        if (std::chrono::steady_clock::now() > deadline) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            ADD_FAILURE() << "vdbpack did not finish within " << timeout.count() << " s";
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
    e.out = readText(outFile);
    e.err = readText(errFile);
    return e;
}

/// Each test gets its own temporary folder, removed afterwards.
class CliTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        ASSERT_TRUE(fs::is_regular_file(BINARY)) << "the program " << BINARY << " is not built";
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = std::string(info->test_suite_name()) + "-" + info->name();
        std::replace(name.begin(), name.end(), '/', '-');
        mDir = fs::temp_directory_path() / ("vdbpack-cli-" + std::to_string(::getpid()) + "-" + name);
        fs::remove_all(mDir);
        fs::create_directories(mDir);
    }

    void TearDown() override
    {
        std::error_code ec;
        fs::remove_all(mDir, ec);
    }

    /// Runs vdbpack to completion.
    Exit run(const std::vector<std::string>& args)
    {
        const fs::path out = mDir / "stdout.txt", err = mDir / "stderr.txt";
        return waitFor(spawn(args, out, err), out, err);
    }

    /// `vdbpack pack` of the demo bed with 8 pellets into @a outDir, plus @a extra arguments.
    /// Without the analysis unless @a analysis: its pictures cost about a second (and half a
    /// minute under the sanitizers), and the tests of the packing do not need them.
    Exit packDemo(const fs::path& outDir, std::vector<std::string> extra = {}, bool analysis = false)
    {
        std::vector<std::string> args = {"pack", "-q", bedPath("demo.toml"), "-o", outDir.string(), "feed.count=8"};
        if (!analysis) args.push_back("--no-analysis");
        args.insert(args.end(), extra.begin(), extra.end());
        return run(args);
    }

    /// Files whose name marks them as the temporary half of an atomic write.
    static std::vector<std::string> temporaryFiles(const fs::path& dir)
    {
        std::vector<std::string> tmp;
        for (const std::string& n : listFolder(dir))
            if (n.find(".tmp-") != std::string::npos) tmp.push_back(n);
        return tmp;
    }

    fs::path mDir;
};

// ---------------------------------------------------------------------------------------
// Help, version, usage

TEST_F(CliTest, HelpAndVersionExitZeroAndPrint)
{
    const Exit help = run({"--help"});
    EXPECT_EQ(help.code, 0) << help;
    for (const char* word : {"voxelize", "info", "pack", "--version"})
        EXPECT_NE(help.out.find(word), std::string::npos) << "--help does not mention " << word << "\n" << help;

    const Exit ver = run({"--version"});
    EXPECT_EQ(ver.code, 0) << ver;
    EXPECT_NE(ver.out.find(std::string("vdbpack ") + vdbpack::version()), std::string::npos) << ver;
    EXPECT_NE(ver.out.find("OpenVDB"), std::string::npos) << ver;

    const Exit packHelp = run({"pack", "--help"});
    EXPECT_EQ(packHelp.code, 0) << packHelp;
    for (const char* word : {"--output", "--seed", "--threads", "--mode", "--quiet", "overrides", "Exit codes"})
        EXPECT_NE(packHelp.out.find(word), std::string::npos) << "pack --help does not mention " << word << "\n" << packHelp;
}

TEST_F(CliTest, BadCommandLineExitsTwo)
{
    const std::string out = (mDir / "out").string();
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {}, {"frobnicate"}, {"pack", "--no-such-option", bedPath("demo.toml"), "-o", out},
             {"pack", bedPath("demo.toml")}, {"pack", bedPath("demo.toml"), "-o", out, "--mode", "fly"},
             {"pack", bedPath("demo.toml"), "-o", out, "--threads", "0"}}) {
        const Exit e = run(args);
        EXPECT_EQ(e.code, 2) << e;
        EXPECT_FALSE(e.err.empty()) << e;
    }
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, ParamsPrintsTheKeysAndNamesAWrongTopic)
{
    // What the error message of an unknown override key promises.
    const Exit bad = run({"pack", bedPath("demo.toml"), "-o", (mDir / "out").string(), "packing.no_such_key=1"});
    EXPECT_EQ(bad.code, 1) << bad;
    EXPECT_NE(bad.err.find("vdbpack params"), std::string::npos) << bad;

    const Exit all = run({"params"});
    EXPECT_EQ(all.code, 0) << all;
    EXPECT_EQ(all.out, vdbpack::parameterHelp());
    const Exit packing = run({"params", "packing"});
    EXPECT_EQ(packing.code, 0) << packing;
    EXPECT_EQ(packing.out, vdbpack::parameterHelp("packing"));
    EXPECT_NE(packing.out.find("rebound_probability = 0.4"), std::string::npos) << packing;
    EXPECT_EQ(packing.out.find("voxel_size"), std::string::npos) << packing;

    const Exit wrong = run({"params", "pakcing"});
    EXPECT_EQ(wrong.code, 2) << wrong;
    EXPECT_TRUE(wrong.out.empty()) << wrong;
    EXPECT_NE(wrong.err.find("\"pakcing\""), std::string::npos) << wrong;
    EXPECT_NE(wrong.err.find("did you mean packing?"), std::string::npos) << wrong;
}

// ---------------------------------------------------------------------------------------
// voxelize and info

/// The number after @a label on its line of @a text (NaN when absent).
double numberAfter(const std::string& text, const std::string& label)
{
    const size_t at = text.find(label);
    if (at == std::string::npos) return std::nan("");
    return std::strtod(text.c_str() + at + label.size(), nullptr);
}

TEST_F(CliTest, VoxelizeHc4PrintsFiguresAndWritesAVdbThatInfoReads)
{
    const fs::path vdb = mDir / "hc4-pellet.vdb";
    const Exit vox = run({"voxelize", bedPath("hc4.toml"), "-o", vdb.string()});
    ASSERT_EQ(vox.code, 0) << vox;

    // Ring 12.7 x 12.7 mm with a 6 mm hole: V = pi/4 (d^2 - d_h^2) h, d_pv = (6 V / pi)^(1/3).
    const double volume = PI / 4 * (12.7 * 12.7 - 6.0 * 6.0) * 12.7;
    const double dpv = std::cbrt(6 * volume / PI);
    EXPECT_NEAR(numberAfter(vox.out, "d_pv = (6V/pi)^1/3"), dpv, 1e-3) << vox;
    // An empty column: the hydraulic diameter 4A/P is its inner diameter.
    EXPECT_NEAR(numberAfter(vox.out, "d_te = 4A/P"), 103.0, 1e-3) << vox;
    // The voxelised volume is within 2 % of V at 0.2 mm (64 voxels across).
    const size_t line = vox.out.find("voxel volume");
    ASSERT_NE(line, std::string::npos) << vox;
    const size_t paren = vox.out.find('(', line);
    ASSERT_NE(paren, std::string::npos) << vox;
    const double errorPercent = std::strtod(vox.out.c_str() + paren + 1, nullptr);
    EXPECT_LT(std::abs(errorPercent), 2.0) << vox;
    EXPECT_NE(vox.out.find("% of V"), std::string::npos) << vox;
    ASSERT_TRUE(fs::is_regular_file(vdb)) << vox;

    const Exit info = run({"info", vdb.string()});
    ASSERT_EQ(info.code, 0) << info;
    EXPECT_NE(info.out.find("pellet_id  int32"), std::string::npos) << info;
    EXPECT_NE(info.out.find("container  bool"), std::string::npos) << info;
    EXPECT_NE(info.out.find("pellets    1,"), std::string::npos) << info;
    EXPECT_NE(info.out.find("voxel size 0.2 mm"), std::string::npos) << info;
    // info counts the voxels voxelize made.
    const double voxels = numberAfter(vox.out, "voxels              ");
    EXPECT_EQ(numberAfter(info.out, "pellet_id  int32  active voxels "), voxels) << vox << info;
}

TEST_F(CliTest, VoxelizeCreatesTheFolderOfItsOutput)
{
    const fs::path vdb = mDir / "new" / "folder" / "pellet.vdb";
    const Exit e = run({"voxelize", bedPath("demo.toml"), "--pellet-only", "-o", vdb.string()});
    ASSERT_EQ(e.code, 0) << e;
    EXPECT_TRUE(fs::is_regular_file(vdb)) << e;
}

TEST_F(CliTest, VoxelizeRejectsAnOutputUnderAFileBeforeAnyWork)
{
    const fs::path file = mDir / "plain.txt";
    std::ofstream(file) << "not a folder\n";
    const Exit e = run({"voxelize", bedPath("demo.toml"), "-o", (file / "pellet.vdb").string()});
    EXPECT_EQ(e.code, 1) << e;
    EXPECT_NE(e.err.find("plain.txt"), std::string::npos) << e;
    EXPECT_EQ(e.out.find("voxels"), std::string::npos) << e; // failed before voxelising
}

TEST_F(CliTest, VoxelizeAMeshInItsUnitPrintsItsBodyFrame)
{
    // The 5 x 5 mm cylinder mesh read as centimetres: 1000 times its volume, its axis
    // (file z) body z, and the moments of inertia per mass of a 50 x 50 mm cylinder.
    const std::string mesh = std::string(VDBPACK_SOURCE_DIR) + "/data/meshes/cylinder-5x5.stl";
    const Exit cm = run({"voxelize", "--mesh", mesh, "--voxel-size", "2.5", "--unit", "cm"});
    ASSERT_EQ(cm.code, 0) << cm;
    const Exit mm = run({"voxelize", "--mesh", mesh, "--voxel-size", "0.25"});
    ASSERT_EQ(mm.code, 0) << mm;
    EXPECT_NEAR(numberAfter(cm.out, "volume V"), 1000.0 * numberAfter(mm.out, "volume V"), 1.0) << cm << mm;
    for (const char* part : {"axes principal (of inertia)", "body z = file     (+0.000000, +0.000000, +1.000000)"})
        EXPECT_NE(cm.out.find(part), std::string::npos) << part << "\n" << cm;
    const double izz = numberAfter(cm.out.substr(cm.out.find("body z = file")), "I/m");
    EXPECT_NEAR(izz, 25.0 * 25.0 / 2, 0.01 * 25.0 * 25.0) << cm;  // r^2 / 2 of a (polygon) cylinder
    const Exit file = run({"voxelize", "--mesh", mesh, "--voxel-size", "0.25", "--axes", "file"});
    ASSERT_EQ(file.code, 0) << file;
    EXPECT_NE(file.out.find("axes the file's"), std::string::npos) << file;
    // One unit, given one way.
    const Exit both = run({"voxelize", "--mesh", mesh, "--voxel-size", "0.25", "--unit", "m", "--scale", "2"});
    EXPECT_NE(both.code, 0) << both;
    EXPECT_NE(both.err.find("--scale excludes --unit"), std::string::npos) << both;
    const Exit bad = run({"voxelize", "--mesh", mesh, "--voxel-size", "0.25", "--unit", "ft"});
    EXPECT_NE(bad.code, 0) << bad;
    EXPECT_NE(bad.err.find("ft"), std::string::npos) << bad;
}

TEST_F(CliTest, InfoRejectsAFileThatIsNotAVdb)
{
    const Exit e = run({"info", bedPath("demo.toml")});
    EXPECT_EQ(e.code, 1) << e;
    EXPECT_NE(e.err.find("demo.toml"), std::string::npos) << e;
}

// ---------------------------------------------------------------------------------------
// pack

TEST_F(CliTest, PackDemoWritesTheOutputFolder)
{
    const fs::path out = mDir / "out";
    const Exit e = packDemo(out, {"--seed", "3"}, /*analysis=*/true);
    ASSERT_EQ(e.code, 0) << e;
    EXPECT_EQ(listFolder(out), PACK_OUTPUTS);
    for (const std::string& name : PACK_OUTPUTS) EXPECT_GT(fs::file_size(out / name), 0u) << name;
    EXPECT_NE(e.out.find("bulk voidage"), std::string::npos) << e;

    const json r = readJson(out / "run.json");
    ASSERT_TRUE(r.is_object()) << readText(out / "run.json");
    EXPECT_EQ(r.value("stopped", ""), "complete");
    EXPECT_EQ(r.value("seed", -1), 3);
    EXPECT_EQ(r.value("pellets_fed", -1), 8);
    ASSERT_TRUE(r.contains("steps") && r["steps"].is_number_integer());
    EXPECT_GT(r["steps"].get<long>(), 0);
    ASSERT_TRUE(r.contains("wall_seconds") && r["wall_seconds"].is_number());
    EXPECT_GE(r["wall_seconds"].get<double>(), 0.0);
    ASSERT_TRUE(r.contains("peak_memory_mb") && r["peak_memory_mb"].is_number());
    EXPECT_GT(r["peak_memory_mb"].get<double>(), 0.0);
    ASSERT_TRUE(r.contains("parameters") && r["parameters"].is_object());
    const json& p = r["parameters"];
    EXPECT_EQ(p["packing"].value("seed", -1), 3);
    EXPECT_EQ(p["feed"].value("count", -1), 8);
    EXPECT_EQ(p["grid"].value("voxel_size", 0.0), 0.5);
    EXPECT_EQ(r.value("vdbpack_version", ""), vdbpack::version());

    // pellets.csv: a header and one row per pellet; bed.toml: the bed file as given.
    const std::string csv = readText(out / "pellets.csv");
    EXPECT_EQ(csv.rfind("id,kind,shape,x_mm,y_mm,z_mm,qw,qx,qy,qz\n", 0), 0u) << csv;
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9) << csv;
    EXPECT_EQ(readText(out / "bed.toml"), readText(bedPath("demo.toml")));

    const Exit info = run({"info", (out / "bed.vdb").string()});
    ASSERT_EQ(info.code, 0) << info;
    EXPECT_NE(info.out.find("pellet_id  int32"), std::string::npos) << info;
    EXPECT_NE(info.out.find("container  bool"), std::string::npos) << info;
    EXPECT_NE(info.out.find("pellets    8,"), std::string::npos) << info;

    // The pellet diameters travel in the .vdb's metadata: the demo's 6 x 6 mm cylinder has
    // d_ps = 6 V / S = 3 d h / (2 h + d) = 6 mm and d_pv = (3 d^2 h / 2)^(1/3).
    const vdbpack::BedVdb vdb = vdbpack::readBedVdb((out / "bed.vdb").string());
    ASSERT_TRUE(vdb.metadata.count("pellet_diameter_dps_mm"));
    EXPECT_NEAR(std::stod(vdb.metadata.at("pellet_diameter_dps_mm")), 6.0, 1e-12);
    EXPECT_NEAR(std::stod(vdb.metadata.at("pellet_diameter_dpv_mm")), std::cbrt(1.5 * 36 * 6), 1e-12);
    const json summary = readJson(out / "summary.json");
    EXPECT_NEAR(summary["geometry"].value("dps_mm", 0.0), 6.0, 1e-12);
}

TEST_F(CliTest, ReplicatesPackOneFolderPerSeedAndAverageThem)
{
    const fs::path out = mDir / "reps";
    const Exit e = packDemo(out, {"--seed", "5", "--replicates", "2", "--no-report"}, /*analysis=*/true);
    ASSERT_EQ(e.code, 0) << e;
    for (const char* seed : {"seed-5", "seed-6"}) {
        const json r = readJson(out / seed / "run.json");
        EXPECT_EQ(r.value("seed", -1), std::stoi(std::string(seed).substr(5))) << seed;
        EXPECT_TRUE(fs::exists(out / seed / "summary.json")) << seed;
    }
    // The mean of the two bulk voidages, with their spread, in the top folder.
    const double b5 = readJson(out / "seed-5" / "summary.json").value("bulk_voidage", -1.0);
    const double b6 = readJson(out / "seed-6" / "summary.json").value("bulk_voidage", -1.0);
    ASSERT_GT(b5, 0.0);
    ASSERT_GT(b6, 0.0);
    EXPECT_NE(b5, b6) << "two seeds gave the same bed";
    const json mean = readJson(out / "summary.json");
    EXPECT_NEAR(mean.value("bulk_voidage", -1.0), 0.5 * (b5 + b6), 1e-9) << mean.dump(2);
    EXPECT_TRUE(fs::exists(out / "radial.csv"));
    EXPECT_TRUE(fs::exists(out / "axial.csv"));
}

TEST_F(CliTest, SameSeedGivesIdenticalPellets)
{
    ASSERT_EQ(packDemo(mDir / "a", {"--seed", "11"}).code, 0);
    ASSERT_EQ(packDemo(mDir / "b", {"--seed", "11"}).code, 0);
    ASSERT_EQ(packDemo(mDir / "c", {"--seed", "12"}).code, 0);
    const std::string a = readText(mDir / "a" / "pellets.csv");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, readText(mDir / "b" / "pellets.csv"));
    EXPECT_NE(a, readText(mDir / "c" / "pellets.csv")) << "another seed gives the same bed";
}

TEST_F(CliTest, ThreadCountDoesNotChangeThePellets)
{
    ASSERT_EQ(packDemo(mDir / "t1", {"--threads", "1"}).code, 0);
    ASSERT_EQ(packDemo(mDir / "t2", {"--threads", "2"}).code, 0);
    EXPECT_EQ(readText(mDir / "t1" / "pellets.csv"), readText(mDir / "t2" / "pellets.csv"));
    EXPECT_EQ(readJson(mDir / "t1" / "run.json").value("threads", 0), 1);
    EXPECT_EQ(readJson(mDir / "t2" / "run.json").value("threads", 0), 2);
}

TEST_F(CliTest, ModeAndOverridesAreRecordedAndTheEffectiveBedReproducesTheRun)
{
    const fs::path out = mDir / "walk";
    const Exit e = packDemo(out, {"--mode", "walk", "packing.rebound_probability=0.3", "--seed", "5"});
    ASSERT_EQ(e.code, 0) << e;
    const json r = readJson(out / "run.json");
    EXPECT_EQ(r.value("mode", ""), "walk");
    EXPECT_EQ(r["parameters"]["packing"].value("mode", ""), "walk");
    EXPECT_EQ(r["parameters"]["packing"].value("rebound_probability", 0.0), 0.3);
    const auto overrides = r.value("overrides", std::vector<std::string>{});
    EXPECT_NE(std::find(overrides.begin(), overrides.end(), "packing.rebound_probability=0.3"), overrides.end())
        << r["overrides"].dump();

    // effective-bed.toml holds every parameter of the run: packing it again gives the same bed.
    const fs::path again = mDir / "again";
    const Exit e2 = run({"pack", "-q", "--no-analysis", (out / "effective-bed.toml").string(), "-o", again.string()});
    ASSERT_EQ(e2.code, 0) << e2;
    EXPECT_EQ(readText(out / "pellets.csv"), readText(again / "pellets.csv"));
}

TEST_F(CliTest, FromSettlesTheGivenBedAndFeedsNothingMore)
{
    // A packed bed given back (pellets.csv): its pellets are placed where they were (the
    // lattice holds its own poses exactly, so none is moved to make room) and settle on,
    // and nothing more is fed, whatever the bed file's count.
    const fs::path first = mDir / "first";
    ASSERT_EQ(packDemo(first, {"--seed", "3"}).code, 0);
    const fs::path again = mDir / "again";
    const Exit e = run({"pack", "-q", "--no-analysis", bedPath("demo.toml"), "-o", again.string(), "--from",
                        (first / "pellets.csv").string(), "feed.count=20"});
    ASSERT_EQ(e.code, 0) << e;
    const json r = readJson(again / "run.json");
    EXPECT_EQ(r.value("pellets_fed", 0), 8);
    EXPECT_EQ(r.value("start_poses", ""), (first / "pellets.csv").string());
    EXPECT_EQ(r.value("start_pellets_nudged", -1), 0);
    EXPECT_EQ(r.value("start_pellets_lifted", -1), 0);
    const std::string a = readText(first / "pellets.csv"), b = readText(again / "pellets.csv");
    EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), std::count(b.begin(), b.end(), '\n'));

    // A table that names a kind the bed does not have, or a pellet outside the column.
    const fs::path bad = mDir / "bad.csv";
    writeText(bad, "id,kind,x_mm,y_mm,z_mm,qw,qx,qy,qz\n1,demo,0,0,5,1,0,0,0\n2,other,0,8,5,1,0,0,0\n");
    const Exit k = run({"pack", "-q", "--no-analysis", bedPath("demo.toml"), "-o", (mDir / "k").string(), "--from", bad.string()});
    EXPECT_EQ(k.code, 1) << k;
    EXPECT_NE(k.err.find(bad.string() + ":3: column kind (field 2): unknown pellet kind \"other\""), std::string::npos) << k;
    EXPECT_FALSE(fs::exists(mDir / "k" / "pellets.csv"));
    writeText(bad, "id,x_mm,y_mm,z_mm,qw,qx,qy,qz\n1,0,0,5,1,0,0,0\n7,60,0,5,1,0,0,0\n");
    const Exit o = run({"pack", "-q", "--no-analysis", bedPath("demo.toml"), "-o", (mDir / "o").string(), "--from", bad.string()});
    EXPECT_EQ(o.code, 1) << o;
    EXPECT_NE(o.err.find(bad.string() + ":3: columns x_mm,y_mm,z_mm: pellet 7"), std::string::npos) << o;
}

TEST_F(CliTest, MaxStepsExitsFourAndWritesTheBed)
{
    const fs::path out = mDir / "out";
    const Exit e = packDemo(out, {"packing.max_steps=100"});
    EXPECT_EQ(e.code, 4) << e;
    EXPECT_NE(e.err.find("max_steps"), std::string::npos) << e;
    EXPECT_EQ(listFolder(out), BED_OUTPUTS);
    EXPECT_EQ(readJson(out / "run.json").value("stopped", ""), "max_steps");
}

TEST_F(CliTest, FeedBlockedExitsThreeAndWritesWhatWasPacked)
{
    // 200 pellets of 6 x 6 mm cannot fit in a 16 mm column 16 mm tall.
    const fs::path bed = mDir / "small-column.toml";
    writeText(bed, "[grid]\nvoxel_size = 0.5\n"
                   "[container]\ntype = \"column\"\ninner_diameter = 16.0\nheight = 16.0\n"
                   "wall_thickness = 1.0\nbase_thickness = 1.0\n"
                   "[[pellets]]\nshape = \"cylinder\"\ndiameter = 6.0\nheight = 6.0\ncount = 200\n"
                   "[analysis]\nrings = 8\n");
    const fs::path out = mDir / "out";
    const Exit e = run({"pack", "-q", "--no-analysis", bed.string(), "-o", out.string(), "packing.feed_block_limit=200"});
    EXPECT_EQ(e.code, 3) << e;
    EXPECT_NE(e.err.find("feeding blocked"), std::string::npos) << e;
    EXPECT_NE(e.err.find("cannot hold"), std::string::npos) << e;
    EXPECT_EQ(listFolder(out), BED_OUTPUTS);
    const json r = readJson(out / "run.json");
    EXPECT_EQ(r.value("stopped", ""), "feed_blocked");
    const long fed = r.value("pellets_fed", -1L);
    EXPECT_GT(fed, 0);
    EXPECT_LT(fed, 200);
    const std::string csv = readText(out / "pellets.csv");
    EXPECT_EQ(long(std::count(csv.begin(), csv.end(), '\n')), fed + 1) << csv;
}

TEST_F(CliTest, SigintStopsCleanlyAndWritesTheBedSoFar)
{
    // The paper's HC4 run at 0.4 mm takes about 30 s on 2 cores: interrupt it 2 s into
    // packing. The output folder appears once the bed and the overrides have been checked,
    // just before the signal handlers are installed and packing starts.
    const fs::path out = mDir / "out";
    const fs::path stdoutFile = mDir / "stdout.txt", stderrFile = mDir / "stderr.txt";
    const pid_t pid = spawn({"pack", bedPath("hc4-reference.toml"), "-o", out.string(), "grid.voxel_size=0.4",
                             "--threads", "2"},
                            stdoutFile, stderrFile);
    ASSERT_GT(pid, 0);
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(out) && std::chrono::steady_clock::now() < giveUp)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_TRUE(fs::exists(out)) << "vdbpack did not create its output folder within 60 s";
    std::this_thread::sleep_for(std::chrono::seconds(2));
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    const Exit e = waitFor(pid, stdoutFile, stderrFile, std::chrono::seconds(120));
    EXPECT_EQ(e.signal, 0) << e;
    EXPECT_EQ(e.code, 130) << e;
    EXPECT_NE(e.err.find("interrupted"), std::string::npos) << e;
    EXPECT_NE(e.err.find("vdbpack pack --resume " + out.string()), std::string::npos) << e;
    std::vector<std::string> withCheckpoint = BED_OUTPUTS;
    withCheckpoint.push_back("checkpoint.vdbpack");
    std::sort(withCheckpoint.begin(), withCheckpoint.end());
    EXPECT_EQ(listFolder(out), withCheckpoint);

    const json r = readJson(out / "run.json");
    EXPECT_EQ(r.value("stopped", ""), "interrupted");
    EXPECT_GT(r.value("pellets_fed", 0L), 0);
    EXPECT_LT(r.value("pellets_fed", 0L), 135);

    const Exit info = run({"info", (out / "bed.vdb").string()});
    EXPECT_EQ(info.code, 0) << info;
    EXPECT_NE(info.out.find("pellet_id  int32"), std::string::npos) << info;
    EXPECT_NE(info.out.find("stopped                      interrupted"), std::string::npos) << info;
}

// ---------------------------------------------------------------------------------------
// Checkpoints and resume

/// @return the bytes of a .vdb after its header's UUID (8 + 4 + 8 + 1 + 36 bytes), which
///         OpenVDB makes new at every write: the metadata and the grids
std::string vdbAfterUuid(const fs::path& path) { return readText(path).substr(57); }

/// Waits until @a dir holds a checkpoint of a step later than @a after. @return its step, or -1
int64_t waitForCheckpoint(const fs::path& dir, int64_t after, pid_t pid)
{
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < giveUp) {
        if (fs::exists(vdbpack::checkpointPath(dir.string()))) {
            try {
                const int64_t step = vdbpack::readCheckpoint(dir.string()).step;
                if (step > after) return step;
            } catch (const vdbpack::Error&) {
                // Renamed into place whole: a read can only fail when it is not there yet.
            }
        }
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid) return -1; // ended before it
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return -1;
}

TEST_F(CliTest, KilledRunsResumeToTheBedOfTheRunThatWasNotKilled)
{
    // The twin that was never stopped, then the same run killed (SIGKILL) twice just
    // after a checkpoint, resumed each time on another thread count, and stopped once by
    // SIGTERM, which writes a checkpoint of its own: the same bed, byte for byte.
    const std::vector<std::string> bed = {"--seed", "3", "feed.count=12"};
    ASSERT_EQ(packDemo(mDir / "twin", bed).code, 0);
    const fs::path out = mDir / "killed";
    std::vector<std::string> args = {"pack", "-q", bedPath("demo.toml"), "-o", out.string(), "feed.count=8", "--no-analysis",
                                     "--threads", "1", "--checkpoint-steps", "100"};
    args.insert(args.end(), bed.begin(), bed.end());
    const fs::path o = mDir / "stdout.txt", e = mDir / "stderr.txt";
    const std::vector<std::string> resume = {"pack", "-q", "--resume", out.string(), "--checkpoint-steps", "100"};
    int64_t step = 0;
    for (int kill = 0; kill < 2; ++kill) {
        std::vector<std::string> a = kill == 0 ? args : resume;
        if (kill > 0) a.insert(a.end(), {"--threads", "2"});
        const pid_t pid = spawn(a, o, e);
        step = waitForCheckpoint(out, step, pid);
        ASSERT_GT(step, 0) << "no checkpoint written before the run ended: " << waitFor(pid, o, e);
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
    }
    // SIGTERM: a checkpoint at the step it stops at, then exit 130.
    const pid_t pid = spawn(resume, o, e);
    ASSERT_GT(waitForCheckpoint(out, step, pid), step);
    ::kill(pid, SIGTERM);
    const Exit term = waitFor(pid, o, e);
    ASSERT_EQ(term.code, 130) << term;
    EXPECT_NE(term.err.find("checkpoint at step"), std::string::npos) << term;
    const vdbpack::Checkpoint cp = vdbpack::readCheckpoint(out.string());
    EXPECT_EQ(cp.resumes, 2);
    EXPECT_EQ(readJson(out / "run.json").value("steps", -1L), cp.step);

    const Exit last = run(resume);
    ASSERT_EQ(last.code, 0) << last;
    EXPECT_FALSE(fs::exists(out / "checkpoint.vdbpack")) << "a finished run keeps no checkpoint";
    EXPECT_EQ(readText(out / "pellets.csv"), readText(mDir / "twin" / "pellets.csv"));
    EXPECT_EQ(vdbAfterUuid(out / "bed.vdb"), vdbAfterUuid(mDir / "twin" / "bed.vdb"));
    const json twin = readJson(mDir / "twin" / "run.json"), resumed = readJson(out / "run.json");
    for (const char* key : {"steps", "turns", "rotations_tried", "commit_conflicts", "pellet_status", "overrides", "seed"})
        EXPECT_EQ(twin[key], resumed[key]) << key;
    EXPECT_EQ(resumed.value("resumes", 0), 3);
    EXPECT_EQ(resumed.value("command_line", ""), cp.run.commandLine) << "the record names the command that started the run";
    EXPECT_GT(resumed.value("wall_seconds_all_segments", 0.0), resumed.value("wall_seconds", 0.0));
    EXPECT_TRUE(temporaryFiles(out).empty());
}

TEST_F(CliTest, ResumeRefusesACheckpointOfAnotherRunSayingWhatDiffers)
{
    // A checkpoint left by SIGTERM, then resumes that change the seed, name another bed
    // file, or find the bed file edited: each refused, the checkpoint kept.
    const fs::path bedCopy = mDir / "demo.toml";
    fs::copy_file(bedPath("demo.toml"), bedCopy);
    const fs::path out = mDir / "out";
    const fs::path o = mDir / "stdout.txt", e = mDir / "stderr.txt";
    const pid_t pid = spawn({"pack", "-q", bedCopy.string(), "-o", out.string(), "--no-analysis", "--seed", "5",
                             "feed.count=12", "--checkpoint-steps", "200"},
                            o, e);
    ASSERT_GT(waitForCheckpoint(out, 0, pid), 0);
    ::kill(pid, SIGTERM);
    ASSERT_EQ(waitFor(pid, o, e).code, 130);
    const std::string checkpoint = readText(out / "checkpoint.vdbpack");
    auto refused = [&](std::vector<std::string> args, const std::string& says) {
        const Exit r = run(args);
        EXPECT_EQ(r.code, 1) << r;
        EXPECT_NE(r.err.find(says), std::string::npos) << r;
        EXPECT_NE(r.err.find((out / "checkpoint.vdbpack").string()), std::string::npos) << "the file is not named: " << r;
        EXPECT_EQ(readText(out / "checkpoint.vdbpack"), checkpoint) << "a refused resume changed the checkpoint";
    };
    refused({"pack", "--resume", out.string(), "--seed", "6", "feed.count=12"}, "the overrides differ");
    refused({"pack", "--resume", out.string(), "--seed", "5"}, "the checkpoint's override 'feed.count=12' is not given now");
    refused({"pack", bedPath("hc1.toml"), "--resume", out.string()}, "is not the one the checkpoint was taken with");
    writeText(bedCopy, readText(bedCopy) + "\n# edited\n");
    refused({"pack", "--resume", out.string()}, "texts differ");
    // Damaged: cut short.
    writeText(out / "checkpoint.vdbpack", checkpoint.substr(0, checkpoint.size() / 2));
    const Exit cut = run({"pack", "--resume", out.string()});
    EXPECT_EQ(cut.code, 1) << cut;
    EXPECT_NE(cut.err.find((out / "checkpoint.vdbpack").string() + " is damaged"), std::string::npos) << cut;
    // Nothing to resume.
    const Exit none = run({"pack", "--resume", (mDir / "nothing").string()});
    EXPECT_EQ(none.code, 1) << none;
    EXPECT_NE(none.err.find("no checkpoint to resume in"), std::string::npos) << none;
}

TEST_F(CliTest, KilledReplicatesResumeToTheFoldersAndAverageOfTheRunThatWasNotKilled)
{
    // Three replicates, killed (SIGKILL) after a checkpoint of the second: the first has
    // finished, the second has a checkpoint, the third has not started. --resume finishes
    // them: the first kept, the second resumed, the third packed; the same beds and average.
    const std::vector<std::string> reps = {"--seed", "5", "--replicates", "3", "--no-report"};
    ASSERT_EQ(packDemo(mDir / "twin", reps, /*analysis=*/true).code, 0);
    const fs::path out = mDir / "killed";
    std::vector<std::string> args = {"pack", "-q", bedPath("demo.toml"), "-o", out.string(), "feed.count=8",
                                     "--threads", "2", "--checkpoint-steps", "50"};
    args.insert(args.end(), reps.begin(), reps.end());
    const fs::path o = mDir / "stdout.txt", e = mDir / "stderr.txt";
    const pid_t pid = spawn(args, o, e);
    ASSERT_GT(waitForCheckpoint(out / "seed-6", 0, pid), 0) << "no checkpoint of the second replicate: " << waitFor(pid, o, e);
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    ASSERT_TRUE(fs::exists(out / "seed-5" / "summary.json"));
    ASSERT_FALSE(fs::exists(out / "seed-6" / "pellets.csv"));
    ASSERT_FALSE(fs::exists(out / "seed-7"));
    struct stat kept {};
    ASSERT_EQ(::stat((out / "seed-5" / "pellets.csv").c_str(), &kept), 0);

    std::vector<std::string> resume = {"pack", "-q", bedPath("demo.toml"), "--resume", out.string(), "feed.count=8",
                                       "--threads", "1"};
    resume.insert(resume.end(), reps.begin(), reps.end());
    // Without the bed file, or with another override: refused, nothing touched.
    const Exit noBed = run({"pack", "--resume", out.string(), "--replicates", "3"});
    EXPECT_EQ(noBed.code, 1) << noBed;
    EXPECT_NE(noBed.err.find("needs the bed file of the run: vdbpack pack BED.toml --replicates 3 --resume"), std::string::npos)
        << noBed;
    std::vector<std::string> other = resume;
    other[5] = "feed.count=9";
    const Exit refused = run(other);
    EXPECT_EQ(refused.code, 1) << refused;
    EXPECT_NE(refused.err.find((out / "seed-5").string() + ": it holds another run"), std::string::npos) << refused;
    EXPECT_FALSE(fs::exists(out / "seed-7"));

    const Exit done = run(resume);
    ASSERT_EQ(done.code, 0) << done;
    EXPECT_NE(done.err.find("seed 5: finished in " + (out / "seed-5").string() + ", kept"), std::string::npos) << done;
    EXPECT_NE(done.err.find("seed 6: resuming " + (out / "seed-6").string() + " from step"), std::string::npos) << done;
    EXPECT_NE(done.err.find("seed 7 -> " + (out / "seed-7").string() + " (no checkpoint and no finished run there"),
              std::string::npos) << done;
    struct stat after {};
    ASSERT_EQ(::stat((out / "seed-5" / "pellets.csv").c_str(), &after), 0);
    EXPECT_EQ(after.st_ino, kept.st_ino) << "the finished replicate was packed again";
    for (const char* seed : {"seed-5", "seed-6", "seed-7"}) {
        EXPECT_EQ(readText(out / seed / "pellets.csv"), readText(mDir / "twin" / seed / "pellets.csv")) << seed;
        EXPECT_FALSE(fs::exists(out / seed / "checkpoint.vdbpack")) << seed;
    }
    EXPECT_EQ(readJson(out / "seed-6" / "run.json").value("resumes", 0), 1);
    const json mean = readJson(out / "summary.json"), twinMean = readJson(mDir / "twin" / "summary.json");
    EXPECT_EQ(mean.value("bulk_voidage", -1.0), twinMean.value("bulk_voidage", -2.0));
    EXPECT_EQ(readText(out / "radial.csv"), readText(mDir / "twin" / "radial.csv"));
}

TEST_F(CliTest, RerunReplacesTheOutputFilesAtomically)
{
    const fs::path out = mDir / "out";
    ASSERT_EQ(packDemo(out, {"--seed", "1"}).code, 0);
    const auto first = snapshot(out);
    std::map<std::string, ino_t> inodes;
    for (const std::string& name : BED_OUTPUTS) {
        struct stat st {};
        ASSERT_EQ(::stat((out / name).c_str(), &st), 0) << name;
        inodes[name] = st.st_ino;
    }

    ASSERT_EQ(packDemo(out, {"--seed", "2"}).code, 0);
    EXPECT_EQ(listFolder(out), BED_OUTPUTS) << "left-over temporary files?";
    EXPECT_TRUE(temporaryFiles(out).empty());
    EXPECT_NE(readText(out / "pellets.csv"), first.at("pellets.csv"));
    EXPECT_EQ(readJson(out / "run.json").value("seed", -1), 2);
    // Each file is a new one renamed over the old (a different inode), not rewritten in place.
    for (const char* name : {"bed.vdb", "pellets.csv", "run.json"}) {
        struct stat st {};
        ASSERT_EQ(::stat((out / name).c_str(), &st), 0) << name;
        EXPECT_NE(st.st_ino, inodes.at(name)) << name << " was rewritten in place";
    }
}

// ---------------------------------------------------------------------------------------
// Bad input: a message naming the file or key, a non-zero exit, and no half-written output

struct BadInput {
    std::string name;
    enum Bed { DEMO, MISSING, TYPO } bed = DEMO;
    bool outputUnderFile = false;          ///< -o names a path under a regular file
    std::vector<std::string> overrides;
    std::vector<std::string> mentions;    ///< stderr must contain each
    int code = 1;
};

std::ostream& operator<<(std::ostream& os, const BadInput& b) { return os << b.name; }

class CliBadInputTest : public CliTest, public ::testing::WithParamInterface<BadInput> {
protected:
    /// The command line of the case, writing to @a out.
    std::vector<std::string> args(const fs::path& out)
    {
        const BadInput& b = GetParam();
        std::string bed = bedPath("demo.toml");
        if (b.bed == BadInput::MISSING) bed = (mDir / "no-such-bed.toml").string();
        if (b.bed == BadInput::TYPO) {
            // The demo bed with a misspelt key in [packing].
            std::string text = readText(bedPath("demo.toml"));
            const size_t at = text.find("[packing]\n");
            EXPECT_NE(at, std::string::npos);
            text.insert(at + 10, "rebound_probabilty = 0.3\n");
            bed = (mDir / "typo-bed.toml").string();
            writeText(bed, text);
        }
        std::vector<std::string> a = {"pack", "-q", bed, "-o", out.string(), "feed.count=8"};
        a.insert(a.end(), b.overrides.begin(), b.overrides.end());
        return a;
    }
};

TEST_P(CliBadInputTest, FailsWithAMessageAndWritesNothing)
{
    const BadInput& b = GetParam();
    fs::path out = mDir / "fresh";
    if (b.outputUnderFile) {
        writeText(mDir / "a-file", "not a folder\n");
        out = mDir / "a-file" / "out";
    }

    // A new output folder: not created, or left empty.
    const Exit e = run(args(out));
    EXPECT_EQ(e.code, b.code) << e;
    EXPECT_EQ(e.err.find("internal error"), std::string::npos) << e;
    for (const std::string& m : b.mentions) EXPECT_NE(e.err.find(m), std::string::npos) << "no '" << m << "'\n" << e;
    EXPECT_TRUE(listFolder(out).empty()) << "the failed run wrote into " << out;
    if (b.outputUnderFile) {
        EXPECT_EQ(readText(mDir / "a-file"), "not a folder\n");
        return;
    }

    // An output folder holding an earlier run: left as it was.
    const fs::path kept = mDir / "kept";
    ASSERT_EQ(packDemo(kept).code, 0);
    const auto before = snapshot(kept);
    const Exit e2 = run(args(kept));
    EXPECT_EQ(e2.code, b.code) << e2;
    EXPECT_EQ(snapshot(kept), before) << "the failed run changed the earlier output";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInputTest,
    ::testing::Values(
        BadInput{"MissingBedFile", BadInput::MISSING, false, {}, {"no-such-bed.toml"}, 2},
        BadInput{"UnknownKeyInBedFile", BadInput::TYPO, false, {}, {"typo-bed.toml", "rebound_probabilty", "did you mean rebound_probability"}},
        BadInput{"UnknownOverrideKey", BadInput::DEMO, false, {"packing.rebound_probabilty=0.3"}, {"demo.toml", "packing.rebound_probabilty"}},
        BadInput{"ReboundProbabilityAboveOne", BadInput::DEMO, false, {"packing.rebound_probability=1.5"}, {"demo.toml", "rebound_probability", "1.5"}},
        BadInput{"ZeroFeedRate", BadInput::DEMO, false, {"packing.feed_rate=0"}, {"demo.toml", "feed_rate"}},
        BadInput{"TooCoarseVoxels", BadInput::DEMO, false, {"grid.voxel_size=2"}, {"demo.toml", "voxel_size"}},
        BadInput{"OutputUnderARegularFile", BadInput::DEMO, true, {}, {"a-file/out"}}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });

} // namespace

// ---------------------------------------------------------------------------------------
// export

TEST_F(CliTest, ExportWritesAClosedMeshOfAPackedBedThatTheReportLinks)
{
    const fs::path bed = mDir / "bed";
    ASSERT_EQ(packDemo(bed).code, 0);
    const Exit e = run({"export", bed.string(), "-o", (bed / "pellets.stl").string(), "--contacts", "bridges", "--report",
                        (mDir / "export.json").string()});
    ASSERT_EQ(e.code, 0) << e;
    EXPECT_NE(e.out.find("closed and manifold"), std::string::npos) << e.out;
    const json j = readJson(mDir / "export.json");
    EXPECT_EQ(j.value("pellets", 0), 8);
    EXPECT_TRUE(j.value("closed", false));
    EXPECT_EQ(j.value("bridges", -1), j.value("contacts_pellet_pellet", 0) + j.value("contacts_pellet_container", 0));
    EXPECT_GT(j.value("contacts_pellet_container", 0), 0) << "pellets lie on the base";
    // The same pellets as the bed: eight 6 mm cylinders, within a percent (bridges add a little).
    const double eight = 8 * PI / 4 * 6.0 * 6.0 * 6.0;
    EXPECT_NEAR(j.value("mesh_volume_mm3", 0.0), eight, 0.01 * eight);
    EXPECT_TRUE(fs::file_size(bed / "pellets.stl") > 84) << "a binary STL with triangles";
    // The mesh does not depend on the thread count.
    ASSERT_EQ(run({"export", "-q", bed.string(), "-o", (mDir / "one.stl").string(), "--contacts", "bridges", "-j", "1"}).code, 0);
    EXPECT_EQ(readText(mDir / "one.stl"), readText(bed / "pellets.stl")) << "1 thread against all cores";

    // The analysis finds the mesh in the bed's folder and links it.
    const Exit a = run({"analyze", "-q", (bed / "bed.vdb").string()});
    ASSERT_EQ(a.code, 0) << a;
    EXPECT_NE(readText(bed / "report.html").find("href=\"pellets.stl\""), std::string::npos);
}

TEST_F(CliTest, ExportRefusesBadInputsWithoutWritingAnything)
{
    const fs::path bed = mDir / "bed";
    ASSERT_EQ(packDemo(bed).code, 0);
    const fs::path empty = mDir / "empty";
    fs::create_directories(empty);
    Exit e = run({"export", empty.string(), "-o", (mDir / "x.stl").string()});
    EXPECT_EQ(e.code, 1) << e;
    EXPECT_NE(e.err.find("no pellets.csv"), std::string::npos) << e.err;

    e = run({"export", bed.string(), "-o", (mDir / "missing" / "x.stl").string()});
    EXPECT_EQ(e.code, 1) << e;
    EXPECT_NE(e.err.find("does not exist"), std::string::npos) << e.err;

    e = run({"export", bed.string(), "-o", (mDir / "x.stl").string(), "--voxel-size", "1.5"});
    EXPECT_EQ(e.code, 1) << e;
    EXPECT_NE(e.err.find("too coarse"), std::string::npos) << e.err;

    e = run({"export", bed.string(), "-o", (mDir / "x.ply").string(), "--what", "fluid", "--voxel-size", "0.5"});
    EXPECT_EQ(e.code, 1) << e;
    EXPECT_NE(e.err.find("PLY has no named parts"), std::string::npos) << e.err;

    e = run({"export", bed.string(), "-o", (mDir / "x.stl").string(), "--contacts", "glue"});
    EXPECT_EQ(e.code, 2) << e;
    EXPECT_FALSE(fs::exists(mDir / "x.stl"));
    EXPECT_FALSE(fs::exists(mDir / "x.ply"));
    EXPECT_TRUE(temporaryFiles(mDir).empty());
}
