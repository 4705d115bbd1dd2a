// The fields of a TOML file read with their place, for the case and model
// files (io/spec_io) and the parameter-set files (io/param_set). Every
// problem is a SpecError "<file>:<line>: <table>.<key>: <what was found>;
// expected <what>", at the key's line, or its table's when the key is
// missing. Internal to neckval_io (toml++ is its private dependency).
#pragma once
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "io/spec_io.h"

namespace neckval {

// The file parsed; SpecError "<path>: file not found<not_found>" or
// "<path>:<line>: TOML syntax error: ...".
toml::table parseTomlFile(const std::string& path, const std::string& not_found = "");

// A table together with its file and dotted place ("variant.sim1.law").
class TomlTable {
public:
    TomlTable(const toml::table& t, std::string file, std::string where)
        : t_(t), file_(std::move(file)), where_(std::move(where)) {}

    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    std::string qualified(const std::string& key) const;
    // The key's line (the table's when the key is absent or empty).
    int line(const std::string& key = "") const;
    // Any other key: "unknown key; expected one of: ...".
    void allowOnly(const std::set<std::string>& keys) const;
    bool has(const std::string& key) const { return t_.contains(key); }
    const toml::node* get(const std::string& key) const { return t_.get(key); }

    std::string str(const std::string& key, bool required = true, std::string def = "") const;
    double num(const std::string& key, bool required = true, double def = 0) const;  // finite
    bool boolean(const std::string& key, bool def) const;
    TomlTable sub(const std::string& key, bool required = true) const;
    // [[key]]: its tables (absent and not required: none). An empty array
    // is an error unless allow_empty.
    std::vector<TomlTable> arrayOfTables(const std::string& key, bool required, bool allow_empty = false) const;
    // Finite numbers: an array, or with scalar_allowed also a single number.
    std::vector<double> numbers(const std::string& key, bool scalar_allowed = true) const;
    // An array of strings (absent: empty).
    std::vector<std::string> strings(const std::string& key) const;
    std::vector<std::string> keys() const;
    const std::string& file() const { return file_; }
    const std::string& where() const { return where_; }

private:
    const toml::table& t_;
    std::string file_, where_;
};

}  // namespace neckval
