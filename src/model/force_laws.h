// Joint torque laws: pure functions of joint angle theta [rad], rate
// omega [rad/s] and the law's parameters (SI), so they can be checked
// against closed forms without Simbody and reused by the diagnosis.
//
// Sign convention (all laws): the returned torque tau is RESISTIVE, positive
// when it opposes positive theta. The joint applies -tau to the child body
// about the joint axis (and +tau to the parent).
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace neckval {

// ATB (CVS) flexure joint, seed 001 Table I.
//   tau = k1 th + k2 th|th| + k3 th^3           flexure spring
//       + c om                                   viscous
//       + f sat(om / om_full)                    Coulomb friction, reaching
//                                                full value at om_full
//       + stop(th, om)                           joint stop
//   stop = k_stop (|th| - th_stop) sgn(th) for |th| > th_stop; while
//   unloading (th om < 0) the stop torque is scaled by
//   (1 - E min(1, |om|/om_full)), E the energy dissipation coefficient
//   (0 elastic, 1 all lost). The ramp over om_full regularises the switch
//   at om = 0, which otherwise chatters (the integrator's steps collapse).
// Theory: the ATB joint characteristics of seed 001; the seed does not
// print the ATB formulas, so the form of the Coulomb ramp and of the stop
// (linear spring, E acting on unloading) follows the CVS manual's
// description as far as the seed quotes it and is an assumption.
// Limits: flexure only (a planar test excites no torsion; the seed found the
// torsional coefficients negligible).
struct AtbFlexureParams {
    double k1 = 0, k2 = 0, k3 = 0;            // N m/rad, N m/rad^2, N m/rad^3
    double c = 0;                             // N m s/rad
    double f = 0, om_full = 1;                // N m, rad/s
    double th_stop = 1e9, k_stop = 0, E = 0;  // rad, N m/rad, -
};
double calcAtbFlexureTorque(const AtbFlexureParams& p, double th, double om);
double calcAtbFlexureElasticEnergy(const AtbFlexureParams& p, double th);  // spring + stop (loading)
double calcAtbFlexureElasticTorque(const AtbFlexureParams& p, double th);  // its derivative

// The 9-parameter loading/unloading/hysteresis law of seed 003:
//   loading L(th)   bilinear through the origin, odd: slope kl1 up to
//                   |th| = thl_break, kl2 beyond                    (3)
//   unloading U(th) bilinear, odd, need not pass through the origin:
//                   ku1 (|th| - thu_zero) up to thu_break, ku2 beyond (4)
//   hysteresis kh   slope from the last loading point down to U      (1)
//   viscous c       + c om during loading and unloading              (1)
// Loading (th om >= 0): tau = L(th) + c om. Unloading (th om < 0): the
// torque leaves the last loading point (th_a, L(th_a)) along slope kh until
// it meets U, then follows U: tau = max(L(th_a) - kh (th_a - th), U(th))
// for th > 0 (mirror for th < 0), plus c om. A new loading condition
// returns to L (as the seed describes; this can jump). The anchor th_a is
// history: the caller keeps it (Simbody: an auto-update discrete variable
// set at the end of every loading step).
// Sim1 of seed 003 is kl1 = kl2 = ku1 = ku2, thu_zero = 0, c = 0: elastic.
// Power-curve form (unload_power n > 0; not seed 003's: a smooth unloading
// with no linear slope, issue 15's "hysteresis forms beyond one unloading
// slope"): below the last peak th_a on its side the torque is
// L(th_a) (|th| / |th_a|)^n, on unloading and on reloading alike (no jump),
// L beyond the peak or on the other side; ku1, ku2, thu_*, kh unused. The
// loop it closes dissipates int (L - power curve) per cycle; n = 1 is the
// secant (no loss for a linear L).
struct NineParams {
    double kl1 = 0, kl2 = 0, thl_break = 1e9;                // N m/rad, rad
    double ku1 = 0, ku2 = 0, thu_break = 1e9, thu_zero = 0;  // N m/rad, rad
    double kh = 0;                                           // N m/rad
    double c = 0;                                            // N m s/rad
    double unload_power = 0;                                 // 1, 0: the kh line form
};
struct HysteresisAnchor {
    double th = 0, tau = 0;
};
double calcNineLoading(const NineParams& p, double th);
double calcNineUnloading(const NineParams& p, double th);
double calcNineTorque(const NineParams& p, double th, double om, const HysteresisAnchor& a);
double calcNineElasticEnergy(const NineParams& p, double th);  // integral of L
// The anchor after a step ending at (th, om): moves along while loading.
HysteresisAnchor updateNineAnchor(const NineParams& p, double th, double om,
                                  const HysteresisAnchor& a);

// Rotational spring-damper with an undeformed angle and range-of-motion
// stops (seed 004 Table 4; its eq. n = k (th - th0)):
//   e = th - th0                       deflection from the undeformed angle
//   tau = k e + d om + stop(e)
//   stop = k_stop (e - e_hi) for e > e_hi, k_stop (e - e_lo) for e < e_lo
// with e_lo <= 0 <= e_hi the two ends of the range (asymmetric: flexion
// and extension differ). The stops are stiff elastic end-of-range springs
// (seed 004 gives only the angles; the stiffness is the model's
// assumption), so the law is conservative but for d om.
// Limits: linear inside the range; no hysteresis.
struct SpringDamperParams {
    double k = 0, d = 0, th0 = 0;                // N m/rad, N m s/rad, rad
    double e_lo = -1e9, e_hi = 1e9, k_stop = 0;  // rad, rad, N m/rad
};
double calcSpringDamperTorque(const SpringDamperParams& p, double th, double om);
double calcSpringDamperElasticTorque(const SpringDamperParams& p, double th);
double calcSpringDamperElasticEnergy(const SpringDamperParams& p, double th);

// Voigt spring-damper on a slip (translational) joint, the SPDAMP form of
// ATB used by seed 000 (Appendix B: FS = x (k1 + |x| k2), FD = v (c1 + |v| c2)):
//   F = k1 x + k2 x|x| + c1 v + c2 v|v|
// x the slide from the initial (unloaded) length, v = dx/dt. In files the
// coefficients are slip_k1, slip_k2, slip_c1, slip_c2. Resistive:
// positive F opposes positive x. Acts in tension and compression alike.
// Limits: no stops, no preload (the seed's runs start in free fall, the
// neck unloaded).
struct VoigtParams {
    double k1 = 0, k2 = 0, c1 = 0, c2 = 0;  // N/m, N/m^2, N s/m, N s^2/m^2
};
double calcVoigtForce(const VoigtParams& p, double x, double v);
double calcVoigtElasticForce(const VoigtParams& p, double x);
double calcVoigtElasticEnergy(const VoigtParams& p, double x);

// Linear torsion spring-damper about the pin's zero angle:
//   tau = k th + c om
// the smallest rotational law: a pendulum with it has the closed-form period
// 2 pi sqrt(I / k), which docs/extending.md's inline test model checks.
// Limits: no offset angle, no stops (spring_damper has both).
struct TorsionSpringParams {
    double k = 0, c = 0;  // N m/rad, N m s/rad
};
double calcTorsionSpringTorque(const TorsionSpringParams& p, double th, double om);
double calcTorsionSpringElasticTorque(const TorsionSpringParams& p, double th);
double calcTorsionSpringElasticEnergy(const TorsionSpringParams& p, double th);

// Velocity-squared rotational damping, tau = c2 om|om|: the drag of a
// joint whose resistance grows with its speed (fluid, tissue squeezed at a
// rate), the rotational form of seed 000's SPDAMP c2 v|v|. It has no
// stiffness and stores no energy: added on a joint beside its own law (the
// torques of a joint's laws add), it only dissipates, c2 |om|^3 >= 0.
// Closed form on a free spin: I om' = -c2 om|om| gives
// om(t) = om0 / (1 + c2 om0 t / I) (tests/model).
struct QuadraticRotDampingParams {
    double c2 = 0;  // N m s^2/rad^2
};
double calcQuadraticRotDampingTorque(const QuadraticRotDampingParams& p, double th, double om);

// Neutral zone with end-range stiffening, the sigmoidal shape seed 002's
// Discussion gives for motion segments and the occipito-atlanto-axial
// complex (its refs 29, 33, 34): low resistance about the neutral position,
// then a resistance that grows toward the end of the range:
//   tau = k th + c om                                  |th| <= w
//   tau = k th + k_end sgn(th) (|th| - w)^2 + c om     |th| >  w
// k the neutral-zone stiffness, w its half width, k_end the quadratic
// stiffening beyond it (the torque and its slope are continuous at |th| = w,
// so the integrator meets no kink). In files: nz_k, nz_width, nz_k_end, nz_c.
// On a bushing6 joint it acts on the flexion angle phi_y beside the 6x6
// element (the C0-C1 law of upper_joint_nonlinear). Limits: symmetric
// (flexion and extension alike), elastic (no hysteresis), no failure branch
// (the sigmoid's final softening is injury, outside the model).
struct NeutralZoneParams {
    double k = 0, w = 1, k_end = 0, c = 0;  // N m/rad, rad, N m/rad^2, N m s/rad
};
double calcNeutralZoneTorque(const NeutralZoneParams& p, double th, double om);
double calcNeutralZoneElasticTorque(const NeutralZoneParams& p, double th);
double calcNeutralZoneElasticEnergy(const NeutralZoneParams& p, double th);

// Unilateral rotational stop between two bodies: the lumped contact of the
// chin on the chest, or the end of the flexion range of the neck as a whole
// (ligaments, facets, the soft tissue in front of the spine), acting on the
// rotation th of one body relative to another from rest (model/builder.h:
// the first Bryant angle, order y, z, x, of `body` in `relative_to`'s frame,
// both taken from the model's nominal geometry), with th_c the angle at which
// the contact closes:
//   e = th - th_c
//   tau = max(0, k e (1 + h om))      e > 0 (closed)
//   tau = 0                           e <= 0 (open)
// Hunt-Crossley damping (h [s/rad]): the damping grows with the
// penetration, so the torque is continuous at contact (no jump c om on
// impact) and it never pulls (the max: a unilateral contact lets go).
// Closed forms (tests/model/test_rotational_stop): a free rotor of inertia
// I meeting the elastic stop (h = 0) at om0 penetrates om0 sqrt(I / k),
// stays in contact pi sqrt(I / k) and leaves at -om0; statically, under a
// moment M > 0 the stop deflects e = M / k. The dissipated power is
// (tau - k e) om >= 0. In files: stop_angle, stop_k, stop_h, with
// `body` and `relative_to` naming the two bodies ([[law]] name = "...":
// the parameters are "<name>.stop_angle" ...).
// Limits: one angle (flexion about y; the sagittal NBDL runs), no contact
// geometry (the chin point and chest surface are not modelled: where the
// chin touches depends on the head's translation too, which a point-plane
// contact would see and this law does not), linear in the penetration.
struct RotationalStopParams {
    double th_c = 0, k = 0, h = 0;  // rad, N m/rad, s/rad
};
double calcRotationalStopTorque(const RotationalStopParams& p, double th, double om);
double calcRotationalStopElasticTorque(const RotationalStopParams& p, double th);
double calcRotationalStopElasticEnergy(const RotationalStopParams& p, double th);

// ---- The joint-law table ---------------------------------------------
// One entry per law: what the loader validates, the builder applies, the
// diagnosis scales and docs/case-format.md lists. Adding a law is one entry
// in jointLawTable() (force_laws.cpp), its functions above and a test.

// A parameter's admissible range (checked at load and on every --set).
enum class ParamBound { non_negative,
                        positive,
                        unit_interval,
                        non_positive,
                        any };
// What a parameter is to the diagnosis: the stiffness effects scale every
// `stiffness` parameter, the damping effects the one `damping` parameter.
enum class ParamRole { none,
                       stiffness,
                       damping };

struct LawParamInfo {
    std::string name, si_unit, meaning;  // name as in case and model files
    bool required = false;               // in a model file's [[law]]
    double default_value = 0;            // when absent (not required)
    ParamBound bound = ParamBound::non_negative;
    ParamRole role = ParamRole::none;
    bool mayBeNegative() const { return bound == ParamBound::any || bound == ParamBound::non_positive; }
    // "" if x lies in the bound, else e.g. "must be > 0 (joint stop angle)".
    std::string findProblem(double x) const;
};

// A law's parameter values in its table's order (absent ones at their
// default). The functions below take them so; the table binds each name to
// the field of the law's parameter struct, so nothing matches by position.
using LawValues = std::vector<double>;

struct JointLawInfo {
    std::string type;  // as in [[law]] type
    // "rotation" (torque about a pin), "translation" (force along a slide) or
    // "relative_rotation" (a torque between two bodies that need not share a
    // joint, on the rotation of one relative to the other: [[law]] name,
    // body and relative_to instead of joint).
    std::string coordinate;
    std::string summary, source;
    std::vector<LawParamInfo> params;
    bool has_history = false;  // keeps a hysteresis anchor (a discrete state variable)
    // The resistive torque (force); `a` the anchor (laws with history).
    std::function<double(const LawValues&, double th, double om, const HysteresisAnchor& a)> torque;
    // The anchor after a step ending at (th, om) (laws with history only).
    std::function<HysteresisAnchor(const LawValues&, double th, double om, const HysteresisAnchor& a)> update_history;
    // The elastic (loading) energy and its derivative, for the energy balance.
    std::function<double(const LawValues&, double th)> elastic_energy, elastic_torque;
    size_t findParamIndex(const std::string& name) const;  // throws if the law has none
};

const std::vector<JointLawInfo>& getJointLawTable();
const JointLawInfo& findJointLaw(const std::string& type);  // throws invalid_argument, naming the known types
inline const std::vector<LawParamInfo>& lawParamInfo(const std::string& type) { return findJointLaw(type).params; }
// The table as markdown, for docs/case-format.md (tests/model/test_law_table checks the docs).
std::string formatJointLawTable();

}  // namespace neckval
