#include "io/toml_fields.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace neckval {
namespace {

const char* typeName(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string: return "string";
        case toml::node_type::integer: return "integer";
        case toml::node_type::floating_point: return "number";
        case toml::node_type::boolean: return "boolean";
        case toml::node_type::array: return "array";
        case toml::node_type::table: return "table";
        default: return "date or time";
    }
}

}  // namespace

toml::table parseTomlFile(const std::string& path, const std::string& not_found) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw SpecError(path + ": file not found" + not_found);
    try {
        return toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        std::ostringstream os;
        os << path << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
        throw SpecError(os.str());
    }
}

void TomlTable::fail(const std::string& key, const std::string& what) const {
    throw SpecError(file_ + ":" + std::to_string(line(key)) + ": " + qualified(key) + ": " + what);
}

std::string TomlTable::qualified(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

int TomlTable::line(const std::string& key) const {
    const toml::node* n = key.empty() ? nullptr : t_.get(key);
    return static_cast<int>(n ? n->source().begin.line : t_.source().begin.line);
}

void TomlTable::allowOnly(const std::set<std::string>& keys) const {
    for (auto&& [k, v] : t_) {
        if (!keys.count(std::string(k.str()))) {
            std::string list;
            for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a;
            fail(std::string(k.str()), "unknown key; expected one of: " + list);
        }
    }
}

std::string TomlTable::str(const std::string& key, bool required, std::string def) const {
    const toml::node* n = t_.get(key);
    if (!n) {
        if (required) fail(key, "missing; expected a string");
        return def;
    }
    if (!n->is_string()) fail(key, std::string("is a ") + typeName(*n) + "; expected a string");
    return std::string(*n->value<std::string>());
}

double TomlTable::num(const std::string& key, bool required, double def) const {
    const toml::node* n = t_.get(key);
    if (!n) {
        if (required) fail(key, "missing; expected a number");
        return def;
    }
    if (!n->is_number()) fail(key, std::string("is a ") + typeName(*n) + "; expected a number");
    const double v = *n->value<double>();
    if (!std::isfinite(v)) fail(key, "is not finite; expected a finite number");
    return v;
}

bool TomlTable::boolean(const std::string& key, bool def) const {
    const toml::node* n = t_.get(key);
    if (!n) return def;
    if (!n->is_boolean()) fail(key, std::string("is a ") + typeName(*n) + "; expected true or false");
    return *n->value<bool>();
}

TomlTable TomlTable::sub(const std::string& key, bool required) const {
    const toml::node* n = t_.get(key);
    if (!n) {
        if (required) fail(key, "missing; expected a table");
        static const toml::table empty;
        return TomlTable(empty, file_, qualified(key));
    }
    if (!n->is_table()) fail(key, std::string("is a ") + typeName(*n) + "; expected a table");
    return TomlTable(*n->as_table(), file_, qualified(key));
}

std::vector<TomlTable> TomlTable::arrayOfTables(const std::string& key, bool required, bool allow_empty) const {
    std::vector<TomlTable> out;
    const toml::node* n = t_.get(key);
    if (!n) {
        if (required) fail(key, "missing; expected an array of tables [[" + key + "]]");
        return out;
    }
    const bool empty = n->is_array() && n->as_array()->empty();
    if (!n->is_array_of_tables() && !(allow_empty && empty)) fail(key, "expected an array of tables [[" + key + "]]");
    int i = 0;
    for (auto&& e : *n->as_array())
        out.emplace_back(*e.as_table(), file_, qualified(key) + "[" + std::to_string(i++) + "]");
    return out;
}

std::vector<double> TomlTable::numbers(const std::string& key, bool scalar_allowed) const {
    const toml::node* n = t_.get(key);
    const std::string expected = scalar_allowed ? "a number or an array of numbers" : "an array of numbers";
    std::vector<double> out;
    if (n && n->is_number() && scalar_allowed) {
        out.push_back(*n->value<double>());
    } else if (n && n->is_array()) {
        for (auto&& e : *n->as_array()) {
            if (!e.is_number()) fail(key, "array holds a non-number; expected numbers");
            out.push_back(*e.value<double>());
        }
    } else {
        fail(key, n ? std::string("is a ") + typeName(*n) + "; expected " + expected : "missing; expected " + expected);
    }
    for (double v : out)
        if (!std::isfinite(v)) fail(key, "holds a non-finite value (nan or inf)");
    return out;
}

std::vector<std::string> TomlTable::strings(const std::string& key) const {
    std::vector<std::string> out;
    const toml::node* n = t_.get(key);
    if (!n) return out;
    if (!n->is_array()) fail(key, std::string("is a ") + typeName(*n) + "; expected an array of strings");
    for (auto&& e : *n->as_array()) {
        if (!e.is_string()) fail(key, "array holds a non-string; expected strings");
        out.emplace_back(*e.value<std::string>());
    }
    return out;
}

std::vector<std::string> TomlTable::keys() const {
    std::vector<std::string> out;
    for (auto&& [k, v] : t_) out.emplace_back(k.str());
    return out;
}

}  // namespace neckval
