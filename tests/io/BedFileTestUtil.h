/// @file tests/io/BedFileTestUtil.h
/// @brief What the bed-file tests share (BedFileTest, BedOptionsTest, BedBuildTest): small
/// beds, a cube STL, the fixture with its own folder, and message checks.
#pragma once

#include <gtest/gtest.h>

#include <vdbpack/Error.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/shape/AnalyticShapes.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace vdbpack::test {

// A small valid bed: 10 solid cylinders 6 x 6 mm in a 60 mm column at 0.5 mm (the
// default 50 rings are then 0.6 mm wide, at least one voxel).
inline constexpr const char* MINIMAL = R"([grid]
voxel_size = 0.5

[container]
type = "column"
inner_diameter = 60
height = 40

[[pellets]]
shape = "cylinder"
diameter = 6
height = 6
count = 10
)";

// Header lines 1-7 of a bed (grid + column), for tests that vary the pellets.
inline constexpr const char* COLUMN = R"([grid]
voxel_size = 0.5

[container]
type = "column"
inner_diameter = 60
height = 40
)";

inline std::string readText(const fs::path& p)
{
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// An ascii STL of an axis-aligned cube [0, size]^3, outward normals; without the top
// face when @a open.
inline std::string cubeStl(double size, bool open = false)
{
    const int faces[6][4][3] = {
        {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
        {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
        {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
    };
    const int normals[6][3] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0}};
    std::ostringstream os;
    os << "solid cube\n";
    for (int f = 0; f < 6; ++f) {
        if (open && f == 1) continue;
        for (int t = 0; t < 2; ++t) {
            const int idx[3] = {0, t == 0 ? 1 : 2, t == 0 ? 2 : 3};
            os << "  facet normal " << normals[f][0] << " " << normals[f][1] << " " << normals[f][2] << "\n"
               << "    outer loop\n";
            for (int v : idx) {
                os << "      vertex " << faces[f][v][0] * size << " " << faces[f][v][1] * size << " "
                   << faces[f][v][2] * size << "\n";
            }
            os << "    endloop\n  endfacet\n";
        }
    }
    os << "endsolid cube\n";
    return os.str();
}

/// Each test gets its own folder, mDir, removed afterwards.
class BedFileFixture : public ::testing::Test {
protected:
    void SetUp() override
    {
        static std::atomic<int> counter{0};
        const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
        mDir = fs::temp_directory_path() /
               ("vdbpack-bedfile-" + std::to_string(stamp) + "-" + std::to_string(counter++));
        fs::create_directories(mDir);
    }
    void TearDown() override
    {
        std::error_code ec;
        fs::remove_all(mDir, ec);
    }

    /// Write @a text to mDir/name; @return its path
    std::string write(const std::string& name, const std::string& text)
    {
        const fs::path p = mDir / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p.string();
    }

    /// Load @a text as mDir/name and @return the BedFileError message ("" and a
    /// failure when it loads)
    std::string loadError(const std::string& name, const std::string& text)
    {
        const std::string path = write(name, text);
        try {
            loadBedFile(path);
        } catch (const BedFileError& e) {
            return e.what();
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not a BedFileError: " << e.what();
            return e.what();
        }
        ADD_FAILURE() << name << " loaded, an error was expected";
        return "";
    }

    /// @return the message of applyOverrides() on @a bed ("" and a failure when accepted)
    static std::string overrideError(Bed bed, const std::vector<std::string>& overrides)
    {
        try {
            applyOverrides(bed, overrides);
        } catch (const BedFileError& e) {
            return e.what();
        }
        ADD_FAILURE() << "overrides accepted, an error was expected";
        return "";
    }

    fs::path mDir;
};

inline void expectContains(const std::string& message, const std::vector<std::string>& parts)
{
    for (const std::string& p : parts) {
        EXPECT_NE(message.find(p), std::string::npos) << "expected \"" << p << "\" in:\n" << message;
    }
}

inline std::string withoutComments(const std::string& text)
{
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
        if (line.rfind("#", 0) != 0) out += line + "\n";
    }
    return out;
}

inline size_t lineCount(const std::string& s)
{
    return s.empty() ? 0 : size_t(std::count(s.begin(), s.end(), '\n')) + 1;
}

inline std::vector<fs::path> shippedBeds()
{
    std::vector<fs::path> beds;
    for (const auto& entry : fs::directory_iterator(VDBPACK_SOURCE_DIR "/data/beds")) {
        if (entry.path().extension() == ".toml") beds.push_back(entry.path());
    }
    std::sort(beds.begin(), beds.end());
    return beds;
}

// Same parameters and the same shapes and container.
inline void expectSameBed(const Bed& a, const Bed& b)
{
    EXPECT_EQ(effectiveParameters(a), effectiveParameters(b));
    ASSERT_TRUE(a.container && b.container);
    EXPECT_EQ(a.container->describe(), b.container->describe());
    ASSERT_EQ(a.population.kinds.size(), b.population.kinds.size());
    for (size_t i = 0; i < a.population.kinds.size(); ++i) {
        const PelletKind &ka = a.population.kinds[i], &kb = b.population.kinds[i];
        EXPECT_EQ(ka.name, kb.name);
        EXPECT_EQ(ka.count, kb.count);
        EXPECT_EQ(ka.fraction, kb.fraction);
        EXPECT_EQ(ka.shape->kind(), kb.shape->kind());
        EXPECT_EQ(ka.shape->describe(), kb.shape->describe());
        EXPECT_NEAR(ka.shape->volume(), kb.shape->volume(), 1e-9 * ka.shape->volume());
    }
    EXPECT_EQ(a.population.totalCount, b.population.totalCount);
    EXPECT_EQ(a.population.fillHeight, b.population.fillHeight);
}

} // namespace vdbpack::test
