/// @file io/Checkpoint.cpp
/// @brief The checkpoint file: a first line naming the format, the run as JSON and the
/// engine's state, each after a line with its length in bytes, and a last line with the
/// FNV-1a 64 hash of everything before it.
#include <vdbpack/io/Checkpoint.h>

#include <vdbpack/Error.h>
#include <vdbpack/Files.h>
#include <vdbpack/Format.h>
#include <vdbpack/Version.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace vdbpack {

namespace {

constexpr const char* CHECKPOINT_FILE = "checkpoint.vdbpack";
constexpr const char* FORMAT_LINE = "vdbpack checkpoint 1\n";

uint64_t fnv1a(const char* data, size_t n)
{
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < n; ++i) {
        h ^= uint8_t(data[i]);
        h *= 1099511628211ull;
    }
    return h;
}

std::string hex16(uint64_t v)
{
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)v);
    return buf;
}

nlohmann::json toJson(const Checkpoint& cp)
{
    const CheckpointRun& r = cp.run;
    return {{"vdbpack_version", r.version},      {"bed_file", r.bedFile},
            {"bed_file_absolute", r.bedFileAbsolute}, {"bed_text", r.bedText},
            {"overrides", r.overrides},          {"start_poses", r.startPoses},
            {"start_poses_hash", r.startPosesHash}, {"pellet_shapes", r.shapes},
            {"command_line", r.commandLine},     {"analyze", r.analyze},
            {"report", r.report},                {"step", cp.step},
            {"wall_seconds", cp.wallSeconds},    {"resumes", cp.resumes},
            {"checkpoints", cp.checkpoints}};
}

/// Read the part of @a text at @a pos that a line with its length opens.
std::string lengthPrefixed(const std::string& text, size_t& pos, const std::string& path, const char* what)
{
    const size_t eol = text.find('\n', pos);
    if (eol == std::string::npos || eol == pos || eol - pos > 20)
        throw IoError("checkpoint " + path + " is damaged: the length of its " + what + " is missing");
    unsigned long long n = 0;
    for (size_t i = pos; i < eol; ++i) {
        if (text[i] < '0' || text[i] > '9') throw IoError("checkpoint " + path + " is damaged: the length of its " + what + " is not a number");
        n = n * 10 + unsigned(text[i] - '0');
    }
    pos = eol + 1;
    if (n > text.size() - pos) throw IoError("checkpoint " + path + " is damaged: its " + what + " is cut short");
    std::string part = text.substr(pos, size_t(n));
    pos += size_t(n);
    return part;
}

} // namespace

std::string checkpointPath(const std::string& outDir) { return (fs::path(outDir) / CHECKPOINT_FILE).string(); }

std::string textHash(const std::string& text) { return hex16(fnv1a(text.data(), text.size())); }

void writeCheckpoint(const std::string& outDir, const Checkpoint& cp)
{
    const std::string head = toJson(cp).dump();
    std::string text = FORMAT_LINE;
    text += std::to_string(head.size()) + "\n" + head;
    text += std::to_string(cp.engineState.size()) + "\n";
    text += cp.engineState;
    text += hex16(fnv1a(text.data(), text.size())) + "\n";
    writeFileAtomic(checkpointPath(outDir), text);
}

Checkpoint readCheckpoint(const std::string& outDir)
{
    const std::string path = checkpointPath(outDir);
    std::error_code ec;
    if (!fs::exists(path, ec))
        throw IoError("no checkpoint to resume in " + outDir + " (" + path + " does not exist): the run finished, or it "
                      "was stopped before its first checkpoint; start it again without --resume");
    const std::string text = readFile(path);
    const std::string first = FORMAT_LINE;
    if (text.compare(0, first.size(), first) != 0)
        throw IoError("checkpoint " + path + " is not a vdbpack checkpoint of format 1 (its first line is not '" +
                      first.substr(0, first.size() - 1) + "')");
    // The hash line: the last 17 bytes.
    if (text.size() < first.size() + 17 || text.back() != '\n')
        throw IoError("checkpoint " + path + " is damaged: it is cut short (no checksum line at its end)");
    const size_t body = text.size() - 17;
    if (text.substr(body, 16) != hex16(fnv1a(text.data(), body)))
        throw IoError("checkpoint " + path + " is damaged: its checksum does not match its contents");

    size_t pos = first.size();
    const std::string head = lengthPrefixed(text, pos, path, "run record");
    Checkpoint cp;
    cp.engineState = lengthPrefixed(text, pos, path, "engine state");
    if (pos != body) throw IoError("checkpoint " + path + " is damaged: bytes follow its engine state");
    const nlohmann::json j = nlohmann::json::parse(head, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw IoError("checkpoint " + path + " is damaged: its run record is not JSON");
    try {
        CheckpointRun& r = cp.run;
        r.version = j.at("vdbpack_version").get<std::string>();
        r.bedFile = j.at("bed_file").get<std::string>();
        r.bedFileAbsolute = j.at("bed_file_absolute").get<std::string>();
        r.bedText = j.at("bed_text").get<std::string>();
        r.overrides = j.at("overrides").get<std::vector<std::string>>();
        r.startPoses = j.at("start_poses").get<std::string>();
        r.startPosesHash = j.at("start_poses_hash").get<std::string>();
        r.shapes = j.at("pellet_shapes").get<std::string>();
        r.commandLine = j.at("command_line").get<std::string>();
        r.analyze = j.at("analyze").get<bool>();
        r.report = j.at("report").get<bool>();
        cp.step = j.at("step").get<int64_t>();
        cp.wallSeconds = j.at("wall_seconds").get<double>();
        cp.resumes = j.at("resumes").get<int>();
        cp.checkpoints = j.at("checkpoints").get<int64_t>();
    } catch (const nlohmann::json::exception& e) {
        throw IoError("checkpoint " + path + " is damaged: its run record lacks a field (" + e.what() + ")");
    }
    return cp;
}

CheckpointRun checkpointRun(const Bed& bed, const std::vector<std::string>& overrides, const std::string& startPoses,
                            const std::string& commandLine, bool analyze, bool report)
{
    CheckpointRun r;
    r.version = version();
    r.bedFile = bed.sourcePath;
    std::error_code ec;
    const fs::path absolute = fs::absolute(bed.sourcePath, ec);
    r.bedFileAbsolute = ec ? bed.sourcePath : absolute.lexically_normal().string();
    r.bedText = bed.sourceText;
    r.overrides = overrides;
    r.startPoses = startPoses;
    if (!startPoses.empty()) r.startPosesHash = textHash(readFile(startPoses));
    r.shapes = pelletShapesFingerprint(bed);
    r.commandLine = commandLine;
    r.analyze = analyze;
    r.report = report;
    return r;
}

std::string pelletShapesFingerprint(const Bed& bed)
{
    std::string f;
    for (size_t n = 0; n < bed.population.kinds.size(); ++n) {
        const PelletKind& k = bed.population.kinds[n];
        f += k.name + ":" + k.shape->kind() + " volume " + formatNumber(k.shape->volume(), 17) + " radius " +
             formatNumber(k.shape->boundingRadius(), 17) + " dps " + formatNumber(k.shape->dps(), 17);
        const GeometrySpec& spec = bed.pelletSpec(n);
        if (!spec.file.empty()) {
            std::error_code ec;
            f += " file " + fs::path(spec.file).filename().string() + " " + (fs::exists(spec.file, ec) ? textHash(readFile(spec.file)) : "missing");
        }
        f += "; ";
    }
    return f;
}

void checkCheckpointMatches(const Checkpoint& saved, const CheckpointRun& now, const std::string& path)
{
    const CheckpointRun& was = saved.run;
    const std::string refused = "cannot resume from " + path + ": ";
    if (was.version != now.version)
        throw Error(refused + "it was written by vdbpack " + was.version + ", this is vdbpack " + now.version +
                    "; a checkpoint resumes only with the version that wrote it (its engine may move pellets differently)");
    if (was.bedText != now.bedText)
        throw Error(refused + "the bed file " + now.bedFile + " is not the one the checkpoint was taken with (" + was.bedFile +
                    "): their texts differ");
    if (was.overrides != now.overrides) {
        // Name the first override that differs.
        std::string which;
        for (const std::string& o : was.overrides)
            if (std::find(now.overrides.begin(), now.overrides.end(), o) == now.overrides.end()) {
                which = "the checkpoint's override '" + o + "' is not given now";
                break;
            }
        if (which.empty())
            for (const std::string& o : now.overrides)
                if (std::find(was.overrides.begin(), was.overrides.end(), o) == was.overrides.end()) {
                    which = "the override '" + o + "' was not the checkpoint's";
                    break;
                }
        if (which.empty()) which = "the same overrides in another order";
        std::string list;
        for (const std::string& o : was.overrides) list += (list.empty() ? "" : " ") + o;
        throw Error(refused + "the overrides differ: " + which + " (the checkpoint's: " + (list.empty() ? "none" : list) + ")");
    }
    if (was.startPoses != now.startPoses || was.startPosesHash != now.startPosesHash)
        throw Error(refused + "the start poses differ: the checkpoint's run started from " +
                    (was.startPoses.empty() ? std::string("no pose table") : "--from " + was.startPoses) + ", this one from " +
                    (now.startPoses.empty() ? std::string("none") : "--from " + now.startPoses) +
                    (was.startPoses == now.startPoses ? " (the file has changed since)" : ""));
    if (was.shapes != now.shapes)
        throw Error(refused + "the pellet shapes differ (a mesh file changed since the checkpoint?): the checkpoint's are " +
                    was.shapes + "these are " + now.shapes);
}

} // namespace vdbpack
