#include "io/csv.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "io/atomic_file.h"

namespace neckval {
namespace {

std::string trim(const std::string& s) {
    size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
    return s.substr(b, e - b);
}

std::vector<std::string> splitComma(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : line) {
        if (c == ',') {
            out.push_back(trim(cur));
            cur.clear();
        } else {
            cur += c;
        }
    }
    out.push_back(trim(cur));
    return out;
}

}  // namespace

bool CsvTable::has(const std::string& name) const {
    for (const auto& c : columns)
        if (c.name == name) return true;
    return false;
}

const CsvColumn& CsvTable::column(const std::string& name) const {
    for (const auto& c : columns)
        if (c.name == name) return c;
    std::string names;
    for (const auto& c : columns) names += (names.empty() ? "" : ", ") + c.name;
    throw CsvError(path + ": no column '" + name + "' (columns: " + names + ")");
}

CsvTable readCsv(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw CsvError(path + ": file not found (expected a CSV time series)");
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxCsvBytes)
        throw CsvError(path + ": file is " + std::to_string(size) +
                       " bytes, above the limit of " + std::to_string(kMaxCsvBytes) +
                       " bytes for one time series");
    std::ifstream in(path);
    if (!in) throw CsvError(path + ": cannot open for reading");

    CsvTable table;
    table.path = path;
    std::string line;
    int lineNo = 0;
    bool haveHeader = false;
    while (std::getline(in, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::string t = trim(line);
        if (t.empty()) continue;
        if (t[0] == '#') {
            if (!haveHeader) table.comments.push_back(trim(t.substr(1)));
            continue;
        }
        const auto cells = splitComma(t);
        const std::string where = path + ":" + std::to_string(lineNo);
        if (!haveHeader) {
            std::set<std::string> seen;
            for (size_t i = 0; i < cells.size(); ++i) {
                const auto& c = cells[i];
                const auto lb = c.find('['), rb = c.rfind(']');
                if (lb == std::string::npos || rb == std::string::npos || rb < lb)
                    throw CsvError(where + ": header column " + std::to_string(i + 1) + " '" + c +
                                   "' has no unit; expected 'name [unit]'");
                CsvColumn col;
                col.name = trim(c.substr(0, lb));
                if (col.name.empty())
                    throw CsvError(where + ": header column " + std::to_string(i + 1) +
                                   " has an empty name");
                if (!seen.insert(col.name).second)
                    throw CsvError(where + ": column name '" + col.name + "' appears twice");
                try {
                    col.unit = parseUnit(c.substr(lb + 1, rb - lb - 1));
                    if (i == 0) col.unit = parseUnitExpecting(col.unit.text, "s");
                } catch (const std::invalid_argument& e) {
                    throw CsvError(where + ": column '" + col.name + "': " + e.what());
                }
                table.columns.push_back(std::move(col));
            }
            haveHeader = true;
            continue;
        }
        if (cells.size() != table.columns.size())
            throw CsvError(where + ": row has " + std::to_string(cells.size()) +
                           " fields, the header has " + std::to_string(table.columns.size()));
        for (size_t i = 0; i < cells.size(); ++i) {
            const char* s = cells[i].c_str();
            char* end = nullptr;
            errno = 0;
            const double v = std::strtod(s, &end);
            if (cells[i].empty() || end == s || *end != '\0')
                throw CsvError(where + ": column '" + table.columns[i].name + "': '" + cells[i] +
                               "' is not a number");
            if (!std::isfinite(v))
                throw CsvError(where + ": column '" + table.columns[i].name + "': value '" +
                               cells[i] + "' is not finite (NaN or infinity)");
            table.columns[i].values.push_back(v * table.columns[i].unit.to_si);
        }
        const auto& tv = table.columns[0].values;
        if (tv.size() >= 2 && !(tv[tv.size() - 1] > tv[tv.size() - 2]))
            throw CsvError(where + ": time " + cells[0] + " does not increase (previous row " +
                           std::to_string(tv[tv.size() - 2] / table.columns[0].unit.to_si) +
                           "); time must be strictly increasing");
    }
    if (!haveHeader) throw CsvError(path + ": empty file (expected a 'name [unit]' header row)");
    if (table.columns[0].values.empty())
        throw CsvError(path + ": header only, no data rows");
    if (table.columns[0].values.size() < 2)
        throw CsvError(path + ": only one data row; a time series needs at least two");
    return table;
}

void writeCsvAtomic(const std::string& path, const std::vector<std::string>& comments,
                    const std::vector<CsvOutColumn>& columns) {
    std::ostringstream os;
    for (const auto& c : comments) os << "# " << c << '\n';
    std::vector<double> scale;
    for (size_t i = 0; i < columns.size(); ++i) {
        os << (i ? "," : "") << columns[i].name << " [" << columns[i].unit << "]";
        scale.push_back(1.0 / parseUnit(columns[i].unit).to_si);
    }
    os << '\n';
    const size_t n = columns.empty() ? 0 : columns[0].values->size();
    for (size_t r = 0; r < n; ++r) {
        for (size_t i = 0; i < columns.size(); ++i)
            os << (i ? "," : "") << fmt::format("{:.9g}", (*columns[i].values)[r] * scale[i]);
        os << '\n';
    }
    writeFileAtomic(path, os.str());
}

}  // namespace neckval
