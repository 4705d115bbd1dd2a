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
    if (variant_name.empty()) {
        applyInputExtras(m, variant_name);
        return m;
    }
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
        BodySpec* b;
        std::string what;
        coordinate(jc, b, what);
        if (!has(b->locked, what)) b->locked.push_back(what);
    }
    for (const auto& jc : v.unlock) {
        BodySpec* b;
        std::string what;
        coordinate(jc, b, what);
        b->locked.erase(std::remove(b->locked.begin(), b->locked.end(), what), b->locked.end());
    }
    for (const auto& l : v.laws) m.laws.push_back(l);
    for (const auto& [name, p] : v.law_params) m.params[name] = p;
    for (const auto& [name, p] : v.set) {
        if (!m.params.count(name))
            throw std::invalid_argument(path + ": variant '" + variant_name +
                                        "' sets unknown parameter '" + name + "'");
        m.params[name] = p;
    }
    applyInputExtras(m, variant_name);
    return m;
}

bool findRestOriginInBase(const ModelSpec& m, const std::string& body, std::vector<double>* p) {
    if (m.bodies.empty()) return false;
    const BodySpec& base = m.bodies.front();
    std::vector<double> o = {0, 0, 0};
    if (body != base.name) {
        const BodySpec* b = nullptr;
        for (const auto& x : m.bodies)
            if (x.name == body) b = &x;
        if (!b || b->parent != base.name || b->joint != "weld") return false;
        const auto& pc = m.params.at(body + ".p_child").value;
        if (pc[0] != 0 || pc[1] != 0 || pc[2] != 0) return false;  // would need its rest rotation
        o = m.params.at(body + ".p_parent").value;
    }
    if (p) *p = o;
    return true;
}

// [[input.extra]] as the base's time tables (model/builder.h): a second
// slide <base>.translation2_accel along <base>.translation2_axis, a pitch
// <base>.rotation_accel_y (or <base>.rotation_accel_axis about the lab
// <base>.rotation_axis) about <base>.rotation_pivot (base frame).
void CaseSpec::applyInputExtras(ModelSpec& m, const std::string& variant_name) const {
    if (m.bodies.empty()) return;
    const std::string base = m.bodies.front().name;
    const auto table = [](const InputExtraSpec& x, const std::string& unit, const std::string& what) {
        Param p;
        p.value = {0.0};
        p.unit = p.si_unit = unit;
        p.origin = x.origin;
        p.origin.source = what + " from " + x.file + ", column " + x.column + ": " + x.origin.source;
        p.of_time = TimeFunction{"piecewise", 0, 0, 1, x.t, x.accel};
        return p;
    };
    const auto vec = [](const std::vector<double>& v, const std::string& why) {
        Param p;
        p.value = v;
        p.unit = p.si_unit = "m";
        p.origin = {"derived", why};
        return p;
    };
    if (!input.held_body.empty()) {
        Param h;
        h.value = {1.0};
        h.unit = h.si_unit = "1";
        h.origin = input.held_origin;
        m.params[input.held_body + ".held"] = h;
    }
    bool turned = false;
    for (const auto& x : input.extra) {
        if (!x.appliesTo(variant_name)) continue;
        if (x.motion == "translation") {
            m.params[base + ".translation2_accel"] = table(x, "m/s^2", "measured base translation");
            Param ax = vec(x.axis, "[[input.extra]] axis");
            ax.unit = ax.si_unit = "1";
            m.params[base + ".translation2_axis"] = ax;
        } else {
            std::vector<double> pivot;
            if (!findRestOriginInBase(m, x.pivot, &pivot))
                throw std::invalid_argument(path + ": [[input.extra]] pivot '" + x.pivot +
                                            "' is not the base or a body welded to it at its own origin");
            if (turned)
                throw std::invalid_argument(path + ": variant '" + variant_name +
                                            "' has two [[input.extra]] rotations; at most one turns the base");
            turned = true;
            m.params[base + (x.motion == "rotation" ? ".rotation_accel_axis" : ".rotation_accel_y")] =
                table(x, "rad/s^2", "measured base rotation");
            if (x.motion == "rotation") {
                Param ax = vec(x.axis, "[[input.extra]] axis");
                ax.unit = ax.si_unit = "1";
                m.params[base + ".rotation_axis"] = ax;
            }
            m.params[base + ".rotation_pivot"] = vec(pivot, "rest origin of " + x.pivot + " in " + base + "'s frame");
        }
    }
}

}  // namespace neckval
