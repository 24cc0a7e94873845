/// @file tests/cli/CompareCliTest.cpp
/// @brief `vdbpack compare` end to end on two replicates of the demo bed (8 pellets, seeds
/// 5 and 6, packed once for the suite): a bed against itself, the two replicates against
/// their own analyses, the replicate folder as one bed with its spread, a .vdb against its
/// pose table, another voxel size, and the errors for bad inputs.
#include <vdbpack/Files.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path SOURCE_DIR = VDBPACK_SOURCE_DIR;

struct Exit {
    int code = -1;
    std::string out, err;
};

std::ostream& operator<<(std::ostream& os, const Exit& e)
{
    return os << "exit code " << e.code << "\n--- stdout ---\n" << e.out << "--- stderr ---\n" << e.err;
}

/// The radial voidage column of a radial.csv.
std::vector<double> radialVoidage(const fs::path& csv)
{
    std::vector<double> v;
    std::istringstream in(vdbpack::readFile(csv.string()));
    std::string line;
    std::getline(in, line);
    size_t column = 0;
    for (size_t a = 0, n = 0;; ++n) {
        const size_t b = line.find(',', a);
        if (line.substr(a, b - a) == "voidage") column = n;
        if (b == std::string::npos) break;
        a = b + 1;
    }
    while (std::getline(in, line)) {
        size_t a = 0;
        for (size_t n = 0; n < column; ++n) a = line.find(',', a) + 1;
        v.push_back(std::stod(line.substr(a, line.find(',', a) - a)));
    }
    return v;
}

/// Two replicates of the demo bed, packed and analysed once for all the tests.
class CompareCli : public ::testing::Test {
protected:
    static void SetUpTestSuite()
    {
        sDir = fs::temp_directory_path() / ("vdbpack-compare-cli-" + std::to_string(::getpid()));
        fs::remove_all(sDir);
        fs::create_directories(sDir);
        const Exit e = run("pack -q " + (SOURCE_DIR / "data/beds/demo.toml").string() + " -o " + (sDir / "reps").string() +
                           " feed.count=8 --seed 5 --replicates 2 --no-report");
        ASSERT_EQ(e.code, 0) << e;
    }
    static void TearDownTestSuite()
    {
        std::error_code ec;
        fs::remove_all(sDir, ec);
    }

    static Exit run(const std::string& args)
    {
        const fs::path out = sDir / "stdout.txt", err = sDir / "stderr.txt";
        const std::string cmd = std::string(VDBPACK_BINARY) + " " + args + " > " + out.string() + " 2> " + err.string();
        const int status = std::system(cmd.c_str());
        Exit e;
        e.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        e.out = vdbpack::readFile(out.string());
        e.err = vdbpack::readFile(err.string());
        return e;
    }

    static std::string path(const std::string& name) { return (sDir / name).string(); }
    static json summary(const std::string& dir) { return json::parse(vdbpack::readFile(path(dir + "/summary.json"))); }

    static fs::path sDir;
};

fs::path CompareCli::sDir;

/// summary.json's value at JSON pointer @a key, NaN when absent or null.
double at(const json& j, const std::string& key)
{
    const json::json_pointer p(key);
    return j.contains(p) && j.at(p).is_number() ? j.at(p).get<double>() : std::nan("");
}

} // namespace

TEST_F(CompareCli, ABedAgainstItselfHasNoDifferences)
{
    const Exit e = run("compare " + path("reps/seed-5") + " " + path("reps/seed-5") + " -o " + path("self"));
    ASSERT_EQ(e.code, 0) << e;
    EXPECT_NE(e.out.find("radial voidage B - A: rms 0.0000"), std::string::npos) << e;
    const json j = summary("self");
    ASSERT_GE(j["figures"].size(), 10u) << j.dump(2);
    for (const auto& [key, f] : j["figures"].items()) {
        EXPECT_EQ(f["difference"][1], 0.0) << key;
        EXPECT_EQ(f["mean"][0], f["mean"][1]) << key;
    }
    EXPECT_EQ(j["radial"]["rms_difference"][1], 0.0);
    EXPECT_EQ(j["beds"][0]["kind"], "folder");
    EXPECT_TRUE(fs::exists(path("self/compare.html")));
}

TEST_F(CompareCli, TwoReplicatesDifferAsTheirOwnAnalyses)
{
    const Exit e = run("compare " + path("reps/seed-5") + " " + path("reps/seed-6") + " -o " + path("two") + " -q --no-report");
    ASSERT_EQ(e.code, 0) << e;
    EXPECT_TRUE(e.out.empty()) << e;
    EXPECT_FALSE(fs::exists(path("two/compare.html")));
    // Every figure and its difference as `pack` analysed the two beds (same parameters:
    // the first bed's [analysis], 20 rings).
    const json j = summary("two"), a = summary("reps/seed-5"), b = summary("reps/seed-6");
    EXPECT_EQ(j["parameters"]["rings"], a["parameters"]["rings"]);
    int checked = 0;
    for (const auto& [key, f] : j["figures"].items()) {
        const double va = at(a, "/" + key), vb = at(b, "/" + key);
        if (!std::isfinite(va) || !std::isfinite(vb)) continue;
        EXPECT_DOUBLE_EQ(f["mean"][0].get<double>(), va) << key;
        EXPECT_DOUBLE_EQ(f["mean"][1].get<double>(), vb) << key;
        EXPECT_NEAR(f["difference"][1].get<double>(), vb - va, 1e-12 * std::max(1.0, std::abs(va))) << key;
        ++checked;
    }
    EXPECT_GE(checked, 10) << j["figures"].dump(2);
    for (const char* key : {"bulk_voidage", "contacts/coordination_number", "structure/wall_0_5_dpv_voidage",
                            "structure/core_voidage", "orientation/all/mean_deg"})
        EXPECT_TRUE(j["figures"].contains(key)) << key;
    EXPECT_NE(at(j, "/figures/bulk_voidage/difference/1"), 0.0) << "two seeds gave the same bed";
    // The rms of the radial difference, from the two radial.csv files.
    const std::vector<double> ra = radialVoidage(sDir / "reps/seed-5/radial.csv"), rb = radialVoidage(sDir / "reps/seed-6/radial.csv");
    ASSERT_EQ(ra.size(), rb.size());
    double ss = 0;
    for (size_t n = 0; n < ra.size(); ++n) ss += (rb[n] - ra[n]) * (rb[n] - ra[n]);
    EXPECT_NEAR(at(j, "/radial/rms_difference/1"), std::sqrt(ss / double(ra.size())), 1e-7);
    EXPECT_GT(at(j, "/radial/rms_difference/1"), 0.0);
}

TEST_F(CompareCli, AReplicateFolderIsOneBedWithItsSpread)
{
    // (--labels before the beds: it takes one argument, the beds stay beds.)
    const Exit e = run("compare --labels mean,seed5 " + path("reps") + " " + path("reps/seed-5") + " -o " + path("rep"));
    ASSERT_EQ(e.code, 0) << e;
    const json j = summary("rep"), agg = summary("reps");
    EXPECT_EQ(j["beds"][0]["kind"], "replicates");
    EXPECT_EQ(j["beds"][0]["runs"], 2);
    EXPECT_EQ(j["beds"][0]["label"], "mean");
    EXPECT_EQ(j["beds"][1]["label"], "seed5");
    // The same mean and spread as `pack --replicates` wrote.
    // (The figure keys hold slashes: "contacts/coordination_number" is one key.)
    for (const char* key : {"bulk_voidage", "overall_voidage", "contacts/coordination_number"}) {
        const json &ours = j["figures"][key], &theirs = agg["figures"][key];
        ASSERT_TRUE(ours.is_object() && theirs.is_object()) << key;
        EXPECT_NEAR(ours["mean"][0].get<double>(), theirs["mean"].get<double>(), 1e-12) << key;
        EXPECT_NEAR(ours["stdev"][0].get<double>(), theirs["stdev"].get<double>(), 1e-12) << key;
        EXPECT_GT(ours["stdev"][0].get<double>(), 0.0) << key;
        EXPECT_EQ(ours["runs"][0], 2) << key;
    }
    const std::string html = vdbpack::readFile(path("rep/compare.html"));
    EXPECT_NE(html.find("&plusmn;"), std::string::npos);
    EXPECT_NE(html.find("seed5 &minus; mean"), std::string::npos);
}

TEST_F(CompareCli, AVdbAgainstItsPoseTableAndAnotherLattice)
{
    const std::string bed = path("reps/seed-5/bed.vdb"), poses = path("reps/seed-5/pellets.csv");
    const std::string bedFile = path("reps/seed-5/effective-bed.toml");
    Exit e = run("compare " + bed + " " + poses + " --bed " + bedFile + " -o " + path("poses") + " -q");
    ASSERT_EQ(e.code, 0) << e;
    json j = summary("poses");
    EXPECT_EQ(j["beds"][0]["kind"], "vdb");
    EXPECT_EQ(j["beds"][1]["kind"], "poses");
    // The pose table voxelised with the bed's own shapes and lattice is the packed bed,
    // voxel for voxel: every figure the same.
    for (const auto& [key, f] : j["figures"].items()) {
        if (!f["mean"][0].is_number()) continue;
        EXPECT_EQ(f["difference"][1], 0.0) << key;
    }
    EXPECT_EQ(at(j, "/radial/rms_difference/1"), 0.0);

    // On a 0.4 mm lattice both are voxelised again from their poses, and agree with each other.
    e = run("compare " + path("reps/seed-5") + " " + poses + ":" + bedFile + " --voxel-size 0.4 -o " + path("fine") + " -q");
    ASSERT_EQ(e.code, 0) << e;
    j = summary("fine");
    EXPECT_DOUBLE_EQ(at(j, "/parameters/voxel_size_mm"), 0.4);
    EXPECT_NE(j["beds"][0]["measured"][0].get<std::string>().find("voxelised at 0.4 mm"), std::string::npos) << j["beds"].dump(2);
    EXPECT_EQ(at(j, "/figures/bulk_voidage/difference/1"), 0.0);
}

TEST_F(CompareCli, BadInputsAreNamed)
{
    fs::create_directories(path("empty"));
    vdbpack::writeFileAtomic(path("notes.txt"), "not a bed\n");
    std::string wide = vdbpack::readFile((SOURCE_DIR / "data/beds/demo.toml").string());
    const size_t d = wide.find("inner_diameter = 40.0");
    ASSERT_NE(d, std::string::npos);
    wide.replace(d, 21, "inner_diameter = 48.0");
    vdbpack::writeFileAtomic(path("wide.toml"), wide);
    const std::string a = path("reps/seed-5");
    const struct {
        std::string args, says;
    } cases[] = {
        {a + " " + path("empty"), path("empty") + ": no bed in this folder"},
        {a + " " + path("missing"), path("missing") + ": no such file or folder"},
        {a + " " + path("notes.txt"), path("notes.txt") + ": not a bed compare can read"},
        {a + " " + path("reps/seed-6/pellets.csv"), "pellets.csv: a pose table needs a bed file"},
        {a + " " + path("reps/seed-6/pellets.csv") + ":" + path("wide.toml"), "column of inner diameter 48 mm"},
        {a + " " + a + " analysis.rigns=4", "rigns"},
    };
    for (const auto& c : cases) {
        fs::remove_all(path("bad"));
        const Exit e = run("compare " + c.args + " -o " + path("bad"));
        EXPECT_EQ(e.code, 1) << c.args << "\n" << e;
        EXPECT_NE(e.err.find(c.says), std::string::npos) << c.args << "\n" << e;
        EXPECT_FALSE(fs::exists(path("bad/summary.json"))) << c.args;
    }
    // A bare .vdb on another lattice cannot be voxelised again.
    fs::create_directories(path("bare"));
    fs::copy_file(path("reps/seed-6/bed.vdb"), path("bare/bed.vdb"), fs::copy_options::overwrite_existing);
    const Exit e = run("compare " + a + " " + path("bare/bed.vdb") + " --voxel-size 0.4 -o " + path("bad"));
    EXPECT_EQ(e.code, 1) << e;
    EXPECT_NE(e.err.find(path("bare/bed.vdb") + ": its voxels are 0.5 mm"), std::string::npos) << e;
    EXPECT_EQ(run("compare -o " + path("bad")).code, 2);
    EXPECT_EQ(run("compare analysis.rings=4 -o " + path("bad")).code, 2);
}
