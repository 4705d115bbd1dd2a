#include "io/param_range.h"

#include <cmath>
#include <set>
#include <sstream>

#include "model/force_laws.h"
#include "model/spatial_laws.h"

namespace neckval {

std::string paramRangeProblem(const ModelSpec& m, const std::string& name, const std::vector<double>& v) {
    const auto dot = name.rfind('.');
    if (dot == std::string::npos) return "";
    const std::string owner = name.substr(0, dot), p = name.substr(dot + 1);
    auto all = [&](auto pred) {
        for (double x : v)
            if (!pred(x)) return false;
        return true;
    };
    for (const auto& b : m.bodies)
        if (b.name == owner) {
            if (p == "mass" && !all([](double x) { return x > 0; })) return "must be > 0 kg (mass)";
            if (p == "inertia" && !all([](double x) { return x > 0; })) return "must be > 0 (moments of inertia)";
        }
    for (const auto& l : m.laws) {
        if (l.joint != owner) continue;
        for (const auto& info : lawParamInfo(l.type)) {
            if (info.name != p) continue;
            if (const std::string bad = info.findProblem(v.empty() ? 0 : v.front()); !bad.empty()) return bad;
        }
    }
    for (const auto& j : m.elements6)
        if (j == owner && p.size() == 3 && p[0] == 'd' && !all([](double x) { return x >= 0; }))
            return "must be >= 0 (damping)";
    if (owner == "muscle") {
        if (p == "a" && !all([](double x) { return x > 0; })) return "must be > 0 (strain asymptote)";
        if (p == "cap_fraction" && !all([](double x) { return x > 0 && x < 1; })) return "must lie in (0, 1)";
    }
    if (owner == "muscle.active") {  // model/muscle_hill.h
        if ((p == "enabled" || p == "bracing" || p == "reflex") && !all([](double x) { return x >= 0 && x <= 1; }))
            return "must lie in [0, 1] (" + p + ")";
        if (p == "stretch_gain" && !all([](double x) { return x >= 0; })) return "must be >= 0 (stretch_gain; 0 = off)";
        if (p == "stretch_threshold" && !all([](double x) { return x >= 0; })) return "must be >= 0 (stretch_threshold)";
        if ((p == "stretch_stages" || p == "vestibular_stages") && !all([](double x) { return x >= 1 && x == std::round(x); }))
            return "must be a whole number >= 1 (" + p + ")";
        if ((p == "vestibular_gain" || p == "vestibular_threshold") && !all([](double x) { return x >= 0; }))
            return "must be >= 0 (" + p + (p == "vestibular_gain" ? "; 0 = off)" : ")");
        static const std::set<std::string> kMayBeZero = {"enabled", "bracing", "reflex", "onset", "delay", "stretch_gain",
                                                         "stretch_threshold", "vestibular_gain", "vestibular_threshold"};
        if (!kMayBeZero.count(p) && !all([](double x) { return x > 0; }))
            return "must be > 0 (" + p + ")";
    }
    if (owner.rfind("muscle.", 0) == 0 && p == "area" && !all([](double x) { return x > 0; }))
        return "must be > 0 (muscle area)";
    return "";
}

std::string formatSi(const std::vector<double>& v, const std::string& si_unit) {
    std::ostringstream os;
    if (v.size() != 1) os << "[";
    for (size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
    if (v.size() != 1) os << "]";
    if (!si_unit.empty()) os << " " << si_unit;
    return os.str();
}

}  // namespace neckval
