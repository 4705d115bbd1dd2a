#include "model/spec.h"

#include "model/suggest.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "signal/resample.h"

namespace neckval {

double Param::at(double t) const {
    const double v0 = scalar();
    if (!of_time || of_time->kind == "constant") return v0;
    const TimeFunction& f = *of_time;
    if (f.kind == "ramp") {
        if (t >= f.t0) return f.end_value;
        return v0 + (f.end_value - v0) * std::max(0.0, t) / f.t0;
    }
    if (f.kind == "decay") {
        if (t <= f.t0) return v0;
        return f.end_value + (v0 - f.end_value) * std::exp(-(t - f.t0) / f.tau);
    }
    if (f.kind == "piecewise") return interpLinearAt(f.times, f.values, t);
    throw std::logic_error("unknown time function kind '" + f.kind + "'");
}

namespace {
bool has(const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
}
}  // namespace

bool BodySpec::hasRotation() const {
    return (joint == "pin" || joint == "pin_slider") && !has(locked, "rotation");
}
bool BodySpec::hasTranslation() const {
    return (joint == "slider" || joint == "pin_slider") && !has(locked, "translation");
}

const BodySpec& ModelSpec::body(const std::string& name) const {
    for (const auto& b : bodies)
        if (b.name == name) return b;
    throw std::invalid_argument(path + ": no body named '" + name + "'");
}

const BodySpec* ModelSpec::bodyByJoint(const std::string& joint_name) const {
    for (const auto& b : bodies)
        if (b.joint_name == joint_name) return &b;
    return nullptr;
}

void ModelSpec::setParam(const std::string& name, double value_si, const Provenance& why) {
    auto it = params.find(name);
    if (it == params.end()) {
        std::string known;
        for (const auto& [k, p] : params)
            if (p.value.size() == 1) known += (known.empty() ? "" : " ") + k;
        throw std::invalid_argument(path + ": no parameter '" + name +
                                    "' to set (scalar parameters: " + known + ")");
    }
    if (it->second.value.size() != 1)
        throw std::invalid_argument(path + ": parameter '" + name +
                                    "' is a vector; set it in the model file");
    it->second.value = {value_si};
    it->second.origin = why;
    it->second.of_time.reset();
}

const VariantSpec& CaseSpec::variant(const std::string& name) const {
    for (const auto& v : variants)
        if (v.name == name) return v;
    std::string known;
    std::vector<std::string> names;
    for (const auto& v : variants) {
        known += (known.empty() ? "" : ", ") + v.name;
        names.push_back(v.name);
    }
    throw std::invalid_argument(path + ": no variant '" + name + "'" + describeNearestNames(name, names) +
                                " (variants: " + known + ")");
}

ModelSpec CaseSpec::modelFor(const std::string& variant_name) const {
    ModelSpec m = model;
    if (variant_name.empty()) return m;
    const VariantSpec& v = variant(variant_name);
    auto coordinate = [&](const std::string& jc, BodySpec*& b, std::string& what) {
        const auto dot = jc.rfind('.');
        what = dot == std::string::npos ? "" : jc.substr(dot + 1);
        b = nullptr;
        for (auto& x : m.bodies)
            if (dot != std::string::npos && x.joint_name == jc.substr(0, dot)) b = &x;
        if (!b || (what != "rotation" && what != "translation"))
            throw std::invalid_argument(path + ": variant '" + variant_name + "': '" + jc +
                                        "' is not JOINT.rotation or JOINT.translation of a joint");
    };
    for (const auto& jc : v.lock) {
        BodySpec* b; std::string what;
        coordinate(jc, b, what);
        if (!has(b->locked, what)) b->locked.push_back(what);
    }
    for (const auto& jc : v.unlock) {
        BodySpec* b; std::string what;
        coordinate(jc, b, what);
        b->locked.erase(std::remove(b->locked.begin(), b->locked.end(), what), b->locked.end());
    }
    for (const auto& [name, p] : v.set) {
        if (!m.params.count(name))
            throw std::invalid_argument(path + ": variant '" + variant_name +
                                        "' sets unknown parameter '" + name + "'");
        m.params[name] = p;
    }
    return m;
}

}  // namespace neckval
