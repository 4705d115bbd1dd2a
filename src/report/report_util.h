// Helpers the report's files share (report.cpp, plots.cpp, result_json.cpp):
// display units, JSON numbers, names. Internal to neckval_report.
#pragma once
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/units.h"
#include "model/spec.h"
#include "pipeline/run_case.h"

namespace neckval::report_detail {

using nlohmann::json;

inline double toDisplay(double si, const std::string& unit) { return si / parseUnit(unit).to_si; }

inline json provenanceJson(const Provenance& p) { return {{"kind", p.kind}, {"source", p.source}}; }

// Rounds to 9 significant digits so that the JSON is stable to the last
// bit of floating-point noise a different thread count could not produce
// anyway, and reads cleanly.
inline double r9(double v) {
    if (!std::isfinite(v)) return v;
    return std::strtod(fmt::format("{:.9g}", v).c_str(), nullptr);
}

inline json num(double v) { return std::isfinite(v) ? json(r9(v)) : json(nullptr); }

inline std::string safeName(const std::string& s) { return s.empty() ? "default" : s; }

// Is `variant` the case's default ([case] default_variant; none when unset)?
inline bool isDefaultVariant(const CaseSpec& cs, const std::string& variant) {
    return !cs.default_variant.empty() && variant == cs.default_variant;
}

// A variant's name as plain text (terminal summary, plot legends), the
// default marked as the pages mark it.
inline std::string variantLabel(const CaseSpec& cs, const std::string& variant) {
    return safeName(variant) + (isDefaultVariant(cs, variant) ? " (default)" : "");
}

// The order the pages and the all-variants plots list a case's variants in:
// the default first, then the others in the run's order (case.toml's
// variants sorted by name, as the TOML reader's tables are, or the order
// given to --variant).
inline std::vector<const VariantResult*> variantsDefaultFirst(const CaseResult& r) {
    std::vector<const VariantResult*> out;
    for (const auto& v : r.variants)
        if (isDefaultVariant(r.spec, v.variant)) out.push_back(&v);
    for (const auto& v : r.variants)
        if (!isDefaultVariant(r.spec, v.variant)) out.push_back(&v);
    return out;
}

inline const ChannelSpec& channelOf(const CaseSpec& cs, const std::string& name) {
    for (const auto& c : cs.channels)
        if (c.name == name) return c;
    throw std::logic_error("no channel " + name);
}

inline std::string gnuplotEscape(std::string s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out;
}

}  // namespace neckval::report_detail
