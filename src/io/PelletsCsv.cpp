/// @file io/PelletsCsv.cpp
/// @brief pellets.csv writer and reader. Numbers are formatted as %.17g by formatNumber()
/// (Format.h, std::to_chars) and read with std::from_chars, so the file does not depend on
/// the C locale and every double reads back bit for bit. Text fields holding a comma or a double quote are
/// quoted as in RFC 4180; line breaks in text fields are refused. readPoseTable() reads the
/// same format, and other tools' tables, by the column names of the header.
#include <vdbpack/io/PelletsCsv.h>

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/Files.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <set>
#include <system_error>

namespace vdbpack {

namespace {

const char* const HEADER = "id,kind,shape,x_mm,y_mm,z_mm,qw,qx,qy,qz";
constexpr size_t FIELD_COUNT = 10;

void appendNumber(std::string& out, double v) { out += formatNumber(v, 17); }

void appendText(std::string& out, const std::string& path, const std::string& what, const std::string& text)
{
    if (text.find_first_of("\r\n") != std::string::npos)
        throw IoError("cannot write " + path + ": " + what + " \"" + text + "\" contains a line break");
    if (text.find_first_of(",\"") == std::string::npos) {
        out += text;
        return;
    }
    out += '"';
    for (char c : text) {
        if (c == '"') out += '"';
        out += c;
    }
    out += '"';
}

/// Split one line into fields (RFC 4180 quoting, no line breaks inside quotes).
/// @return false when a quoted field is not closed or is followed by other characters
bool splitFields(const std::string& line, std::vector<std::string>& fields)
{
    fields.clear();
    size_t pos = 0;
    while (true) {
        std::string field;
        if (pos < line.size() && line[pos] == '"') {
            ++pos;
            while (true) {
                if (pos >= line.size()) return false;
                if (line[pos] == '"') {
                    if (pos + 1 < line.size() && line[pos + 1] == '"') {
                        field += '"';
                        pos += 2;
                        continue;
                    }
                    ++pos;
                    break;
                }
                field += line[pos++];
            }
            if (pos < line.size() && line[pos] != ',') return false;
        } else {
            const size_t end = line.find(',', pos);
            field = line.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
            pos = end == std::string::npos ? line.size() : end;
        }
        fields.push_back(std::move(field));
        if (pos >= line.size()) return true;
        ++pos; // skip the comma
    }
}

bool parseDouble(const std::string& s, double& v)
{
    const char* first = s.data();
    const char* last = s.data() + s.size();
    if (first != last && *first == '+') ++first; // from_chars refuses a leading '+'
    const auto res = std::from_chars(first, last, v, std::chars_format::general);
    return res.ec == std::errc() && res.ptr == last && first != last;
}

bool parseInt(const std::string& s, int& v)
{
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    return res.ec == std::errc() && res.ptr == s.data() + s.size() && !s.empty();
}

} // namespace

void writePelletsCsv(const std::string& path, const std::vector<PelletRecord>& pellets)
{
    std::string text = std::string(HEADER) + "\n";
    text.reserve(text.size() + pellets.size() * 200);
    for (const PelletRecord& p : pellets) {
        text += std::to_string(p.id);
        text += ',';
        appendText(text, path, "pellet kind", p.kind);
        text += ',';
        appendText(text, path, "shape", p.shape);
        const double values[7] = {p.pose.com.x(),      p.pose.com.y(),      p.pose.com.z(),
                                  p.pose.rotation.w(), p.pose.rotation.x(), p.pose.rotation.y(),
                                  p.pose.rotation.z()};
        for (double v : values) {
            text += ',';
            appendNumber(text, v);
        }
        text += '\n';
    }
    writeFileAtomic(path, text);
}

std::vector<PelletRecord> readPelletsCsv(const std::string& path)
{
    const std::string text = readFile(path);
    std::vector<PelletRecord> pellets;
    std::set<int> ids;
    std::vector<std::string> fields;
    static const char* const NAMES[FIELD_COUNT] = {"id", "kind", "shape", "x_mm", "y_mm",
                                                   "z_mm", "qw", "qx", "qy", "qz"};

    bool sawHeader = false;
    forEachLine(text, [&](std::string& line, size_t lineNo) {
        const std::string where = path + ":" + std::to_string(lineNo) + ": ";

        if (!sawHeader) {
            if (line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
            if (line != HEADER)
                throw IoError(where + "expected the header line \"" + HEADER + "\", found \"" + line + "\"");
            sawHeader = true;
            return;
        }
        if (line.empty()) return; // blank lines (e.g. at the end) carry no row

        if (!splitFields(line, fields))
            throw IoError(where + "malformed quoted field in \"" + line + "\"");
        if (fields.size() != FIELD_COUNT)
            throw IoError(where + "expected " + std::to_string(FIELD_COUNT) + " comma-separated fields (" +
                          HEADER + "), found " + std::to_string(fields.size()));

        PelletRecord rec;
        if (!parseInt(fields[0], rec.id) || rec.id < 1)
            throw IoError(where + "id must be a positive integer, found \"" + fields[0] + "\"");
        if (!ids.insert(rec.id).second)
            throw IoError(where + "pellet id " + fields[0] + " appears twice");
        rec.kind = fields[1];
        rec.shape = fields[2];
        double v[7];
        for (size_t n = 0; n < 7; ++n) {
            if (!parseDouble(fields[3 + n], v[n]))
                throw IoError(where + NAMES[3 + n] + " must be a number, found \"" + fields[3 + n] + "\"");
        }
        rec.pose.com = Vec3d(v[0], v[1], v[2]);
        rec.pose.rotation = Quatd(v[3], v[4], v[5], v[6]); // as stored: no renormalisation
        pellets.push_back(std::move(rec));
    });
    if (!sawHeader) throw IoError(path + ": empty file, expected the header line \"" + std::string(HEADER) + "\"");
    return pellets;
}

PoseTable readPoseTable(const std::string& path)
{
    static const char* const REQUIRED[8] = {"id", "x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz"};
    const std::string text = readFile(path);
    PoseTable table;
    table.path = path;
    size_t col[8] = {};
    size_t kindCol = std::string::npos, shapeCol = std::string::npos;
    std::set<long long> ids;
    std::vector<std::string> fields;
    auto split = [&](const std::string& line) {
        if (!splitFields(line, fields)) return false;
        for (std::string& f : fields) { // other tools write "1, 2, 3"
            const size_t a = f.find_first_not_of(" \t"), b = f.find_last_not_of(" \t");
            f = a == std::string::npos ? std::string() : f.substr(a, b - a + 1);
        }
        return true;
    };
    auto columnName = [&](size_t c) { return "column " + table.columns[c] + " (field " + std::to_string(c + 1) + ")"; };

    forEachLine(text, [&](std::string& line, size_t lineNo) {
        const std::string where = path + ":" + std::to_string(lineNo) + ": ";
        if (table.columns.empty()) {
            // The header: find the columns by name.
            if (line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
            if (!split(line) || line.empty())
                throw IoError(where + "expected a header line naming the columns (id,x_mm,y_mm,z_mm,qw,qx,qy,qz; kind "
                              "and shape optional), found \"" + line + "\"");
            table.columns = fields;
            for (size_t n = 0; n < 8; ++n) {
                const auto it = std::find(fields.begin(), fields.end(), REQUIRED[n]);
                if (it == fields.end())
                    throw IoError(where + "the header has no column " + REQUIRED[n] + " (a pose table needs the columns "
                                  "id,x_mm,y_mm,z_mm,qw,qx,qy,qz, kind and shape are optional; found \"" + line + "\")");
                col[n] = size_t(it - fields.begin());
            }
            for (size_t c = 0; c < fields.size(); ++c) {
                if (fields[c] == "kind") kindCol = c;
                if (fields[c] == "shape") shapeCol = c;
            }
            table.hasKind = kindCol != std::string::npos;
            return;
        }
        if (line.empty()) return; // blank lines (e.g. at the end) carry no row

        if (!split(line)) throw IoError(where + "malformed quoted field in \"" + line + "\"");
        if (fields.size() != table.columns.size())
            throw IoError(where + "expected " + std::to_string(table.columns.size()) +
                          " comma-separated fields as in the header, found " + std::to_string(fields.size()));
        PelletRecord rec;
        long long id = 0;
        const std::string& idText = fields[col[0]];
        const auto res = std::from_chars(idText.data(), idText.data() + idText.size(), id);
        if (idText.empty() || res.ec != std::errc() || res.ptr != idText.data() + idText.size() || id < INT32_MIN ||
            id > INT32_MAX)
            throw IoError(where + columnName(col[0]) + " must be an integer, found \"" + idText + "\"");
        if (!ids.insert(id).second) throw IoError(where + "pellet id " + idText + " appears twice");
        rec.id = int(id);
        double v[7];
        for (size_t n = 0; n < 7; ++n) {
            const std::string& f = fields[col[n + 1]];
            if (!parseDouble(f, v[n]) || !std::isfinite(v[n]))
                throw IoError(where + columnName(col[n + 1]) + " must be a finite number, found \"" + f + "\"");
        }
        const Quatd q(v[3], v[4], v[5], v[6]);
        if (!(q.norm() > 1e-12))
            throw IoError(where + "columns qw,qx,qy,qz: the quaternion (" + fields[col[4]] + ", " + fields[col[5]] + ", " +
                          fields[col[6]] + ", " + fields[col[7]] +
                          ") has zero length; a pose needs a unit quaternion body to world");
        rec.pose.com = Vec3d(v[0], v[1], v[2]);
        rec.pose.rotation = q.normalized();
        if (kindCol != std::string::npos) rec.kind = fields[kindCol];
        if (shapeCol != std::string::npos) rec.shape = fields[shapeCol];
        table.pellets.push_back(std::move(rec));
        table.lines.push_back(lineNo);
    });
    if (table.columns.empty())
        throw IoError(path + ": empty file, expected a header line naming the columns id,x_mm,y_mm,z_mm,qw,qx,qy,qz");
    if (table.pellets.empty()) throw IoError(path + ": the table has a header but no pellets");
    return table;
}

} // namespace vdbpack
