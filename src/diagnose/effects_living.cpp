#include "diagnose/effects_living.h"

#include <cmath>

#include "model/force_laws.h"

namespace neckval {
namespace {
constexpr double kDeg = M_PI / 180.0;

EffectParam withRole(EffectParam p, EffectParamRole r) {
    p.role = r;
    return p;
}

Param scalarParam(double si, const std::string& unit, const std::string& why) {
    Param p;
    p.value = {si};
    p.unit = p.si_unit = unit;
    p.origin = {"derived", why};
    return p;
}
// A neutral_zone law on `coordinate` of `joint` (model/force_laws.h): no
// stiffness inside +/- width_deg, k_end (|th| - w)^2 beyond, undamped.
void addNeutralZone(ModelSpec& m, const std::string& joint, const std::string& coordinate, double width_deg, double k_end,
                    const std::string& why) {
    m.laws.push_back({joint, "neutral_zone", coordinate});
    m.params[joint + ".nz_k"] = scalarParam(0, "N m/rad", why);
    m.params[joint + ".nz_width"] = scalarParam(width_deg * kDeg, "rad", why);
    m.params[joint + ".nz_k_end"] = scalarParam(k_end, "N m/rad^2", why);
    m.params[joint + ".nz_c"] = scalarParam(0, "N m s/rad", why);
}
}  // namespace

std::string findActiveMusclesProblem(const ModelSpec& m) {
    if (m.muscles.empty()) return "the model has no muscles";
    if (!m.params.count("muscle.active.enabled")) return "the model has no [muscle_active] section";
    return "";
}

std::vector<EffectParam> getActiveMusclesParams() {
    using R = EffectParamRole;
    return {withRole({"bracing", "1", "excitation before the reflex (pre-activation)", 0.0, 0.6, false, 0.05, 0.0}, R::size),
            withRole({"reflex", "1", "excitation after the reflex", 0.0, 1.0, false, 0.5, 0.0}, R::size),
            withRole({"delay", "ms", "reflex delay after the pulse onset", 0.0, 120.0, false, 62.0}, R::timing)};
}

void applyActiveMuscles(ModelSpec& m, const std::vector<double>& v, const std::string& why) {
    m.setParam("muscle.active.enabled", 1, {"derived", why});
    m.setParam("muscle.active.bracing", v.at(0), {"derived", why});
    m.setParam("muscle.active.reflex", v.at(1), {"derived", why});
    m.setParam("muscle.active.delay", v.at(2) * 1e-3, {"derived", why});
}

std::string findUpperNonlinearProblem(const ModelSpec& m, const std::string& joint) {
    if (joint.empty()) return "no upper (head) joint";
    for (const auto& j : m.elements6)
        if (j == joint) {
            for (const auto& l : m.laws)
                if (l.joint == joint && findJointLaw(l.type).coordinate == "rotation")
                    return "the upper joint " + joint + " already has a rotation law";
            return "";
        }
    return "the upper joint " + joint + " has no 6x6 element";
}

std::vector<EffectParam> getUpperNonlinearParams() {
    // factor >= 0.1: the element stays positive definite (its couplings
    // need k55 A above ~5 N m/rad; 0.1 x 151.8 x 3.11 = 47).
    using R = EffectParamRole;
    return {withRole({"factor", "1", "upper joint element flexion stiffness / modelled", 0.1, 1.0, true, 0.3, 1.0}, R::size),
            withRole({"width", "deg", "half width of the neutral zone", 1.0, 30.0, false, 10.0}, R::shape),
            withRole({"k_end", "N m/rad^2", "quadratic stiffening beyond the neutral zone", 0.0, 2000.0, false, 200.0, 0.0},
                     R::size)};
}

void applyUpperNonlinear(ModelSpec& m, const std::string& joint, const std::vector<double>& v, const std::string& why) {
    for (const char* k : {".k55_pos", ".k55_neg"}) m.setParam(joint + k, m.params.at(joint + k).scalar() * v.at(0), {"derived", why});
    addNeutralZone(m, joint, "", v.at(1), v.at(2), why);
}

std::string findSegmentStiffeningProblem(const ModelSpec& m, const std::string& axis) {
    if (axis.empty()) return "no [diagnosis] bending_axis";
    if (m.elements6.empty()) return "the model has no 6x6 elements";
    // One neutral_zone law per joint: its parameters are keyed by the joint.
    for (const auto& l : m.laws)
        for (const auto& j : m.elements6)
            if (l.joint == j && l.type == "neutral_zone") return "joint " + j + " already has a neutral_zone law";
    return "";
}

std::vector<EffectParam> getSegmentStiffeningParams() {
    // factor >= 0.1 keeps each element positive definite (as
    // upper_joint_nonlinear; k44 couples to t_y through k24 = 450 N/rad:
    // 0.1 x 171.9 x 122e3 > 450^2). k_end per unit A: 1e4 N m/rad^2 gives
    // an A = 2 segment 25 N m at 5 deg past the zone.
    using R = EffectParamRole;
    return {withRole({"factor", "1", "elements' bending stiffness / modelled", 0.1, 1.0, true, 0.6, 1.0}, R::size),
            withRole({"width", "deg", "half width of each segment's neutral zone", 1.0, 15.0, false, 5.0}, R::shape),
            withRole({"k_end", "N m/rad^2", "quadratic stiffening beyond the zone, per unit level factor A", 0.0, 50000.0,
                      false, 5000.0, 0.0},
                     R::size)};
}

void applySegmentStiffening(ModelSpec& m, const std::string& axis, const std::vector<double>& v, const std::string& why) {
    // x: lateral bending (k44 on phi_x); y: flexion (k55 on phi_y); z: axial
    // rotation (k66 on phi_z).
    const std::vector<const char*> ks = axis == "x"   ? std::vector<const char*>{".k44"}
                                        : axis == "z" ? std::vector<const char*>{".k66"}
                                                      : std::vector<const char*>{".k55_pos", ".k55_neg"};
    const std::string coordinate = axis == "x" ? "rotation_x" : axis == "z" ? "rotation_z"
                                                                            : "";
    for (const auto& j : m.elements6) {
        for (const char* k : ks) m.setParam(j + k, m.params.at(j + k).scalar() * v.at(0), {"derived", why});
        addNeutralZone(m, j, coordinate, v.at(1), v.at(2) * m.params.at(j + ".A").scalar(), why);
    }
}

std::string findShearComplianceProblem(const ModelSpec& m) {
    if (m.elements6.empty()) return "the model has no 6x6 elements";
    for (const auto& j : m.elements6)
        if (!m.params.count(j + ".k11_pos") || !m.params.count(j + ".k11_neg"))
            return "the 6x6 element of " + j + " has no k11_pos / k11_neg";
    return "";
}

std::vector<EffectParam> getShearComplianceParams() {
    // 0.1: the positive-definite limit (0.086, header) rounded up; the
    // variant active_shear's bound (cases/nbdl-frontal-15g/case.toml).
    return {withRole({"factor", "1", "elements' anterior-posterior shear stiffness (k11_pos, k11_neg) / modelled", 0.1,
                      1.0, true, 0.3, 1.0},
                     EffectParamRole::size)};
}

void applyShearCompliance(ModelSpec& m, const std::vector<double>& v, const std::string& why) {
    for (const auto& j : m.elements6)
        for (const char* k : {".k11_pos", ".k11_neg"}) m.setParam(j + k, m.params.at(j + k).scalar() * v.at(0), {"derived", why});
}

}  // namespace neckval
