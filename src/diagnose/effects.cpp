#include "diagnose/effects.h"

#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "diagnose/effects_living.h"
#include "model/force_laws.h"

namespace neckval {
namespace {

constexpr double kDeg = M_PI / 180.0;

const JointLawSpec* lawAt(const ModelSpec& m, const std::string& joint) {
    for (const auto& l : m.laws)
        if (l.joint == joint) return &l;
    return nullptr;
}

bool isElement6(const ModelSpec& m, const std::string& joint) {
    for (const auto& j : m.elements6)
        if (j == joint) return true;
    return false;
}

std::vector<std::string> paramsOf(const ModelSpec& m, const std::vector<std::string>& joints,
                                  bool stiffness) {
    std::vector<std::string> out;
    // A seed 002 6x6 element scales its stiffness and damping together by
    // its level factor A: that factor stands for "the stiffness" here.
    for (const auto& j : joints)
        if (stiffness && isElement6(m, j) && m.params.count(j + ".A")) out.push_back(j + ".A");
    for (const auto& j : joints)
        for (const auto& l : m.laws) {
            if (l.joint != j) continue;
            // Its table's stiffness parameters (all) or damping parameter.
            const ParamRole role = stiffness ? ParamRole::stiffness : ParamRole::damping;
            for (const auto& info : findJointLaw(l.type).params)
                if (info.role == role && m.params.count(j + "." + info.name)) out.push_back(j + "." + info.name);
        }
    return out;
}

// The case's explicit targets when it names them, else by law type.
std::vector<std::string> targetsOf(const CaseSpec& cs, const ModelSpec& m, const std::vector<std::string>& joints,
                                   bool stiffness) {
    const auto& explicitList = stiffness ? cs.diagnosis.stiffness_params : cs.diagnosis.damping_params;
    if (!explicitList.empty()) return explicitList;
    return paramsOf(m, joints, stiffness);
}

double value(const ModelSpec& m, const std::string& p) { return m.params.at(p).scalar(); }

void setTimeFunction(ModelSpec& m, const std::string& p, const TimeFunction& f, const std::string& why) {
    Param& q = m.params.at(p);
    q.of_time = f;
    q.origin = {"derived", why};
}

bool hasComparedAcceleration(const CaseSpec& cs) {
    for (const auto& c : cs.channels)
        if (c.compare && c.quantity == "point_acceleration") return true;
    return false;
}

bool hasLawAt(const EffectContext& c, const std::string& type) {
    // Any law on the joint: a joint may carry two (VDT NP: flexure and slip).
    for (const auto& j : c.joints)
        for (const auto& l : c.base.laws)
            if (l.joint == j && l.type == type) return true;
    return false;
}

// The effect joints with a rotation law that has a damping parameter, and
// the coordinate it acts on (once per joint and coordinate).
std::vector<std::pair<std::string, std::string>> dampedRotationJoints(const EffectContext& c) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& j : c.joints)
        for (const auto& l : c.base.laws) {
            if (l.joint != j || findJointLaw(l.type).coordinate != "rotation") continue;
            // A locked rotation (VDT L7's) has nothing to damp.
            const BodySpec* b = c.base.bodyByJoint(j);
            if (b && std::find(b->locked.begin(), b->locked.end(), "rotation") != b->locked.end()) continue;
            bool damped = false;
            for (const auto& info : findJointLaw(l.type).params) damped |= info.role == ParamRole::damping;
            const std::pair<std::string, std::string> jc{j, l.coordinate};
            if (damped && std::find(out.begin(), out.end(), jc) == out.end()) out.push_back(jc);
        }
    return out;
}

// The effect joints whose (first) law is a nine_parameter law.
std::vector<std::string> nineParameterJoints(const EffectContext& c) {
    std::vector<std::string> out;
    for (const auto& j : c.joints)
        if (const auto* l = lawAt(c.base, j); l && l->type == "nine_parameter") out.push_back(j);
    return out;
}

std::string needsNineParameterLaw(const EffectContext& c) {
    return hasLawAt(c, "nine_parameter") ? "" : "no nine_parameter joint law";
}

std::string upperJoint(const CaseSpec& cs, const ModelSpec& m) {
    if (!cs.diagnosis.upper_joint.empty()) return cs.diagnosis.upper_joint;
    for (const auto& b : m.bodies)
        if (b.name == cs.diagnosis.head_body && (lawAt(m, b.joint_name) || isElement6(m, b.joint_name)))
            return b.joint_name;
    return "";
}
// The base body and the base_rotation pivot in its frame: the base's own
// origin, or the rest origin of a body welded to it. "" if neither.
std::string basePivot(const CaseSpec& cs, const ModelSpec& m, std::vector<double>* pivot) {
    if (!findRestOriginInBase(m, cs.diagnosis.base_rotation_pivot, pivot)) return "";
    return m.bodies.front().name;
}
using Role = EffectParamRole;

EffectParam interval(std::string name, std::string meaning, double lo, double hi) {
    EffectParam p{std::move(name), "ms", std::move(meaning), lo, hi, false};
    p.role = Role::timing;
    p.on_interval = true;
    return p;
}
EffectParam param(std::string name, std::string unit, std::string meaning, double lo, double hi, bool log_scale,
                  double start, double none, Role role) {
    EffectParam p{std::move(name), std::move(unit), std::move(meaning), lo, hi, log_scale, start, none};
    p.role = role;
    return p;
}

void setLaw(ModelSpec& m, const std::string& p, double v, const std::string& why) { m.setParam(p, v, {"derived", why}); }
// A law parameter the base model does not have (an added law's, an optional one): added, not set.
void addLawParam(ModelSpec& m, const std::string& p, double v, const std::string& si_unit, const std::string& why) {
    Param x;
    x.value.push_back(v);
    x.unit = x.si_unit = si_unit;
    x.origin = {"derived", why};
    m.params[p] = x;
}

std::vector<EffectInfo> makeCatalog() {
    std::vector<EffectInfo> cat;
    auto put = [&](EffectInfo e) { cat.push_back(std::move(e)); };
    put({"stiffness_decay", "joint stiffness falls after an onset time", "the neck's stiffness drops during the event, e.g. braced muscles relaxing after impact (seed 000: NPs1 880 -> 1 in-lb/deg after 95 ms)", "a joint law with a stiffness", {interval("t0", "onset of the decay", 0.05, 0.9), param("ratio", "1", "final / initial stiffness", 1e-3, 0.9, true, 0.5, 1.0, Role::size), param("tau", "ms", "time constant of the decay", 1.0, 40.0, true, 10.0, NAN, Role::shape)}, [](const EffectContext& x) { return targetsOf(x.cs, x.base, x.joints, true).empty() ? "no joint law with a stiffness" : ""; }, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             for (const auto& p : targetsOf(x.cs, x.base, x.joints, true)) {
                 TimeFunction f;
                 f.kind = "decay";
                 f.t0 = v.at(0) * 1e-3;
                 f.end_value = value(x.base, p) * v.at(1);
                 f.tau = v.at(2) * 1e-3;
                 setTimeFunction(out.model, p, f, "effect stiffness_decay");
             } }, ""});
    put({"damping_ramp", "joint damping rises linearly up to a time", "the neck's damping grows as it is loaded (seed 000: c 1.5 -> 5.6 lb-s/in up to t0)", "a joint law with non-zero damping", {param("factor", "1", "final / initial damping", 1.1, 10.0, true, 2.0, 1.0, Role::size), interval("t0", "end of the ramp", 0.05, 1.0)}, [](const EffectContext& x) {
             bool positive = false;
             for (const auto& d : targetsOf(x.cs, x.base, x.joints, false)) positive |= value(x.base, d) > 0;
             return positive ? "" : "no joint law with non-zero damping to ramp"; }, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             for (const auto& p : targetsOf(x.cs, x.base, x.joints, false)) {
                 TimeFunction f;
                 f.kind = "ramp";
                 f.end_value = value(x.base, p) * v.at(0);
                 f.t0 = v.at(1) * 1e-3;
                 setTimeFunction(out.model, p, f, "effect damping_ramp");
             } }, ""});
    put({"bilinear_stiffness", "stiffness rises beyond a break angle", "the neck stiffens at large deflection (seed 003 sim 2: 2.5 then 20 N m/deg beyond 40 deg)", "a nine_parameter joint law", {param("ratio", "1", "stiffness beyond the break / below it", 1.5, 20.0, true, 5.0, 1.0, Role::size), param("break", "deg", "break angle", 5.0, 80.0, false, 40.0, NAN, Role::shape)}, needsNineParameterLaw, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             const std::string why = "effect bilinear_stiffness";
             for (const auto& j : nineParameterJoints(x)) {
                 setLaw(out.model, j + ".kl2", value(x.base, j + ".kl1") * v.at(0), why);
                 setLaw(out.model, j + ".ku2", value(x.base, j + ".ku1") * v.at(0), why);
                 setLaw(out.model, j + ".thl_break", v.at(1) * kDeg, why);
                 setLaw(out.model, j + ".thu_break", v.at(1) * kDeg, why);
             }
         },
         ""});
    put({"hysteresis", "unloading below loading", "energy lost in the rubber or tissue: the joint unloads along a lower curve (seed 003 sims 3, 4)", "a nine_parameter joint law", {param("ratio", "1", "unloading / loading stiffness", 0.2, 0.95, false, 0.7, 1.0, Role::size)}, needsNineParameterLaw, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             const std::string why = "effect hysteresis";
             for (const auto& j : nineParameterJoints(x)) {
                 for (const char* n : {"1", "2"})  // ku1, ku2 = ratio x kl1, kl2
                     setLaw(out.model, j + ".ku" + n, value(x.base, j + ".kl" + n) * v.at(0), why);
                 setLaw(out.model, j + ".kh", value(x.base, j + ".kl1") * 8.0, why + ": steep hysteresis slope");
             }
         },
         ""});
    // The smooth form (issue 15 item 4: hysteresis forms beyond one
    // unloading slope): unloading and reloading on a power curve from the
    // last peak to the origin, exponent 1 / ratio (ratio 1: the secant).
    put({"hysteresis_smooth", "smooth unloading below loading (power curve)", "energy lost in the rubber or tissue, with no steep first unloading: the joint unloads and reloads along a curve (|th| / th_peak)^(1 / ratio) below its last peak", "a nine_parameter joint law", {param("ratio", "1", "1 / exponent of the unloading curve", 0.2, 0.95, false, 0.7, 1.0, Role::size)}, needsNineParameterLaw, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             for (const auto& j : nineParameterJoints(x))
                 addLawParam(out.model, j + ".unload_power", 1.0 / v.at(0), "1",
                             "effect hysteresis_smooth: power-curve unloading, exponent 1 / ratio");
         },
         ""});
    put({"quadratic_damping", "damping grows with speed (c2 v|v|)", "velocity-squared damping in the slip joint (seed 000 SPDAMP c2)", "a voigt_slip law", {param("c2", "N s^2/m^2", "quadratic viscous coefficient", 1.0, 1e4, true, NAN, 0.0, Role::size)}, [](const EffectContext& x) { return hasLawAt(x, "voigt_slip") ? "" : "no voigt_slip law (c2 v|v| needs a slip joint)"; }, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             for (const auto& j : x.joints)
                 if (out.model.params.count(j + ".slip_c2"))
                     setLaw(out.model, j + ".slip_c2", v.at(0), "effect quadratic_damping"); }, ""});
    // The rotational form, on every effect joint with a damped rotation law
    // (issue 15: a pin's v|v| damping read as damping_ramp+stiffness_decay
    // when the catalog offered c2 on slip joints only). One c2 for all of
    // them, as the slip form; added as a law beside the joint's own.
    put({"rotational_quadratic_damping", "rotational damping grows with speed (c2 om|om|)", "velocity-squared damping at a pin joint: resistance that grows with the rate of bending (the rotational form of seed 000's SPDAMP c2)", "a rotation joint law with damping", {param("c2", "N m s^2/rad^2", "quadratic viscous coefficient", 1e-3, 1e4, true, NAN, 0.0, Role::size)}, [](const EffectContext& x) { return dampedRotationJoints(x).empty() ? "no rotation joint law with damping" : ""; }, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             for (const auto& [j, coordinate] : dampedRotationJoints(x)) {
                 out.model.laws.push_back({j, "quadratic_rotational_damping", coordinate});
                 addLawParam(out.model, j + ".rot_c2", v.at(0), "N m s^2/rad^2", "effect rotational_quadratic_damping");
             } }, ""});
    put({"added_head_mass", "extra mass on the head (helmet, goggles)", "the head carries mass the model lacks, shifting its centre of gravity", "a head body", {param("mass", "kg", "added mass", 0.05, 2.0, true, 0.5, 0.0, Role::size), param("dx", "mm", "its offset from the head cg along the head's x axis", -50.0, 50.0, false, 0.0, NAN, Role::shape)}, [](const EffectContext& x) {
             bool found = false;
             for (const auto& b : x.base.bodies) found |= b.name == x.cs.diagnosis.head_body;
             return found ? std::string() : "no body named '" + x.cs.diagnosis.head_body + "'"; }, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             const std::string why = "effect added_head_mass";
             ModelSpec& m = out.model;
             const std::string b = x.cs.diagnosis.head_body;
             const double m0 = value(x.base, b + ".mass"), dm = v.at(0), dx = v.at(1) * 1e-3;
             const auto& c0 = x.base.params.at(b + ".com").value;
             const double cx = (m0 * c0[0] + dm * (c0[0] + dx)) / (m0 + dm);
             m.setParam(b + ".mass", m0 + dm, {"derived", why});
             Param& com = m.params.at(b + ".com");
             com.value[0] = cx;
             com.origin = {"derived", why};
             // Parallel axes: the two masses about the new centre, for the axes
             // perpendicular to x (y and z); about x the offset adds nothing.
             const double add = m0 * (c0[0] - cx) * (c0[0] - cx) + dm * (c0[0] + dx - cx) * (c0[0] + dx - cx);
             Param& in = m.params.at(b + ".inertia");
             if (in.value.size() == 1) in.value[0] += add;
             else { in.value[1] += add; in.value[2] += add; }
             in.origin = {"derived", why}; }, ""});
    put({"time_offset", "trigger or sensor timing offset", "the reference's time zero is not the model's (trigger or filter delay)", "any case", {param("dt", "ms", "reference time minus model time", -10.0, 10.0, false, 0.0, 0.0, Role::size)}, [](const EffectContext&) { return std::string(); }, nullptr, [](const EffectContext&, const std::vector<double>& v, EffectedModel& out) { out.time_shift = v.at(0) * 1e-3; }, ""});
    put({"gravity_offset", "a 1 g static reading included or not", "the reference counts gravity differently from the model's accelerometer channels", "a compared point_acceleration channel", {}, [](const EffectContext& x) { return hasComparedAcceleration(x.cs) ? "" : "no compared point_acceleration channel"; }, nullptr, [](const EffectContext&, const std::vector<double>&, EffectedModel& out) {
             for (auto& c : out.channels)
                 if (c.quantity == "point_acceleration")
                     c.measure = c.measure == "accelerometer" ? "kinematic" : "accelerometer"; }, ""});
    put({"axial_compliance", "a missing slip joint along the neck", "the neck shortens axially under load, which a ball-and-socket joint cannot (seed 000: Voigt slip joint)", "[diagnosis] axial_compliance_variant", {}, [](const EffectContext& x) { return x.cs.diagnosis.structural_axial.empty() ? "the case declares no axial_compliance_variant" : ""; }, [](const EffectContext& x, std::string* why) {
             std::vector<EffectParam> p;
             if (x.cs.diagnosis.structural_axial.empty()) return p;
             for (const auto& name : x.cs.diagnosis.structural_free) {
                 const ModelSpec alt = x.cs.modelFor(x.cs.diagnosis.structural_axial);
                 if (!alt.params.count(name)) {
                     *why = "axial_compliance_free names unknown parameter " + name;
                     break;
                 }
                 p.push_back(param(name, "1", "factor on its value in variant " + x.cs.diagnosis.structural_axial, 0.2,
                                   5.0, true, NAN, NAN, Role::shape));
             }
             return p; }, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             out.variant = x.cs.diagnosis.structural_axial;
             ModelSpec& m = out.model;
             m = x.cs.modelFor(out.variant);
             for (size_t i = 0; i < x.cs.diagnosis.structural_free.size(); ++i) {
                 const std::string& p = x.cs.diagnosis.structural_free[i];
                 setLaw(m, p, m.params.at(p).scalar() * v.at(i), "effect axial_compliance");
             } }, "one factor per `axial_compliance_free` parameter (1, 0.2 to 5, log; on the variant's value)"});
    put({"upper_joint_compliance", "the head-neck joint is more compliant than modelled", "the upper joint (C0-C1, occipital condyles) is softer than its data set (seed 002: too little head lag)", "[diagnosis] upper_joint, or a body named head on a joint with a law", {param("factor", "1", "upper joint stiffness / modelled", 0.05, 0.95, true, 0.5, 1.0, Role::size)}, [](const EffectContext& x) {
             const std::string j = upperJoint(x.cs, x.base);
             std::string why;
             if (j.empty() || paramsOf(x.base, {j}, true).empty()) why = "no upper (head) joint with a stiffness";
             for (const auto& b : x.base.bodies)  // a locked joint's law has no effect (VDT: HN locked)
                 if (!j.empty() && b.joint_name == j && !b.locked.empty() && !b.hasRotation() && !b.hasTranslation())
                     why = "the upper joint " + j + " is locked";
             return why; }, nullptr, [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             const std::string j = upperJoint(x.cs, x.base);
             for (const auto& p : paramsOf(x.base, {j}, true))
                 setLaw(out.model, p, value(x.base, p) * v.at(0), "effect upper_joint_compliance"); }, ""});
    put({"base_rotation", "the measured torso (T1) rotation applied to the base",
         "the torso pitched forward during the test (measured on T1), which a base that only translates does not "
         "(seed 002: 'considerable rotation of T1 ... was not taken into account')",
         "[diagnosis] base_rotation (a measured base angular acceleration) and a translational input",
         {},  // a switch: the measured rotation as it is, nothing fitted
         [](const EffectContext& x) {
             if (x.cs.diagnosis.base_rotation_accel.empty()) return "the case declares no [diagnosis] base_rotation";
             if (x.cs.input.kind != "translational") return "needs a translational input (the slide then the pitch)";
             if (basePivot(x.cs, x.base, nullptr).empty()) return "pivot must be the base or a body welded to it";
             return "";
         },
         nullptr,
         [](const EffectContext& x, const std::vector<double>&, EffectedModel& out) {
             const std::string why = "effect base_rotation";
             std::vector<double> pivot;
             const std::string b = basePivot(x.cs, x.base, &pivot);
             Param acc;
             acc.value = {0.0};
             acc.unit = acc.si_unit = "rad/s^2";
             acc.origin = {"derived", why + ": " + x.cs.diagnosis.base_rotation_source};
             acc.of_time = TimeFunction{"piecewise", 0, 0, 1, x.cs.diagnosis.base_rotation_t,
                                        x.cs.diagnosis.base_rotation_accel};
             out.model.params[b + ".rotation_accel_y"] = acc;
             Param pv;
             pv.value = pivot;
             pv.unit = pv.si_unit = "m";
             pv.origin = {"derived", why + ": origin of " + x.cs.diagnosis.base_rotation_pivot + " in " + b + "'s frame"};
             out.model.params[b + ".rotation_pivot"] = pv;
         },
         ""});
    put({"t1_motion", "the measured T1 z translation and rotation added to the x slide",
         "the torso rose or sank and pitched during the test (measured on T1), which a base that only slides along x "
         "does not (seed 002 applies the x slide only and names the T1 rotation it neglects); the case's "
         "[[input.extra]] motions, applied whatever variants they name",
         "[[input.extra]] base motions and a translational input",
         {},  // a switch: the measured motions as they are, nothing fitted
         [](const EffectContext& x) -> std::string {
             if (x.cs.input.extra.empty()) return "the case declares no [[input.extra]] base motion";
             if (x.cs.input.kind != "translational") return "needs a translational input (the slide then the extras)";
             if (x.base.bodies.empty()) return "the model has no base";
             const std::string b = x.base.bodies.front().name;
             for (const char* p : {".translation2_accel", ".rotation_accel_y", ".rotation_accel_axis"})
                 if (x.base.params.count(b + p)) return "the variant already drives the base beyond the x slide";
             for (const auto& e : x.cs.input.extra)
                 if (e.motion != "translation" && !findRestOriginInBase(x.base, e.pivot, nullptr))
                     return "pivot " + e.pivot + " must be the base or a body welded to it";
             return "";
         },
         nullptr,
         [](const EffectContext& x, const std::vector<double>&, EffectedModel& out) {
             // CaseSpec::applyInputExtras (model/spec.cpp) on every extra:
             // the same tables, axis and pivot a variant naming them gets.
             CaseSpec all = x.cs;
             for (auto& e : all.input.extra) {
                 e.variants.clear();
                 e.origin.source = "effect t1_motion: " + e.origin.source;
             }
             all.applyInputExtras(out.model, "");
         },
         ""});
    put({"active_muscles", "the muscles contract: braced before the pulse, a reflex after a delay",
         "a volunteer's neck muscles are pre-activated and contract by reflex after the onset (issue 14; seed 002: "
         "'the muscle elements cannot adequately represent the tensed state of the muscles')",
         "muscles and a [muscle_active] section in the model", getActiveMusclesParams(),
         [](const EffectContext& x) { return findActiveMusclesProblem(x.base); }, nullptr,
         [](const EffectContext&, const std::vector<double>& v, EffectedModel& out) {
             applyActiveMuscles(out.model, v, "effect active_muscles");
         },
         ""});
    put({"upper_joint_nonlinear", "a compliant upper joint that stiffens at the end of its range",
         "the C0-C1 joint has a neutral zone and a sigmoidal moment-rotation curve, not the linear 6x6 element "
         "(seed 002 Discussion)",
         "an upper (head) joint with a 6x6 element", getUpperNonlinearParams(),
         [](const EffectContext& x) { return findUpperNonlinearProblem(x.base, upperJoint(x.cs, x.base)); }, nullptr,
         [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             applyUpperNonlinear(out.model, upperJoint(x.cs, x.base), v, "effect upper_joint_nonlinear");
         },
         ""});
    put({"segment_end_stiffening", "the neck's motion segments stiffen toward the end of their range",
         "each intervertebral joint has a neutral zone and stiffens beyond it (a sigmoidal moment-rotation curve, "
         "seed 002 Discussion), not the linear 6x6 element; a cadaver's neck has no muscle tone to mask it",
         "6x6 elements and [diagnosis] bending_axis", getSegmentStiffeningParams(),
         [](const EffectContext& x) { return findSegmentStiffeningProblem(x.base, x.cs.diagnosis.bending_axis); }, nullptr,
         [](const EffectContext& x, const std::vector<double>& v, EffectedModel& out) {
             applySegmentStiffening(out.model, x.cs.diagnosis.bending_axis, v, "effect segment_end_stiffening");
         },
         ""});
    put({"shear_compliance", "the intervertebral joints are more compliant in shear than modelled",
         "the neck's motion segments slide anteriorly more easily than seed 002's K, whose shear row k11 is from "
         "thoracic segments (seed 002; cervical segments are less stiff, Moroney et al. 1988): the neck line can "
         "lead the head (the NBDL head lag)",
         "6x6 elements", getShearComplianceParams(),
         [](const EffectContext& x) { return findShearComplianceProblem(x.base); }, nullptr,
         [](const EffectContext&, const std::vector<double>& v, EffectedModel& out) {
             applyShearCompliance(out.model, v, "effect shear_compliance");
         },
         ""});
    return cat;
}

}  // namespace

const std::vector<EffectInfo>& getEffectCatalog() {
    static const std::vector<EffectInfo> c = makeCatalog();
    return c;
}

double calcSizeError(const EffectParam& p, double fitted, double hidden) {
    if (std::isnan(p.none)) return NAN;
    return std::abs(fitted - hidden) / std::abs(hidden - p.none);
}

const EffectInfo& findEffect(const std::string& id) {
    static std::map<std::string, EffectInfo> pairs;
    static std::mutex mu;
    if (const auto plus = id.find('+'); plus != std::string::npos) {
        const EffectInfo& a = findEffect(id.substr(0, plus));
        const EffectInfo& b = findEffect(id.substr(plus + 1));
        std::lock_guard<std::mutex> lock(mu);
        auto it = pairs.find(id);
        if (it == pairs.end()) {
            EffectInfo pair;
            pair.id = id;
            pair.title = a.title + ", and " + b.title;
            pair.cause = a.cause + "; and " + b.cause;
            pair.needs = a.needs + "; " + b.needs;
            it = pairs.emplace(id, std::move(pair)).first;
        }
        return it->second;
    }
    for (const auto& e : getEffectCatalog())
        if (e.id == id) return e;
    std::string ids;
    for (const auto& e : getEffectCatalog()) ids += (ids.empty() ? "" : ", ") + e.id;
    throw std::invalid_argument("unknown effect '" + id + "' (effects: " + ids + ")");
}

std::vector<std::string> findEffectJoints(const CaseSpec& cs, const ModelSpec& m) {
    if (!cs.diagnosis.joints.empty()) return cs.diagnosis.joints;
    std::vector<std::string> out;
    std::set<std::string> seen;
    for (const auto& l : m.laws)  // a contact between two bodies (rotational_stop) is no joint
        if (!l.isBodyPair() && seen.insert(l.joint).second) out.push_back(l.joint);
    for (const auto& j : m.elements6)
        if (seen.insert(j).second) out.push_back(j);
    return out;
}

std::vector<EffectParam> findEffectParams(const std::string& id, const CaseSpec& cs, const ModelSpec& base,
                                          std::string* why_not) {
    if (const auto plus = id.find('+'); plus != std::string::npos) {
        // A pair: both effects' parameters, the second's names prefixed.
        std::string wa, wb;
        auto pa = findEffectParams(id.substr(0, plus), cs, base, &wa);
        auto pb = findEffectParams(id.substr(plus + 1), cs, base, &wb);
        for (auto& p : pb) p.name = id.substr(plus + 1) + "." + p.name;
        for (auto& p : pa) p.name = id.substr(0, plus) + "." + p.name;
        pa.insert(pa.end(), pb.begin(), pb.end());
        if (why_not) *why_not = !wa.empty() ? wa : wb;
        return pa;
    }
    const EffectInfo& e = findEffect(id);
    const EffectContext x{cs, base, findEffectJoints(cs, base)};
    std::string why = e.why_not(x);
    std::vector<EffectParam> p = e.params;
    if (e.case_params) p = e.case_params(x, &why);
    // Onsets and ends as fractions of the scoring interval, in ms.
    const double ta = cs.scoring.t_start * 1e3, T = (cs.scoring.t_end - cs.scoring.t_start) * 1e3;
    for (auto& q : p)
        if (q.on_interval) {
            q.lo = ta + q.lo * T;
            q.hi = ta + q.hi * T;
            q.on_interval = false;
        }
    if (why_not) *why_not = why;
    return p;
}

EffectedModel applyEffect(const std::string& id, const std::vector<double>& v, const CaseSpec& cs,
                          const ModelSpec& base) {
    if (const auto plus = id.find('+'); plus != std::string::npos) {
        const std::string a = id.substr(0, plus), b = id.substr(plus + 1);
        const size_t na = findEffectParams(a, cs, base, nullptr).size();
        EffectedModel ea = applyEffect(a, std::vector<double>(v.begin(), v.begin() + static_cast<long>(na)), cs, base);
        CaseSpec cs2 = cs;
        cs2.channels = ea.channels;
        EffectedModel eb = applyEffect(b, std::vector<double>(v.begin() + static_cast<long>(na), v.end()), cs2, ea.model);
        eb.time_shift += ea.time_shift;
        if (eb.variant.empty()) eb.variant = ea.variant;
        return eb;
    }
    const EffectInfo& e = findEffect(id);
    EffectedModel out{base, cs.channels, "", 0};
    e.apply(EffectContext{cs, base, findEffectJoints(cs, base)}, v, out);
    return out;
}

std::string formatEffectTable() {
    auto cell = [](std::string s) {
        for (size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.insert(i, "\\");
        return s;
    };
    auto role = [](const EffectParam& p) {
        switch (p.role) {
            case EffectParamRole::size: return fmt::format("size (none at {:g})", p.none);
            case EffectParamRole::timing: return std::string("timing");
            case EffectParamRole::shape: break;
        }
        return std::string("shape");
    };
    std::ostringstream os;
    os << "| effect | what it models | needs | parameter | unit | meaning | range | start | role |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : getEffectCatalog()) {
        const std::string head = "| `" + e.id + "` | " + cell(e.title) + " | " + cell(e.needs) + " ";
        if (!e.params_doc.empty() || e.params.empty()) {
            os << head << "| " << (e.params_doc.empty() ? "(none: a switch)" : cell(e.params_doc)) << " | | | | | |\n";
            continue;
        }
        for (size_t i = 0; i < e.params.size(); ++i) {
            const EffectParam& p = e.params[i];
            os << (i == 0 ? head : "| | | ") << "| `" << p.name << "` | " << p.unit << " | " << cell(p.meaning) << " | "
               << (p.on_interval ? fmt::format("{:g} to {:g} of the scoring interval", p.lo, p.hi)
                                 : fmt::format("{:g} to {:g}", p.lo, p.hi))
               << (p.log_scale ? ", log" : "") << " | "
               << (std::isnan(p.start) ? std::string("middle") : fmt::format("{:g}", p.start)) << " | " << role(p)
               << " |\n";
        }
    }
    return os.str();
}

std::vector<FreeParamSpec> findFreeParams(const CaseSpec& cs, const ModelSpec& base) {
    if (!cs.diagnosis.free.empty()) return cs.diagnosis.free;
    const auto joints = findEffectJoints(cs, base);
    std::vector<FreeParamSpec> out;
    const auto k = paramsOf(base, joints, true), c = paramsOf(base, joints, false);
    if (!k.empty()) out.push_back({"stiffness_scale", "scale", "1", "1", k, 0.5, 2.0});
    bool cpos = false;
    for (const auto& p : c) cpos |= value(base, p) > 0;
    if (cpos) out.push_back({"damping_scale", "scale", "1", "1", c, 0.5, 2.0});
    return out;
}

void applyFreeParams(ModelSpec& m, const ModelSpec& nominal, const std::vector<FreeParamSpec>& fp,
                     const std::vector<double>& x) {
    for (size_t i = 0; i < fp.size(); ++i)
        for (const auto& p : fp[i].params) {
            const double v = fp[i].mode == "scale" ? nominal.params.at(p).scalar() * x.at(i) : x.at(i);
            Param& q = m.params.at(p);
            const auto tf = q.of_time;
            const double before = q.scalar();
            q.value = {v};
            q.origin = {"derived", "calibrated (" + fp[i].name + ")"};
            // A time-varying parameter keeps its shape, scaled with it.
            if (tf && before != 0) {
                TimeFunction f = *tf;
                f.end_value *= v / before;
                for (double& y : f.values) y *= v / before;
                q.of_time = f;
            }
        }
}

}  // namespace neckval
