#include "truth/nbdl_truth.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "truth/model_read.h"
#include "truth/util.h"

namespace neckval::truth {
namespace {

constexpr double kStandardG = 9.80665;  // the "[g]" of a CSV column (SI definition)

struct V2 {
    double x = 0, z = 0;
};
V2 operator+(V2 a, V2 b) { return {a.x + b.x, a.z + b.z}; }
V2 operator-(V2 a, V2 b) { return {a.x - b.x, a.z - b.z}; }
V2 operator*(double k, V2 a) { return {k * a.x, k * a.z}; }
double dot(V2 a, V2 b) { return a.x * b.x + a.z * b.z; }
// R(th) d: a body's (x, z) in the lab; perp(e) = dR/dth d for e = R d.
V2 rot(double th, V2 d) { return {std::cos(th) * d.x + std::sin(th) * d.z, -std::sin(th) * d.x + std::cos(th) * d.z}; }
V2 rotT(double th, V2 d) { return rot(-th, d); }
V2 perp(V2 e) { return {e.z, -e.x}; }
// The pitch moment (about +y) of a force f at arm r: r_z f_x - r_x f_z.
double cross(V2 r, V2 f) { return r.z * f.x - r.x * f.z; }

double scalarOf(const ModelSpec& m, const std::string& name, double fallback = NAN) {
    return readScalar(m, name, "nbdl truth", fallback);
}
const std::vector<double>& vecOf(const ModelSpec& m, const std::string& name) { return readVector(m, name, "nbdl truth", 3); }
V2 planar(const std::vector<double>& v) { return {v[0], v[2]}; }

struct Particle {
    double m, J;  // kg, central Iyy [kg m^2]
    V2 d;         // in the body frame
};
struct Body {
    std::string name;
    bool moving = false;
    int parent = -1;  // index in bodies, -1 ground
    V2 s;             // p_parent (x, z) in the parent frame
    double rest = 0;  // rest_angle_y
    V2 o0;            // rest origin (lab)
    double th0 = 0;   // rest pitch (lab)
    std::vector<Particle> ps;
    int slot = -1;  // first state index (moving)
};
// One 6x6 element, sagittal part (t_x, t_z, phi_y).
struct Element {
    std::string joint;
    int child = -1, parent = -1;
    double A = 1;
    double k11p, k11n, k33p, k33n, k55p, k55n, k13, k15, k35, d11, d33, d55;
};
struct Muscle {
    int o = -1, i = -1;
    double oy = 0, iy = 0;  // lateral offsets (constant in a sagittal motion)
    V2 po, pi;              // in the bodies' frames
    double area = 0, L0 = 0;
};
// The active_muscles mechanism: Hill's contractile element on every muscle
// line, its constants (read from the model's [muscle_active] numbers) and
// the excitation's timing; the equations are written in evaluate() and
// below, not taken from model/muscle_hill.
struct Hill {
    double sigmaMax = 0, gamma = 0, vMax = 0, Af = 0, Flen = 0;  // Pa, 1, 1/s, 1, 1 (all from the model)
    double tauAct = 0, tauDeact = 0;                             // s (from the model)
    double bracing = 0, reflex = 0, onset = 0, delay = 0;        // 1, 1, s (the model's onset), s
    double reflexTime() const { return onset + delay; }
    // The neural excitation: bracing before the reflex, the reflex level from onset + delay on, in [0, 1].
    double excitation(double t) const { return std::clamp(t < reflexTime() ? bracing : reflex, 0.0, 1.0); }
};

struct Setup {
    std::string id;
    const Mechanism* mech = nullptr;
    std::vector<Body> bodies;
    std::vector<Element> elements;
    std::vector<Muscle> muscles;
    double muscleK = 0, muscleA = 0.7, cap = 0.95;
    V2 gravity;
    int head = -1, t1 = -1;
    V2 headCg;       // the head's own cg (the sensor), head frame
    int upper = -1;  // index of the head's element (C0C1)
    int c7t1 = -1;
    int nState = 0;
    // Indices in the state: the work integrals (base input, dissipation,
    // explicit dU/dt, contractile work) and the first muscle activation.
    int iWin = -1, iWd = -1, iWx = -1, iWm = -1, iAct = -1;
    bool active = false;  // active_muscles
    Hill hill;
    bool baseRot = false;
    bool baseLift = false;  // t1_motion: the base also moves along lab z
    // Mechanism sizes (SI).
    double friction = 0, omega0 = 0.5;  // N m, rad/s
    int stopLevel = -1;
    double stopAngle = 0, stopK = 0;                 // rad, N m/rad
    double chinAngle = 0, chinK = 0;                 // rad (head pitch relative to T1 from rest), N m/rad
    bool zone = false;                               // upper_joint_nonlinear: C0-C1's neutral zone
    double zoneWidth = 0, zoneKEnd = 0;              // rad, N m/rad^2
    double A_factor(double t, double* dfdt) const {  // stiffness_decay's factor on every A at t
        if (dfdt) *dfdt = 0;
        if (id != "stiffness_decay") return 1.0;
        const double t0 = mech->param("t0") * 1e-3, r = mech->param("ratio"), tau = mech->param("tau") * 1e-3;
        if (t <= t0) return 1.0;
        const double e = std::exp(-(t - t0) / tau);
        if (dfdt) *dfdt = -(1 - r) * e / tau;
        return r + (1 - r) * e;
    }
};

int indexOf(const Setup& S, const std::string& name) {
    for (size_t k = 0; k < S.bodies.size(); ++k)
        if (S.bodies[k].name == name) return static_cast<int>(k);
    throw std::invalid_argument("nbdl truth: no body '" + name + "'");
}

Setup makeSetup(const ModelSpec& m, const Mechanism& mech) {
    Setup S;
    S.id = mech.id;
    S.mech = &mech;
    const auto& gv = vecOf(m, "gravity");
    if (std::abs(gv[1]) > 0) throw std::invalid_argument("nbdl truth: gravity must lie in the sagittal plane");
    S.gravity = planar(gv);
    if (m.bodies.empty() || m.bodies[0].joint != "slider") throw std::invalid_argument("nbdl truth: the base must be a slider");
    const auto& ax = vecOf(m, m.bodies[0].name + ".axis");
    if (std::abs(ax[0] - 1) > 1e-12 || std::abs(ax[1]) > 0 || std::abs(ax[2]) > 0)
        throw std::invalid_argument("nbdl truth: the base must slide along lab x");
    for (const auto& b : m.bodies) {
        Body B;
        B.name = b.name;
        B.moving = b.joint == "bushing6";
        if (!B.moving && b.joint != "weld" && b.joint != "slider")
            throw std::invalid_argument("nbdl truth: joint kind '" + b.joint + "' of " + b.name + " is not derived here");
        if (b.joint == "weld" && S.bodies.empty()) throw std::invalid_argument("nbdl truth: a weld needs a parent body");
        B.parent = b.parent == "ground" ? -1 : indexOf(S, b.parent);
        if (B.parent >= 0 && S.bodies[B.parent].moving && !B.moving)
            throw std::invalid_argument("nbdl truth: a prescribed body on a moving one is not derived here");
        B.s = planar(vecOf(m, b.name + ".p_parent"));
        const auto& pc = vecOf(m, b.name + ".p_child");
        if (std::abs(pc[0]) + std::abs(pc[1]) + std::abs(pc[2]) > 0)
            throw std::invalid_argument("nbdl truth: p_child off the body origin is not derived here (" + b.name + ")");
        B.rest = scalarOf(m, b.name + ".rest_angle_y", 0);
        if (B.parent < 0) {
            B.o0 = B.s;
            B.th0 = B.rest;
        } else {
            const Body& P = S.bodies[B.parent];
            B.o0 = P.o0 + rot(P.th0, B.s);
            B.th0 = P.th0 + B.rest;
        }
        const auto& in = vecOf(m, b.name + ".inertia");
        B.ps.push_back({scalarOf(m, b.name + ".mass"), in[1], planar(vecOf(m, b.name + ".com"))});
        S.bodies.push_back(B);
    }
    for (auto& B : S.bodies)
        if (B.moving) B.slot = S.nState, S.nState += 6;
    S.head = indexOf(S, "head");
    S.t1 = indexOf(S, "T1");
    S.headCg = S.bodies[S.head].ps[0].d;
    for (const auto& j : m.elements6) {
        Element e;
        e.joint = j;
        const BodySpec* b = m.bodyByJoint(j);
        e.child = indexOf(S, b->name);
        e.parent = S.bodies[e.child].parent;
        auto v = [&](const char* n) { return scalarOf(m, j + "." + n); };
        e.A = v("A");
        e.k11p = v("k11_pos"), e.k11n = v("k11_neg"), e.k33p = v("k33_pos"), e.k33n = v("k33_neg");
        e.k55p = v("k55_pos"), e.k55n = v("k55_neg");
        e.k13 = v("k13"), e.k15 = v("k15"), e.k35 = v("k35");
        e.d11 = v("d11"), e.d33 = v("d33"), e.d55 = v("d55");
        if (e.child == S.head) S.upper = static_cast<int>(S.elements.size());
        if (e.parent == S.t1) S.c7t1 = static_cast<int>(S.elements.size());
        S.elements.push_back(e);
    }
    if (S.upper < 0 || S.c7t1 < 0) throw std::invalid_argument("nbdl truth: no element on the head or on T1");
    S.muscleK = scalarOf(m, "muscle.k", 0);
    S.muscleA = scalarOf(m, "muscle.a", 0.7);
    S.cap = scalarOf(m, "muscle.cap_fraction", 0.95);
    if (m.params.count("muscle.active.enabled") && scalarOf(m, "muscle.active.enabled") > 0.5)
        throw std::invalid_argument(
            "nbdl truth: the model's own [muscle_active] is not read as switched on (the passive baseline; the "
            "mechanism active_muscles switches them on)");
    for (const auto& ms : m.muscles) {
        Muscle mu;
        mu.o = indexOf(S, ms.origin_body);
        mu.i = indexOf(S, ms.insertion_body);
        const auto& po = vecOf(m, "muscle." + ms.name + ".origin");
        const auto& pi = vecOf(m, "muscle." + ms.name + ".insertion");
        mu.po = planar(po), mu.pi = planar(pi);
        mu.oy = po[1], mu.iy = pi[1];
        mu.area = scalarOf(m, "muscle." + ms.name + ".area");
        const V2 d = (S.bodies[mu.i].o0 + rot(S.bodies[mu.i].th0, mu.pi)) - (S.bodies[mu.o].o0 + rot(S.bodies[mu.o].th0, mu.po));
        mu.L0 = std::sqrt(d.x * d.x + d.z * d.z + (mu.iy - mu.oy) * (mu.iy - mu.oy));
        S.muscles.push_back(mu);
    }
    // The mechanism.
    const std::string& id = mech.id;
    if (id == "scales") {
        for (auto& e : S.elements) e.A *= mech.param("joint_stiffness");
        S.muscleK *= mech.param("muscle_stiffness");
    } else if (id == "upper_joint_compliance") {
        S.elements[S.upper].A *= mech.param("factor");  // the level factor: stiffness and damping of C0-C1
    } else if (id == "upper_joint_nonlinear") {
        // A compliant upper joint that stiffens at the end of its range
        // (seed 002's Discussion, its refs 29, 33, 34: low resistance about
        // the neutral position, then a resistance growing toward the end):
        // C0-C1's own flexion stiffness (k55, both signs) times the factor,
        // and beside the element a moment k_end sgn(phi) (|phi| - w)^2 on
        // its flexion angle beyond the half width w (zero inside; torque and
        // slope continuous at w), elastic, undamped, not scaled by A.
        Element& e = S.elements[S.upper];
        e.k55p *= mech.param("factor");
        e.k55n *= mech.param("factor");
        S.zone = true;
        S.zoneWidth = mech.param("width") * M_PI / 180;
        S.zoneKEnd = mech.param("k_end");
    } else if (id == "shear_compliance") {
        // Every motion segment slides more easily along its own x (the
        // anterior-posterior shear): k11 of both signs times the factor at
        // every level; couplings, damping and A as written.
        for (auto& e : S.elements) {
            e.k11p *= mech.param("factor");
            e.k11n *= mech.param("factor");
        }
    } else if (id == "added_head_mass") {
        Body& H = S.bodies[S.head];
        H.ps.push_back({mech.param("mass"), 0.0, H.ps[0].d + V2{mech.param("dx") * 1e-3, 0}});
    } else if (id == "base_rotation") {
        S.baseRot = true;
    } else if (id == "t1_motion") {
        S.baseRot = true;
        S.baseLift = true;
    } else if (id == "active_muscles") {
        // A volunteer's muscles contract (issue 14): on every muscle line,
        // beside its passive tension, a contractile tension
        //   F_a = a f_L(L / L0) f_V(v) sigma_max area
        // (Hill-type, rigid tendon, no pennation; L_opt = L0, the line's
        // length at the rest pose), a the muscle's activation, an ODE state
        // driven by the excitation u(t) = bracing before onset + delay and
        // the reflex level after. The constants are the model's
        // [muscle_active] numbers (Thelen 2003's shape factors and time
        // constants, Rajagopal 2016's sigma_max, the pulse onset); the
        // bracing, reflex level and delay are the mechanism's.
        if (S.muscles.empty()) throw std::invalid_argument("nbdl truth: active_muscles needs muscles");
        S.active = true;
        auto act = [&](const char* k) { return scalarOf(m, std::string("muscle.active.") + k); };
        S.hill.sigmaMax = act("sigma_max");
        S.hill.gamma = act("gamma");
        S.hill.vMax = act("v_max");
        S.hill.Af = act("Af");
        S.hill.Flen = act("Flen");
        S.hill.tauAct = act("tau_act");
        S.hill.tauDeact = act("tau_deact");
        S.hill.onset = act("onset");
        S.hill.bracing = mech.param("bracing");
        S.hill.reflex = mech.param("reflex");
        S.hill.delay = mech.param("delay") * 1e-3;
    } else if (id == "coulomb_friction") {
        S.friction = mech.param("moment");
    } else if (id == "chin_contact") {
        S.chinAngle = mech.param("angle") * M_PI / 180;
        S.chinK = mech.param("k");
    } else if (id == "flexion_stop") {
        S.stopLevel = static_cast<int>(std::lround(mech.param("level")));
        if (S.stopLevel < 0 || S.stopLevel >= static_cast<int>(S.elements.size()))
            throw std::invalid_argument("nbdl truth: flexion_stop level out of range");
        S.stopAngle = mech.param("angle") * M_PI / 180;
        S.stopK = mech.param("k");
    } else if (id != "none" && id != "stiffness_decay" && id != "time_offset" && id != "gravity_offset") {
        throw std::invalid_argument("unknown NBDL truth mechanism '" + id + "'");
    }
    if (S.active) S.iAct = S.nState, S.nState += static_cast<int>(S.muscles.size());
    S.iWin = S.nState, S.iWd = S.nState + 1, S.iWx = S.nState + 2, S.iWm = S.nState + 3;
    S.nState += 4;
    return S;
}

// Hill's contractile element, written from its definitions.
// Force-length: the Gaussian of Thelen (2003) on l = L / L_opt.
double hillForceLength(const Hill& h, double l) { return std::exp(-(l - 1) * (l - 1) / h.gamma); }
// Force-velocity on the normalised lengthening rate v (dL/dt over the
// activation-scaled maximum speed (0.25 + 0.75 a) v_max L_opt, Thelen 2003).
// Shortening (s = -v >= 0): Hill's hyperbola in its classic form
// (f + Af)(s + Af) = Af (1 + Af), i.e. (F + a)(V + b) = (F0 + a) b with
// a / F0 = b / V_max = Af: f(0) = 1, f = 0 at the maximum speed s = 1 (no
// force faster). Lengthening: Thelen's eq. 6 (v = (f - 1)(Flen - 1) /
// (c (Flen - f)), c = 2 + 2 / Af) solved for f here as
// f = Flen - (Flen - 1)^2 / (Flen - 1 + c v): f(0) = 1, f -> Flen.
double hillForceVelocity(const Hill& h, double v) {
    if (v <= 0) return std::max(0.0, h.Af * (1 + h.Af) / (-v + h.Af) - h.Af);
    const double c = 2 + 2 / h.Af;
    return h.Flen - (h.Flen - 1) * (h.Flen - 1) / (h.Flen - 1 + c * v);
}
// First-order activation and deactivation: the rise toward a larger
// excitation with tau_act, the fall toward a smaller one with tau_deact,
// written as the sum of the two rectified parts (continuous in u - a).
double hillActivationRate(const Hill& h, double u, double a) {
    return std::max(u - a, 0.0) / h.tauAct + std::min(u - a, 0.0) / h.tauDeact;
}

double muscleStress(const Setup& S, double e) {
    if (e <= 0) return 0;
    const double a = S.muscleA, ec = S.cap * a;
    if (e <= ec) return S.muscleK * e / (1 - e / a);
    const double r = 1 - ec / a;
    return S.muscleK * (ec / r + (e - ec) / (r * r));
}
double muscleEnergyDensity(const Setup& S, double e) {  // int_0^e sigma de [Pa]
    if (e <= 0) return 0;
    const double a = S.muscleA, ec = S.cap * a;
    auto W = [&](double x) { return -S.muscleK * a * (x + a * std::log(1 - x / a)); };
    if (e <= ec) return W(e);
    const double r = 1 - ec / a, de = e - ec;
    return W(ec) + S.muscleK * (ec / r * de + 0.5 * de * de / (r * r));
}

struct Kin {
    V2 o, v;  // origin and its velocity
    double th = 0, w = 0;
};
struct Outputs {
    V2 aHead;  // head cg acceleration
    double alpha = 0, energy = 0;
    V2 fHead;  // the neck's (non-gravity) force on the head, lab
    double myUpper = 0, myC7 = 0;
    std::vector<double> phi;  // each element's flexion phi_y
};

struct Inputs {
    const NbdlInputs* in;
    bool rot, lift;
};

// The base's slide (x_b, v_b), lift along lab z (z_b, w_zb) and pitch.
void baseMotion(const Inputs& I, double t, double& xb, double& vb, double& zb, double& vzb, double& thb, double& wb) {
    xb = I.in->slide.pos(t), vb = I.in->slide.vel(t);
    zb = I.lift ? I.in->lift.pos(t) : 0.0;
    vzb = I.lift ? I.in->lift.vel(t) : 0.0;
    thb = I.rot ? I.in->rotation.pos(t) : 0.0;
    wb = I.rot ? I.in->rotation.vel(t) : 0.0;
}

// excite: the excitation u on this (sub)step (active_muscles; piecewise constant in t).
void evaluate(const Setup& S, const Inputs& I, double t, double excite, const double* y, double* dy, Outputs* out) {
    const size_t nb = S.bodies.size();
    std::vector<Kin> k(nb);
    double xb, vb, zb, vzb, thb, wb;
    baseMotion(I, t, xb, vb, zb, vzb, thb, wb);
    const V2 pivot{I.in->pivot.at(0), I.in->pivot.at(1)};
    for (size_t b = 0; b < nb; ++b) {
        const Body& B = S.bodies[b];
        if (B.moving) {
            const double* q = y + B.slot;
            k[b] = {{q[0], q[1]}, {q[3], q[4]}, q[2], q[5]};
        } else {  // the base: slid by x_b, pitched by th_b about the pivot
            const V2 e = rot(thb, B.o0 - pivot);
            k[b] = {pivot + V2{xb, zb} + e, V2{vb, vzb} + wb * perp(e), B.th0 + thb, wb};
        }
    }
    std::vector<V2> F(nb);
    std::vector<double> M(nb, 0.0);
    double Pin = 0, Pd = 0, U = 0, dUdt = 0, Pm = 0;
    V2 fHead;
    // A force f at lab point p of body b.
    auto apply = [&](size_t b, V2 p, V2 f) {
        if (S.bodies[b].moving) {
            F[b] = F[b] + f;
            M[b] += cross(p - k[b].o, f);
        } else {
            Pin -= dot(f, k[b].v + k[b].w * perp(p - k[b].o));
        }
        if (static_cast<int>(b) == S.head) fHead = fHead + f;
    };
    auto applyMoment = [&](size_t b, double m) {
        if (S.bodies[b].moving) M[b] += m;
        else Pin -= m * k[b].w;
    };
    // Gravity on every particle of the moving bodies.
    for (size_t b = 0; b < nb; ++b)
        if (S.bodies[b].moving)
            for (const auto& p : S.bodies[b].ps) {
                F[b] = F[b] + p.m * S.gravity;
                M[b] += cross(rot(k[b].th, p.d), p.m * S.gravity);
                U -= p.m * dot(S.gravity, k[b].o + rot(k[b].th, p.d));
            }
    double dfdt;
    const double fA = S.A_factor(t, &dfdt);
    double myUpper = 0, myC7 = 0;
    for (size_t n = 0; n < S.elements.size(); ++n) {
        const Element& e = S.elements[n];
        const Kin& P = k[e.parent];
        const Kin& C = k[e.child];
        const V2 sP = rot(P.th, S.bodies[e.child].s);
        const V2 oF = P.o + sP, vF = P.v + P.w * perp(sP);
        const double thF = P.th + S.bodies[e.child].rest;
        const V2 d = C.o - oF, dd = C.v - vF;
        const V2 tq = rotT(thF, d);
        // d/dt R(thF)^T d = R^T dd - w_P R^T perp(d)... written out: R^T(th) = R(-th), d/dth R(-th) d = -perp(R(-th) d).
        const V2 tr = rotT(thF, dd) - P.w * perp(tq);
        const double ph = C.th - thF, phr = C.w - P.w;
        const double A = e.A * fA;
        const double k11 = tq.x >= 0 ? e.k11p : e.k11n, k33 = tq.z >= 0 ? e.k33p : e.k33n, k55 = ph >= 0 ? e.k55p : e.k55n;
        const double fxe = k11 * tq.x + e.k13 * tq.z + e.k15 * ph;
        const double fze = e.k13 * tq.x + k33 * tq.z + e.k35 * ph;
        const double mye = e.k15 * tq.x + e.k35 * tq.z + k55 * ph;
        const double u = 0.5 * k11 * tq.x * tq.x + 0.5 * k33 * tq.z * tq.z + 0.5 * k55 * ph * ph + e.k13 * tq.x * tq.z +
                         e.k15 * tq.x * ph + e.k35 * tq.z * ph;
        U += A * u;
        dUdt += e.A * dfdt * u;
        const double fx = A * (fxe + e.d11 * tr.x), fz = A * (fze + e.d33 * tr.z);
        double my = A * (mye + e.d55 * phr);
        Pd += A * (e.d11 * tr.x * tr.x + e.d33 * tr.z * tr.z + e.d55 * phr * phr);
        if (out) out->phi.push_back(ph);
        if (static_cast<int>(n) == S.upper) myUpper = my;
        if (static_cast<int>(n) == S.c7t1) myC7 = my;
        double extra = 0;  // moments beside the element at this level (out-of-catalog ones, the zone), resistive
        if (S.friction > 0) {
            const double mf = S.friction * std::tanh(phr / S.omega0);
            extra += mf;
            Pd += mf * phr;
        }
        if (S.zone && static_cast<int>(n) == S.upper && std::abs(ph) > S.zoneWidth) {
            const double over = std::abs(ph) - S.zoneWidth;  // rad past the zone
            extra += S.zoneKEnd * (ph > 0 ? 1 : -1) * over * over;
            U += S.zoneKEnd * over * over * over / 3;
        }
        if (static_cast<int>(n) == S.stopLevel && ph > S.stopAngle) {
            extra += S.stopK * (ph - S.stopAngle);
            U += 0.5 * S.stopK * (ph - S.stopAngle) * (ph - S.stopAngle);
        }
        my += extra;
        const V2 fl = rot(thF, V2{fx, fz});
        apply(static_cast<size_t>(e.child), C.o, -1.0 * fl);
        apply(static_cast<size_t>(e.parent), C.o, fl);
        applyMoment(static_cast<size_t>(e.child), -my);
        applyMoment(static_cast<size_t>(e.parent), my);
    }
    // The chin on the chest: a moment between the head and T1 beyond the contact pitch.
    if (S.chinK > 0) {
        const double over = (k[S.head].th - S.bodies[S.head].th0) - (k[S.t1].th - S.bodies[S.t1].th0) - S.chinAngle;
        if (over > 0) {
            applyMoment(static_cast<size_t>(S.head), -S.chinK * over);
            applyMoment(static_cast<size_t>(S.t1), S.chinK * over);
            U += 0.5 * S.chinK * over * over;
        }
    }
    for (size_t n = 0; n < S.muscles.size(); ++n) {
        const Muscle& mu = S.muscles[n];
        const V2 ei = rot(k[mu.i].th, mu.pi), eo = rot(k[mu.o].th, mu.po);
        const V2 ri = k[mu.i].o + ei, ro = k[mu.o].o + eo;
        const V2 d = ri - ro;
        const double dy3 = mu.iy - mu.oy;
        const double L = std::sqrt(d.x * d.x + d.z * d.z + dy3 * dy3);
        const double e = L / mu.L0 - 1;
        U += mu.area * mu.L0 * muscleEnergyDensity(S, e);
        double T = mu.area * muscleStress(S, e);
        if (S.active) {
            // The line's own lengthening rate from the absolute coordinates
            // (the lateral offset is constant): dL/dt = d . (v_i - v_o) / L.
            const V2 dd = (k[mu.i].v + k[mu.i].w * perp(ei)) - (k[mu.o].v + k[mu.o].w * perp(eo));
            const double Ldot = dot(d, dd) / L;
            const double a = y[S.iAct + static_cast<int>(n)];
            const double v = Ldot / ((0.25 + 0.75 * a) * S.hill.vMax * mu.L0);
            const double Fa = a * hillForceLength(S.hill, L / mu.L0) * hillForceVelocity(S.hill, v) * S.hill.sigmaMax * mu.area;
            T += Fa;
            Pm -= Fa * Ldot;  // the contractile element's work on the bodies: an input (positive while it shortens)
            dy[S.iAct + static_cast<int>(n)] = hillActivationRate(S.hill, excite, a);
        }
        if (T == 0) continue;
        const V2 f = (T / L) * d;  // the in-plane part of the tension along origin -> insertion
        apply(static_cast<size_t>(mu.i), ri, -1.0 * f);
        apply(static_cast<size_t>(mu.o), ro, f);
    }
    // Each body's block: [m 0 Sz; 0 m -Sx; Sz -Sx J] (ox'', oz'', th'') = (Fx + w^2 Sx, Fz + w^2 Sz, M).
    double T = 0;
    for (size_t b = 0; b < nb; ++b) {
        const Body& B = S.bodies[b];
        if (!B.moving) continue;
        double m = 0, J = 0;
        V2 Sm;
        for (const auto& p : B.ps) {
            m += p.m;
            Sm = Sm + p.m * rot(k[b].th, p.d);
            J += p.J + p.m * dot(p.d, p.d);
        }
        const double w = k[b].w;
        const double r0 = F[b].x + w * w * Sm.x, r1 = F[b].z + w * w * Sm.z, r2 = M[b];
        // Eliminate the translations: (J - |S|^2/m) th'' = r2 - (Sz r0 - Sx r1) / m.
        const double al = (r2 - (Sm.z * r0 - Sm.x * r1) / m) / (J - dot(Sm, Sm) / m);
        const double a0 = (r0 - Sm.z * al) / m, a1 = (r1 + Sm.x * al) / m;
        double* dq = dy + B.slot;
        dq[0] = k[b].v.x, dq[1] = k[b].v.z, dq[2] = w;
        dq[3] = a0, dq[4] = a1, dq[5] = al;
        T += 0.5 * m * dot(k[b].v, k[b].v) + w * dot(perp(Sm), k[b].v) + 0.5 * J * w * w;
        if (out && static_cast<int>(b) == S.head) {
            const V2 e = rot(k[b].th, S.headCg);
            out->aHead = V2{a0, a1} + al * perp(e) - (w * w) * e;
            out->alpha = al;
        }
    }
    dy[S.iWin] = Pin;
    dy[S.iWd] = Pd;
    dy[S.iWx] = dUdt;
    dy[S.iWm] = Pm;
    if (out) {
        out->energy = T + U;
        out->fHead = fHead;
        out->myUpper = myUpper;
        out->myC7 = myC7;
    }
}

NbdlTrace solve(const Setup& S, const NbdlInputs& in, double h, double tEnd, int outEvery) {
    const Inputs I{&in, S.baseRot, S.baseLift};
    std::vector<double> y(static_cast<size_t>(S.nState), 0.0);
    for (const auto& B : S.bodies)
        if (B.moving) y[B.slot] = B.o0.x, y[B.slot + 1] = B.o0.z, y[B.slot + 2] = B.th0;
    // Every activation starts at the bracing excitation (its steady state before the reflex).
    if (S.active)
        for (size_t n = 0; n < S.muscles.size(); ++n) y[S.iAct + static_cast<int>(n)] = std::clamp(S.hill.bracing, 0.0, 1.0);
    auto excitation = [&](double t) { return S.active ? S.hill.excitation(t) : 0.0; };
    const Body& H = S.bodies[S.head];
    const Body& T1 = S.bodies[S.t1];
    const V2 cg0 = H.o0 + rot(H.th0, S.headCg) - T1.o0;
    const V2 line0 = H.o0 - T1.o0;
    NbdlTrace tr;
    std::vector<double> dy(y.size());
    auto record = [&](double t) {
        Outputs o;
        evaluate(S, I, t, excitation(t), y.data(), dy.data(), &o);
        const double th = y[H.slot + 2];
        const V2 oh{y[H.slot], y[H.slot + 1]};
        double xb, vb, zb, vzb, thb, wb;
        baseMotion(I, t, xb, vb, zb, vzb, thb, wb);
        const V2 pivot{in.pivot[0], in.pivot[1]};
        const V2 oT1 = pivot + V2{xb, zb} + rot(thb, T1.o0 - pivot);
        const V2 cg = oh + rot(th, S.headCg) - oT1;
        const V2 line = oh - oT1;
        tr.t.push_back(t);
        tr.ax.push_back(o.aHead.x);
        tr.az.push_back(o.aHead.z);
        tr.ares.push_back(std::hypot(o.aHead.x, o.aHead.z));
        tr.alpha.push_back(o.alpha);
        tr.dx.push_back(cg.x - cg0.x);
        tr.dz.push_back(cg.z - cg0.z);
        tr.rot.push_back(th - H.th0);
        tr.neck.push_back(std::atan2(line.x, line.z) - std::atan2(line0.x, line0.z));
        tr.lag.push_back(tr.neck.back() - tr.rot.back());
        const V2 fh = rotT(th, o.fHead);  // head axes
        tr.fx.push_back(fh.x);
        tr.fz.push_back(-fh.z);
        tr.my.push_back(o.myUpper);
        tr.my_c7t1.push_back(o.myC7);
        tr.flexion_peak.resize(o.phi.size(), -1e9);
        for (size_t n = 0; n < o.phi.size(); ++n) tr.flexion_peak[n] = std::max(tr.flexion_peak[n], o.phi[n]);
        tr.energy.push_back(o.energy);
        tr.work_in.push_back(y[S.iWin]);
        tr.dissipated.push_back(y[S.iWd]);
        tr.work_explicit.push_back(y[S.iWx]);
        tr.work_muscle.push_back(y[S.iWm]);
    };
    record(0);
    const int n = static_cast<int>(std::lround(tEnd / h));
    const size_t N = y.size();
    std::vector<double> k1(N), k2(N), k3(N), k4(N), tmp(N);
    // One classic RK4 step from t by dt, the excitation held at u (it is
    // piecewise constant: the step that holds the reflex time is split there).
    auto step = [&](double t, double dt, double u) {
        evaluate(S, I, t, u, y.data(), k1.data(), nullptr);
        for (size_t i = 0; i < N; ++i) tmp[i] = y[i] + 0.5 * dt * k1[i];
        evaluate(S, I, t + 0.5 * dt, u, tmp.data(), k2.data(), nullptr);
        for (size_t i = 0; i < N; ++i) tmp[i] = y[i] + 0.5 * dt * k2[i];
        evaluate(S, I, t + 0.5 * dt, u, tmp.data(), k3.data(), nullptr);
        for (size_t i = 0; i < N; ++i) tmp[i] = y[i] + dt * k3[i];
        evaluate(S, I, t + dt, u, tmp.data(), k4.data(), nullptr);
        for (size_t i = 0; i < N; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    };
    const double tReflex = S.active ? S.hill.reflexTime() : -1.0;
    for (int s = 0; s < n; ++s) {
        const double t = s * h, t1 = (s + 1) * h;
        if (tReflex > t + 1e-12 && tReflex < t1 - 1e-12) {
            step(t, tReflex - t, excitation(0.5 * (t + tReflex)));
            step(tReflex, t1 - tReflex, excitation(0.5 * (tReflex + t1)));
        } else {
            step(t, h, excitation(t + 0.5 * h));
        }
        if ((s + 1) % outEvery == 0) record(t1);
    }
    return tr;
}

const char* kCommon =
    "sagittal reduction in absolute body coordinates, forces between bodies, own RK4 (h = 10 us), not Simbody's "
    "3-D Bushing tree with a Rosenbrock-W integrator; ";

Mechanism makeMechanism(const std::string& id, std::mt19937_64& g, const NbdlTrace& nominal, size_t nLevels) {
    if (nominal.flexion_peak.size() != nLevels)
        throw std::invalid_argument("nbdl truth: the nominal trace has no per-level flexion");
    Mechanism m;
    m.id = id;
    m.expected = id;
    m.kind = "in_catalog";
    std::string d;
    // The scoring interval is 0-200 ms: the catalog's onset bounds are 0.05-0.9 of it (decay).
    if (id == "none") {
        m.kind = "none";
        d = "the case's baseline variant as written";
    } else if (id == "stiffness_decay") {
        m.params = {{"t0", uni(g, 10, 180)}, {"ratio", logUni(g, 1e-3, 0.9)}, {"tau", logUni(g, 1, 40)}};
        d = "every level factor A (the 6x6 elements' stiffness and damping together) times r + (1 - r) exp(-(t - t0) / "
            "tau) after t0";
    } else if (id == "upper_joint_compliance") {
        m.params = {{"factor", logUni(g, 0.05, 0.95)}};
        d = "the C0-C1 element's level factor A (its stiffness and damping) times the factor";
    } else if (id == "upper_joint_nonlinear") {
        m.params = {{"factor", logUni(g, 0.1, 1.0)}, {"width", uni(g, 1, 30)}, {"k_end", uni(g, 0, 2000)}};
        d = "C0-C1's flexion stiffness k55 times the factor, and a moment k_end sgn(phi) (|phi| - w)^2 beside the "
            "element beyond the neutral zone's half width w (written here from the law's definition, applied as a "
            "moment between the absolute bodies)";
    } else if (id == "shear_compliance") {
        m.params = {{"factor", logUni(g, 0.1, 1.0)}};
        d = "the shear stiffness k11 (both signs) of every element times the factor (the elements' x row written "
            "here, the couplings k13, k15 and damping d11 unchanged)";
    } else if (id == "added_head_mass") {
        m.params = {{"mass", logUni(g, 0.05, 2)}, {"dx", uni(g, -50, 50)}};
        d = "a point mass on the head's x axis, dx from its cg: a second particle in the head's sums; the sensor stays "
            "at the head's own cg";
    } else if (id == "time_offset") {
        m.params = {{"dt", uni(g, -10, 10)}};
        d = "the response read at t - dt from the integrated truth, held before t = 0";
    } else if (id == "gravity_offset") {
        d = "the head accelerometers read specific force (a - g: +1 g on z at rest), the model's channels are "
            "kinematic";
    } else if (id == "base_rotation") {
        d = "the base (T2 with T1) pitched about T1's rest origin by the measured mean T1 rotation (its angular "
            "acceleration, the case's [diagnosis] base_rotation file, integrated here)";
    } else if (id == "t1_motion") {
        d = "the base (T2 with T1) lifted along lab z by the measured mean T1 z acceleration (the case's "
            "[[input.extra]] translation file, integrated here) and pitched about T1's rest origin as base_rotation";
    } else if (id == "active_muscles") {
        // The catalog's bounds (bracing 0-0.6, reflex 0-1, delay 0-120 ms).
        m.params = {{"bracing", uni(g, 0, 0.6)}, {"reflex", uni(g, 0, 1)}, {"delay", uni(g, 0, 120)}};
        d = "Hill contractile elements on the 30 muscle lines (the model's [muscle_active] constants, the equations "
            "written here: Hill's hyperbola in its classic form for shortening, Thelen's lengthening branch solved for "
            "the force, the force-velocity on each line's lengthening rate from the absolute coordinates), one "
            "activation ODE state per muscle in this RK4 (the rectified-sum form), the step at the reflex time split "
            "there; excitation bracing before the pulse onset plus the delay, the reflex level after";
    } else if (id == "scales") {
        m.kind = "parameter_only";
        m.expected = "recalibrate";
        m.params = {{"joint_stiffness", logUni(g, 0.6, 1.6)}, {"muscle_stiffness", logUni(g, 0.4, 2.5)}};
        d = "every level factor A and the muscle stress constant k scaled (the case's two free scales): a "
            "recalibration";
    } else if (id == "coulomb_friction") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        m.params = {{"moment", peakAbs(nominal.my) * logUni(g, 0.02, 0.3)}};
        d = "dry friction M tanh(phi_y' / 0.5 rad/s) in flexion at every level (no catalog effect)";
    } else if (id == "chin_contact") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        // At 55-90 % of the nominal peak head rotation (112 deg), 20-500 N m/rad.
        m.params = {{"angle", peakAbs(nominal.rot) * 180 / M_PI * uni(g, 0.55, 0.9)}, {"k", logUni(g, 20, 500)}};
        d = "the chin meets the chest: a linear moment between the head and T1 beyond a head pitch relative to T1 "
            "(a contact with the torso, no joint's law: no catalog effect)";
    } else if (id == "flexion_stop") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        // At 40-85 % of the level's nominal peak flexion; k 1-30 times a
        // level's own flexion stiffness A k55 (about 150-580 N m/rad).
        const double level = std::floor(uni(g, 0, static_cast<double>(nLevels) - 1e-9));
        const double peak = nominal.flexion_peak.at(static_cast<size_t>(level)) * 180 / M_PI;
        m.params = {{"level", level}, {"angle", peak * uni(g, 0.4, 0.85)}, {"k", logUni(g, 300, 10000)}};
        d = "a linear flexion stop at one level (the element list's index `level`), beyond `angle` deg (no catalog "
            "effect)";
    } else {
        throw std::invalid_argument("unknown NBDL truth mechanism '" + id + "'");
    }
    m.differs = std::string(kCommon) + d;
    return m;
}

// Column index of `name` in a header "time [ms],name [unit],...", and the unit.
int findColumn(const std::vector<std::string>& cells, const std::string& name, std::string& unit) {
    for (size_t k = 0; k < cells.size(); ++k)
        if (cells[k].rfind(name + " [", 0) == 0) {
            unit = cells[k].substr(name.size() + 2, cells[k].size() - name.size() - 3);
            return static_cast<int>(k);
        }
    return -1;
}

void integrate(NbdlPulse& p) {
    p.vs.assign(p.t.size(), 0.0);
    p.xs.assign(p.t.size(), 0.0);
    for (size_t i = 1; i < p.t.size(); ++i) {
        const double h = p.t[i] - p.t[i - 1];
        p.vs[i] = p.vs[i - 1] + 0.5 * h * (p.a[i - 1] + p.a[i]);
        p.xs[i] = p.xs[i - 1] + p.vs[i - 1] * h + h * h * (2 * p.a[i - 1] + p.a[i]) / 6;
    }
}

}  // namespace

// Piecewise linear a from rest; the segment of t and its offset.
static void locateIn(const NbdlPulse& p, double t, size_t& i, double& tau) {
    if (t <= p.t.front()) {
        i = 0, tau = 0;
        return;
    }
    i = static_cast<size_t>(std::upper_bound(p.t.begin(), p.t.end(), t) - p.t.begin()) - 1;
    if (i >= p.t.size() - 1) i = p.t.size() - 1;
    tau = t - p.t[i];
}
double NbdlPulse::accel(double x) const {
    size_t i;
    double tau;
    locateIn(*this, x, i, tau);
    if (i == t.size() - 1) return a.back();
    return a[i] + (a[i + 1] - a[i]) / (t[i + 1] - t[i]) * tau;
}
double NbdlPulse::vel(double x) const {
    size_t i;
    double tau;
    locateIn(*this, x, i, tau);
    const double s = i + 1 < t.size() ? (a[i + 1] - a[i]) / (t[i + 1] - t[i]) : 0.0;
    return vs[i] + a[i] * tau + 0.5 * s * tau * tau;
}
double NbdlPulse::pos(double x) const {
    size_t i;
    double tau;
    locateIn(*this, x, i, tau);
    const double s = i + 1 < t.size() ? (a[i + 1] - a[i]) / (t[i + 1] - t[i]) : 0.0;
    return xs[i] + vs[i] * tau + 0.5 * a[i] * tau * tau + s * tau * tau * tau / 6;
}

NbdlPulse loadNbdlColumn(const std::string& path, const std::string& column) {
    std::ifstream f(path);
    if (!f) throw std::invalid_argument("nbdl truth: cannot read " + path);
    std::string line, unit, tunit;
    int col = -1;
    double tScale = 1, aScale = 1;
    NbdlPulse p;
    while (std::getline(f, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        if (col < 0) {
            col = findColumn(cells, column, unit);
            if (col < 0 || findColumn(cells, "time", tunit) != 0)
                throw std::invalid_argument("nbdl truth: " + path + " has no column '" + column + " [..]' after 'time [..]'");
            tScale = tunit == "ms" ? 1e-3 : tunit == "s" ? 1.0
                                                         : NAN;
            aScale = unit == "g" ? kStandardG : unit == "m/s^2" || unit == "rad/s^2" ? 1.0
                                                                                     : NAN;
            if (std::isnan(tScale) || std::isnan(aScale))
                throw std::invalid_argument("nbdl truth: " + path + ": units [" + tunit + "], [" + unit + "] not read here");
            continue;
        }
        p.t.push_back(std::stod(cells.at(0)) * tScale);
        p.a.push_back(std::stod(cells.at(static_cast<size_t>(col))) * aScale);
    }
    if (p.t.size() < 2 || p.t.front() != 0) throw std::invalid_argument("nbdl truth: " + path + " must start at t = 0");
    integrate(p);
    return p;
}

NbdlPulse loadNbdlPulse(const CaseSpec& cs) {
    if (cs.input.kind != "translational" || cs.input.measure != "kinematic")
        throw std::invalid_argument("nbdl truth: needs a kinematic translational input");
    NbdlPulse p = loadNbdlColumn(cs.dir + "/" + cs.input.file, cs.input.column);
    if (cs.input.direction != 1) {
        for (double& a : p.a) a *= cs.input.direction;
        integrate(p);
    }
    return p;
}

NbdlPulse loadNbdlRotation(const CaseSpec& cs) {
    // [diagnosis] base_rotation = { file, column, pivot }: the file is read
    // here (named by the case as "FILE, column NAME"), not the loaded table.
    const std::string& src = cs.diagnosis.base_rotation_source;
    const std::string sep = ", column ";
    const auto at = src.find(sep);
    if (at == std::string::npos) throw std::invalid_argument("nbdl truth: the case declares no [diagnosis] base_rotation");
    return loadNbdlColumn(cs.dir + "/" + src.substr(0, at), src.substr(at + sep.size()));
}

NbdlInputs loadNbdlInputs(const CaseSpec& cs) {
    NbdlInputs in;
    in.slide = loadNbdlPulse(cs);
    in.rotation = loadNbdlRotation(cs);
    // The case's [[input.extra]] translation (t1_motion): its file read
    // here; the axis must be lab z (the sagittal plane's other direction).
    for (const auto& x : cs.input.extra) {
        if (x.motion != "translation") continue;
        if (x.axis.size() != 3 || std::abs(x.axis[0]) + std::abs(x.axis[1]) > 0 || x.axis[2] != 1)
            throw std::invalid_argument("nbdl truth: an [[input.extra]] translation must be along lab z");
        in.lift = loadNbdlColumn(cs.dir + "/" + x.file, x.column);
    }
    // The pivot's (T1's) rest origin: the chain of p_parent and rest angles from the base.
    const ModelSpec& m = cs.model;
    V2 o;
    double th = 0;
    for (const auto& b : m.bodies) {
        o = o + rot(th, planar(vecOf(m, b.name + ".p_parent")));
        th += scalarOf(m, b.name + ".rest_angle_y", 0);
        if (b.name == cs.diagnosis.base_rotation_pivot) break;
    }
    in.pivot = {o.x, o.z};
    return in;
}

const std::vector<double>& NbdlTrace::channel(const std::string& name) const {
    static const std::map<std::string, std::vector<double> NbdlTrace::*> m = {
        {"head_accel_x", &NbdlTrace::ax},
        {"head_accel_z", &NbdlTrace::az},
        {"head_accel_res", &NbdlTrace::ares},
        {"head_angaccel_y", &NbdlTrace::alpha},
        {"head_disp_x", &NbdlTrace::dx},
        {"head_disp_z", &NbdlTrace::dz},
        {"head_rot_y", &NbdlTrace::rot},
        {"neck_rot_y", &NbdlTrace::neck},
        {"head_lag", &NbdlTrace::lag},
        {"upper_neck_force_x", &NbdlTrace::fx},
        {"upper_neck_force_z", &NbdlTrace::fz},
        {"c0c1_moment_y", &NbdlTrace::my},
        {"c7t1_moment_y", &NbdlTrace::my_c7t1},
    };
    const auto it = m.find(name);
    if (it == m.end()) throw std::invalid_argument("nbdl truth: no channel '" + name + "'");
    return this->*(it->second);
}

const std::vector<std::string>& listNbdlMechanisms(const std::string& kind) {
    static const std::map<std::string, std::vector<std::string>> m = {
        {"none", {"none"}},
        {"in_catalog",
         {"stiffness_decay", "upper_joint_compliance", "added_head_mass", "time_offset", "gravity_offset", "base_rotation",
          "upper_joint_nonlinear", "active_muscles", "shear_compliance", "t1_motion"}},
        {"parameter_only", {"scales"}},
        // flexion_stop is not drawn: at one level of eight it changes the nine
        // channels by 2-5 % (the other levels take the motion; measured).
        {"out_of_catalog", {"coulomb_friction", "chin_contact"}},
    };
    const auto it = m.find(kind);
    if (it == m.end()) throw std::invalid_argument("unknown truth kind '" + kind + "'");
    return it->second;
}

const std::vector<std::string>& listNbdlLateMechanisms() {
    static const std::vector<std::string> late = {"active_muscles", "shear_compliance", "t1_motion"};
    return late;
}

NbdlTrace solveNbdl(const ModelSpec& model, const NbdlInputs& in, const Mechanism& mech, double h, double tEnd,
                    int outEvery) {
    const Setup S = makeSetup(model, mech);
    if (mech.id == "gravity_offset") {
        NbdlTrace tr = solve(S, in, h, tEnd, outEvery);
        // Specific force a - g in lab axes (+g0 on z at rest).
        for (size_t k = 0; k < tr.t.size(); ++k) {
            tr.ax[k] -= S.gravity.x;
            tr.az[k] -= S.gravity.z;
            tr.ares[k] = std::hypot(tr.ax[k], tr.az[k]);
        }
        return tr;
    }
    if (mech.id != "time_offset") return solve(S, in, h, tEnd, outEvery);
    const double dt = mech.param("dt") * 1e-3;
    const NbdlTrace full = solve(S, in, h, tEnd + std::max(0.0, -dt) + 1e-3, outEvery);
    NbdlTrace out;
    std::vector<std::vector<double> NbdlTrace::*> fields = {&NbdlTrace::ax, &NbdlTrace::az, &NbdlTrace::ares, &NbdlTrace::alpha,
                                                            &NbdlTrace::dx, &NbdlTrace::dz, &NbdlTrace::rot, &NbdlTrace::neck,
                                                            &NbdlTrace::lag, &NbdlTrace::fx, &NbdlTrace::fz, &NbdlTrace::my,
                                                            &NbdlTrace::my_c7t1};
    for (size_t k = 0; k < full.t.size() && full.t[k] <= tEnd + 1e-12; ++k) {
        out.t.push_back(full.t[k]);
        for (auto f : fields) (out.*f).push_back(interpHeld(full.t, full.*f, full.t[k] - dt));
    }
    return out;
}

double calcNbdlRmsChange(const NbdlTrace& a, const NbdlTrace& b, const std::vector<std::string>& channels,
                         double t_scored) {
    double sum = 0;
    for (const auto& c : channels) {
        const auto& x = a.channel(c);
        const auto& y = b.channel(c);
        double sd = 0, sb = 0;
        for (size_t k = 0; k < std::min(x.size(), y.size()) && b.t[k] <= t_scored + 1e-12; ++k) {
            sd += (x[k] - y[k]) * (x[k] - y[k]);
            sb += y[k] * y[k];
        }
        sum += sb > 0 ? sd / sb : 0;
    }
    return std::sqrt(sum / static_cast<double>(channels.size()));
}

NbdlDraw drawNbdl(const ModelSpec& model, const NbdlInputs& in, const std::string& id, std::mt19937_64& g,
                  const NbdlTrace& nominal, const std::vector<std::string>& channels, double t_scored, double min_rms) {
    NbdlDraw d;
    const double tEnd = nominal.t.back();
    const int every = nominal.t.size() > 1 ? static_cast<int>(std::lround((nominal.t[1] - nominal.t[0]) / 1e-5)) : 50;
    for (d.attempts = 1;; ++d.attempts) {
        d.mechanism = makeMechanism(id, g, nominal, model.elements6.size());
        d.clean = solveNbdl(model, in, d.mechanism, 1e-5, tEnd, every);
        d.rms_change = calcNbdlRmsChange(d.clean, nominal, channels, t_scored);
        if (id == "none" || id == "base_rotation" || id == "t1_motion" || id == "gravity_offset" || d.rms_change >= min_rms ||
            d.attempts >= 30)
            break;
    }
    return d;
}

}  // namespace neckval::truth
