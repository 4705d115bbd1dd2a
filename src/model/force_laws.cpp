#include "model/force_laws.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace neckval {
namespace {
double sgn(double x) { return (x > 0) - (x < 0); }

// Odd bilinear curve through (x0, 0): slope s1 up to xb, s2 beyond (x >= 0).
double bilinear(double x, double s1, double s2, double xb, double x0) {
    return x <= xb ? s1 * (x - x0) : s1 * (xb - x0) + s2 * (x - xb);
}
}  // namespace

double calcAtbFlexureTorque(const AtbFlexureParams& p, double th, double om) {
    const double a = std::abs(th);
    double tau = p.k1 * th + p.k2 * th * a + p.k3 * th * th * th;
    tau += p.c * om;
    tau += p.f * std::clamp(om / p.om_full, -1.0, 1.0);
    if (a > p.th_stop) {
        double stop = p.k_stop * (a - p.th_stop) * sgn(th);
        // Unloading loses the fraction E, reached over |om| < om_full (the
        // same regularisation as the friction): a switch exactly at om = 0
        // makes the joint chatter at the stop with ever smaller steps.
        if (th * om < 0) stop *= 1.0 - p.E * std::min(1.0, std::abs(om) / p.om_full);
        tau += stop;
    }
    return tau;
}

double calcAtbFlexureElasticEnergy(const AtbFlexureParams& p, double th) {
    const double a = std::abs(th);
    double e = 0.5 * p.k1 * a * a + p.k2 * a * a * a / 3.0 + 0.25 * p.k3 * a * a * a * a;
    if (a > p.th_stop) e += 0.5 * p.k_stop * (a - p.th_stop) * (a - p.th_stop);
    return e;
}

double calcAtbFlexureElasticTorque(const AtbFlexureParams& p, double th) {
    const double a = std::abs(th);
    double tau = p.k1 * th + p.k2 * th * a + p.k3 * th * th * th;
    if (a > p.th_stop) tau += p.k_stop * (a - p.th_stop) * sgn(th);
    return tau;
}

double calcNineLoading(const NineParams& p, double th) {
    return sgn(th) * bilinear(std::abs(th), p.kl1, p.kl2, p.thl_break, 0.0);
}

double calcNineUnloading(const NineParams& p, double th) {
    return sgn(th) * bilinear(std::abs(th), p.ku1, p.ku2, p.thu_break, p.thu_zero);
}

namespace {
// The power form's loading branch: beyond the last peak on its side, or on the other side.
bool onNinePowerLoading(double th, const HysteresisAnchor& an) {
    return sgn(an.th) != sgn(th) || std::abs(th) >= std::abs(an.th);
}
}  // namespace

double calcNineTorque(const NineParams& p, double th, double om, const HysteresisAnchor& an) {
    double elastic;
    if (p.unload_power > 0) {
        elastic = onNinePowerLoading(th, an) ? calcNineLoading(p, th)
                                             : an.tau * std::pow(std::abs(th) / std::abs(an.th), p.unload_power);
    } else if (th * om >= 0) {
        elastic = calcNineLoading(p, th);
    } else if (sgn(an.th) != sgn(th)) {
        // Unloading without a loading point on this side (e.g. released
        // from a deflected start): follow the unloading curve, but never
        // beyond the loading curve.
        const double u = calcNineUnloading(p, th), l = calcNineLoading(p, th);
        elastic = th > 0 ? std::min(u, l) : std::max(u, l);
    } else {
        const double hyst = an.tau - p.kh * (an.th - th);
        const double u = calcNineUnloading(p, th);
        elastic = th > 0 ? std::max(hyst, u) : std::min(hyst, u);
        // The hysteresis line starts on L and may not climb above it.
        const double l = calcNineLoading(p, th);
        elastic = th > 0 ? std::min(elastic, l) : std::max(elastic, l);
    }
    return elastic + p.c * om;
}

double calcNineElasticEnergy(const NineParams& p, double th) {
    const double a = std::abs(th);
    if (a <= p.thl_break) return 0.5 * p.kl1 * a * a;
    const double d = a - p.thl_break;
    return 0.5 * p.kl1 * p.thl_break * p.thl_break + p.kl1 * p.thl_break * d + 0.5 * p.kl2 * d * d;
}

HysteresisAnchor updateNineAnchor(const NineParams& p, double th, double om,
                                  const HysteresisAnchor& a) {
    if (p.unload_power > 0) return onNinePowerLoading(th, a) ? HysteresisAnchor{th, calcNineLoading(p, th)} : a;
    if (th * om >= 0) return {th, calcNineLoading(p, th)};
    return a;
}

namespace {
double stopExcess(const SpringDamperParams& p, double e) {
    if (e > p.e_hi) return e - p.e_hi;
    if (e < p.e_lo) return e - p.e_lo;
    return 0;
}
}  // namespace

double calcSpringDamperElasticTorque(const SpringDamperParams& p, double th) {
    const double e = th - p.th0;
    return p.k * e + p.k_stop * stopExcess(p, e);
}

double calcSpringDamperTorque(const SpringDamperParams& p, double th, double om) {
    return calcSpringDamperElasticTorque(p, th) + p.d * om;
}

double calcSpringDamperElasticEnergy(const SpringDamperParams& p, double th) {
    const double e = th - p.th0, x = stopExcess(p, e);
    return 0.5 * p.k * e * e + 0.5 * p.k_stop * x * x;
}

double calcVoigtElasticForce(const VoigtParams& p, double x) {
    return x * (p.k1 + std::abs(x) * p.k2);
}

double calcVoigtForce(const VoigtParams& p, double x, double v) {
    return calcVoigtElasticForce(p, x) + v * (p.c1 + std::abs(v) * p.c2);
}

double calcVoigtElasticEnergy(const VoigtParams& p, double x) {
    const double a = std::abs(x);
    return 0.5 * p.k1 * a * a + p.k2 * a * a * a / 3.0;
}

double calcTorsionSpringElasticTorque(const TorsionSpringParams& p, double th) { return p.k * th; }

double calcTorsionSpringTorque(const TorsionSpringParams& p, double th, double om) {
    return calcTorsionSpringElasticTorque(p, th) + p.c * om;
}

double calcTorsionSpringElasticEnergy(const TorsionSpringParams& p, double th) { return 0.5 * p.k * th * th; }

double calcQuadraticRotDampingTorque(const QuadraticRotDampingParams& p, double, double om) {
    return p.c2 * om * std::abs(om);
}

double calcNeutralZoneElasticTorque(const NeutralZoneParams& p, double th) {
    const double e = std::max(0.0, std::abs(th) - p.w);
    return p.k * th + p.k_end * sgn(th) * e * e;
}

double calcNeutralZoneTorque(const NeutralZoneParams& p, double th, double om) {
    return calcNeutralZoneElasticTorque(p, th) + p.c * om;
}

double calcNeutralZoneElasticEnergy(const NeutralZoneParams& p, double th) {
    const double e = std::max(0.0, std::abs(th) - p.w);
    return 0.5 * p.k * th * th + p.k_end * e * e * e / 3.0;
}

double calcRotationalStopElasticTorque(const RotationalStopParams& p, double th) {
    return th > p.th_c ? p.k * (th - p.th_c) : 0.0;
}

double calcRotationalStopTorque(const RotationalStopParams& p, double th, double om) {
    const double e = th - p.th_c;
    if (!(e > 0)) return 0.0;
    return std::max(0.0, p.k * e * (1.0 + p.h * om));
}

double calcRotationalStopElasticEnergy(const RotationalStopParams& p, double th) {
    const double e = std::max(0.0, th - p.th_c);
    return 0.5 * p.k * e * e;
}

std::string LawParamInfo::findProblem(double x) const {
    switch (bound) {
        case ParamBound::positive:
            if (!(x > 0)) return "must be > 0 (" + meaning + ")";
            break;
        case ParamBound::unit_interval:
            if (!(x >= 0 && x <= 1)) return "must lie in [0, 1] (" + meaning + ")";
            break;
        case ParamBound::non_positive:
            if (x > 0) return "must be <= 0 (" + meaning + ")";
            break;
        case ParamBound::non_negative:
            if (x < 0) return "must be >= 0 (" + meaning + ")";
            break;
        case ParamBound::any: break;
    }
    return "";
}

size_t JointLawInfo::findParamIndex(const std::string& name) const {
    for (size_t i = 0; i < params.size(); ++i)
        if (params[i].name == name) return i;
    throw std::invalid_argument("joint law " + type + " has no parameter '" + name + "'");
}

namespace {

// One parameter bound to the field of the law's struct P that holds it; its
// default is that field's value in a default P.
template <class P>
struct Field {
    double P::*member;
    const char *name, *si_unit, *meaning;
    bool required;
    ParamBound bound = ParamBound::non_negative;
    ParamRole role = ParamRole::none;
};

using Bd = ParamBound;
using Ro = ParamRole;

template <class P>
struct LawBuilder {
    JointLawInfo info;
    std::vector<double P::*> members;

    LawBuilder(const char* type, const char* coordinate, const char* summary, const char* source,
               const std::vector<Field<P>>& fields) {
        info.type = type;
        info.coordinate = coordinate;
        info.summary = summary;
        info.source = source;
        const P defaults{};
        for (const auto& f : fields) {
            info.params.push_back({f.name, f.si_unit, f.meaning, f.required, defaults.*f.member, f.bound, f.role});
            members.push_back(f.member);
        }
    }
    std::function<P(const LawValues&)> unpacker() const {
        return [m = members](const LawValues& v) {
            P p;
            for (size_t i = 0; i < m.size(); ++i) p.*m[i] = v.at(i);
            return p;
        };
    }
    // A law without history: torque(p, th, om), elastic energy and torque.
    JointLawInfo make(double (*torque)(const P&, double, double), double (*energy)(const P&, double),
                      double (*elastic)(const P&, double)) {
        const auto u = unpacker();
        info.torque = [u, torque](const LawValues& v, double th, double om, const HysteresisAnchor&) {
            return torque(u(v), th, om);
        };
        info.elastic_energy = [u, energy](const LawValues& v, double th) { return energy(u(v), th); };
        info.elastic_torque = [u, elastic](const LawValues& v, double th) { return elastic(u(v), th); };
        return info;
    }
};

std::vector<JointLawInfo> makeJointLawTable() {
    std::vector<JointLawInfo> t;
    t.push_back(LawBuilder<AtbFlexureParams>(
                    "atb_flexure", "rotation", "ATB (CVS) flexure joint: cubic spring, viscous, Coulomb, joint stop",
                    "seed 001",
                    {{&AtbFlexureParams::k1, "k1", "N m/rad", "linear flexure spring coefficient", true, Bd::non_negative, Ro::stiffness},
                     {&AtbFlexureParams::k2, "k2", "N m/rad^2", "quadratic flexure spring coefficient", false, Bd::non_negative, Ro::stiffness},
                     {&AtbFlexureParams::k3, "k3", "N m/rad^3", "cubic flexure spring coefficient", false, Bd::non_negative, Ro::stiffness},
                     {&AtbFlexureParams::c, "c", "N m s/rad", "viscous coefficient", true, Bd::non_negative, Ro::damping},
                     {&AtbFlexureParams::f, "f", "N m", "Coulomb friction coefficient", false},
                     {&AtbFlexureParams::om_full, "om_full", "rad/s", "full-friction angular velocity", false, Bd::positive},
                     {&AtbFlexureParams::th_stop, "th_stop", "rad", "joint stop angle", false, Bd::positive},
                     {&AtbFlexureParams::k_stop, "k_stop", "N m/rad", "joint stop stiffness beyond the stop", false},
                     {&AtbFlexureParams::E, "E", "1", "energy dissipation coefficient (stop unloading)", false, Bd::unit_interval}})
                    .make(calcAtbFlexureTorque, calcAtbFlexureElasticEnergy, calcAtbFlexureElasticTorque));

    LawBuilder<NineParams> nine(
        "nine_parameter", "rotation", "bilinear loading and unloading curves with a hysteresis slope, viscous",
        "seed 003",
        {{&NineParams::kl1, "kl1", "N m/rad", "loading slope up to the break", true, Bd::non_negative, Ro::stiffness},
         {&NineParams::kl2, "kl2", "N m/rad", "loading slope beyond the break", true, Bd::non_negative, Ro::stiffness},
         {&NineParams::thl_break, "thl_break", "rad", "loading break angle", true, Bd::positive},
         {&NineParams::ku1, "ku1", "N m/rad", "unloading slope up to the break", true, Bd::non_negative, Ro::stiffness},
         {&NineParams::ku2, "ku2", "N m/rad", "unloading slope beyond the break", true, Bd::non_negative, Ro::stiffness},
         {&NineParams::thu_break, "thu_break", "rad", "unloading break angle", true, Bd::positive},
         {&NineParams::thu_zero, "thu_zero", "rad", "angle where the unloading curve has zero torque", true, Bd::any},
         {&NineParams::kh, "kh", "N m/rad", "hysteresis slope from loading to unloading", true, Bd::non_negative, Ro::stiffness},
         {&NineParams::c, "c", "N m s/rad", "viscous damping", true, Bd::non_negative, Ro::damping},
         {&NineParams::unload_power, "unload_power", "1",
          "exponent of the power-curve unloading below the last peak (0: the kh line form)", false, Bd::non_negative}});
    {
        const auto u = nine.unpacker();
        JointLawInfo& n = nine.info;
        n.has_history = true;
        n.torque = [u](const LawValues& v, double th, double om, const HysteresisAnchor& a) {
            return calcNineTorque(u(v), th, om, a);
        };
        n.update_history = [u](const LawValues& v, double th, double om, const HysteresisAnchor& a) {
            return updateNineAnchor(u(v), th, om, a);
        };
        n.elastic_energy = [u](const LawValues& v, double th) { return calcNineElasticEnergy(u(v), th); };
        n.elastic_torque = [u](const LawValues& v, double th) { return calcNineLoading(u(v), th); };
        t.push_back(n);
    }

    t.push_back(LawBuilder<SpringDamperParams>(
                    "spring_damper", "rotation", "rotational spring-damper about an undeformed angle, range-of-motion stops",
                    "seed 004",
                    {{&SpringDamperParams::k, "k", "N m/rad", "rotational stiffness", true, Bd::non_negative, Ro::stiffness},
                     {&SpringDamperParams::d, "d", "N m s/rad", "rotational damping", true, Bd::non_negative, Ro::damping},
                     {&SpringDamperParams::th0, "th0", "rad",
                      "undeformed angle (the pin angle at which the spring is relaxed)", true, Bd::any},
                     {&SpringDamperParams::e_lo, "e_lo", "rad", "lower end of the range, as deflection from th0 (<= 0)",
                      false, Bd::non_positive},
                     {&SpringDamperParams::e_hi, "e_hi", "rad", "upper end of the range, as deflection from th0 (>= 0)", false},
                     {&SpringDamperParams::k_stop, "k_stop", "N m/rad", "stiffness of the end-of-range stops", false}})
                    .make(calcSpringDamperTorque, calcSpringDamperElasticEnergy, calcSpringDamperElasticTorque));

    // "slip_" keeps them apart from a flexure law's k1, k2 on the same joint.
    t.push_back(LawBuilder<VoigtParams>(
                    "voigt_slip", "translation", "Voigt spring-damper along a slip joint (ATB SPDAMP)", "seed 000",
                    {{&VoigtParams::k1, "slip_k1", "N/m", "linear spring coefficient", true, Bd::non_negative, Ro::stiffness},
                     {&VoigtParams::k2, "slip_k2", "N/m^2", "quadratic spring coefficient (k2 x|x|)", false,
                      Bd::non_negative, Ro::stiffness},
                     {&VoigtParams::c1, "slip_c1", "N s/m", "linear viscous coefficient", true, Bd::non_negative, Ro::damping},
                     {&VoigtParams::c2, "slip_c2", "N s^2/m^2", "quadratic viscous coefficient (c2 v|v|)", false}})
                    .make(calcVoigtForce, calcVoigtElasticEnergy, calcVoigtElasticForce));

    t.push_back(LawBuilder<TorsionSpringParams>(
                    "linear_torsion_spring", "rotation", "linear torsion spring-damper about the zero angle",
                    "textbook",
                    {{&TorsionSpringParams::k, "torsion_k", "N m/rad", "torsional stiffness", true, Bd::non_negative,
                      Ro::stiffness},
                     {&TorsionSpringParams::c, "torsion_c", "N m s/rad", "torsional damping", false, Bd::non_negative,
                      Ro::damping}})
                    .make(calcTorsionSpringTorque, calcTorsionSpringElasticEnergy, calcTorsionSpringElasticTorque));

    t.push_back(LawBuilder<QuadraticRotDampingParams>(
                    "quadratic_rotational_damping", "rotation",
                    "velocity-squared damping c2 om|om|, no stiffness (added beside a joint's own law)", "seed 000 SPDAMP c2, rotational",
                    {{&QuadraticRotDampingParams::c2, "rot_c2", "N m s^2/rad^2", "quadratic viscous coefficient (c2 om|om|)", true,
                      Bd::non_negative, Ro::damping}})
                    .make(
                        calcQuadraticRotDampingTorque, [](const QuadraticRotDampingParams&, double) { return 0.0; },
                        [](const QuadraticRotDampingParams&, double) { return 0.0; }));

    t.push_back(LawBuilder<NeutralZoneParams>(
                    "neutral_zone", "rotation",
                    "neutral zone then quadratic end-range stiffening, viscous (a bushing6 joint: its flexion angle)",
                    "seed 002 Discussion",
                    {{&NeutralZoneParams::k, "nz_k", "N m/rad", "stiffness inside the neutral zone", true, Bd::non_negative,
                      Ro::stiffness},
                     {&NeutralZoneParams::w, "nz_width", "rad", "half width of the neutral zone", true, Bd::positive},
                     {&NeutralZoneParams::k_end, "nz_k_end", "N m/rad^2", "quadratic stiffening beyond the neutral zone",
                      true, Bd::non_negative, Ro::stiffness},
                     {&NeutralZoneParams::c, "nz_c", "N m s/rad", "viscous damping", false, Bd::non_negative, Ro::damping}})
                    .make(calcNeutralZoneTorque, calcNeutralZoneElasticEnergy, calcNeutralZoneElasticTorque));

    // Roles none: the diagnosis' stiffness and damping effects act on the
    // neck's joints; a contact is not one (its own effect sets it).
    t.push_back(LawBuilder<RotationalStopParams>(
                    "rotational_stop", "relative_rotation",
                    "unilateral rotational stop between two bodies, Hunt-Crossley damped (chin-chest contact, end of the flexion range)",
                    "textbook; Hunt & Crossley 1975",
                    {{&RotationalStopParams::th_c, "stop_angle", "rad",
                      "rotation of body relative to relative_to (from rest) at which the contact closes", true, Bd::any},
                     {&RotationalStopParams::k, "stop_k", "N m/rad", "contact stiffness beyond the stop angle", true},
                     {&RotationalStopParams::h, "stop_h", "s/rad", "Hunt-Crossley damping: tau = k e (1 + h om)", false}})
                    .make(calcRotationalStopTorque, calcRotationalStopElasticEnergy, calcRotationalStopElasticTorque));
    return t;
}

const char* boundText(ParamBound b) {
    switch (b) {
        case ParamBound::positive: return "> 0";
        case ParamBound::unit_interval: return "0..1";
        case ParamBound::non_positive: return "<= 0";
        case ParamBound::non_negative: return ">= 0";
        case ParamBound::any: return "any";
    }
    return "";
}

}  // namespace

const std::vector<JointLawInfo>& getJointLawTable() {
    static const std::vector<JointLawInfo> t = makeJointLawTable();
    return t;
}

const JointLawInfo& findJointLaw(const std::string& type) {
    std::string known;
    for (const auto& l : getJointLawTable()) {
        if (l.type == type) return l;
        known += (known.empty() ? "" : ", ") + l.type;
    }
    throw std::invalid_argument("unknown joint law type '" + type + "' (known: " + known + ")");
}

std::string formatJointLawTable() {
    // A '|' inside a cell would end it.
    auto cell = [](std::string s) {
        for (size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.insert(i, "\\");
        return s;
    };
    std::ostringstream os;
    os << "| type | coordinate | what it models | parameter | SI unit | meaning | required | default | range | role |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& l : getJointLawTable())
        for (size_t i = 0; i < l.params.size(); ++i) {
            const LawParamInfo& p = l.params[i];
            if (i == 0) os << "| `" << l.type << "` | " << l.coordinate << " | " << l.summary << " (" << l.source << ") ";
            else os << "| | | ";
            os << "| `" << p.name << "` | " << p.si_unit << " | " << cell(p.meaning) << " | " << (p.required ? "yes" : "no")
               << " | " << (p.required ? std::string("") : fmt::format("{:g}", p.default_value)) << " | "
               << boundText(p.bound) << " | "
               << (p.role == ParamRole::stiffness ? "stiffness" : p.role == ParamRole::damping ? "damping"
                                                                                               : "")
               << " |\n";
        }
    return os.str();
}

}  // namespace neckval
