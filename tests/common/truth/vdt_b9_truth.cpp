#include "truth/vdt_b9_truth.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "truth/model_read.h"
#include "truth/util.h"

namespace neckval::truth {
namespace {

double paramOf(const ModelSpec& m, const std::string& name, double fallback = NAN) {
    return readScalar(m, name, "vdt b9 truth", fallback);
}
const std::vector<double>& vectorOf(const ModelSpec& m, const std::string& name) {
    return readVector(m, name, "vdt b9 truth", 2);
}

// The seed's law forms, SI: tau = k1 th + k2 th|th| + k3 th^3 (+ c om), F = k1 x + k2 x|x| (+ c1 v + c2 v|v|).
struct Pin {
    double k1 = 0, k2 = 0, k3 = 0, c = 0;
    double spring(double th) const { return th * (k1 + k2 * std::abs(th) + k3 * th * th); }
    double potential(double th) const { return th * th * (k1 / 2 + k2 * std::abs(th) / 3 + k3 * th * th / 4); }
};
struct Voigt {
    double k1 = 0, k2 = 0, c1 = 0, c2 = 0;
    double spring(double x) const { return x * (k1 + k2 * std::abs(x)); }
    double potential(double x) const { return x * x * (k1 / 2 + k2 * std::abs(x) / 3); }
};
Pin pinLaw(const ModelSpec& m, const std::string& joint) {
    for (const auto& l : m.laws)
        if (l.joint == joint && l.type == "atb_flexure")
            return {paramOf(m, joint + ".k1"), paramOf(m, joint + ".k2", 0), paramOf(m, joint + ".k3", 0), paramOf(m, joint + ".c", 0)};
    return {};
}
Voigt slipLaw(const ModelSpec& m, const std::string& joint) {
    for (const auto& l : m.laws)
        if (l.joint == joint && l.type == "voigt_slip")
            return {paramOf(m, joint + ".slip_k1"), paramOf(m, joint + ".slip_k2", 0), paramOf(m, joint + ".slip_c1", 0),
                    paramOf(m, joint + ".slip_c2", 0)};
    return {};
}

struct HeadParticle {
    double m, dx, dy;
};

// The system and the mechanism, resolved once.
struct System {
    const Mechanism* mech = nullptr;
    double g0 = 0;
    double mN = 0, JN = 0, cN = 0, pH = 0, JH = 0;
    std::vector<HeadParticle> head;  // [0]: the head's own mass at its cg (the sensor)
    bool free[3] = {true, true, true};
    double start[3] = {0, 0, 0};
    Pin np, hn;
    Voigt slip;
    // Mechanism sizes, SI.
    double kScale = 1, cScale = 1, c2Slip = 0, friction = 0, stopDepth = 0, kStop = 0, c2Pin = 0;
    // Factor on every spring at t, and its rate. seg: a time inside the
    // integrator's step, which picks the branch (an onset on a step end is
    // then seen by every stage of the step after it, as the balance needs).
    void stiffness(double t, double seg, double* f, double* df) const {
        *f = kScale, *df = 0;
        if (mech->id != "stiffness_decay") return;
        const double t0 = mech->param("t0") * 1e-3, r = mech->param("ratio"), tau = mech->param("tau") * 1e-3;
        if (seg <= t0) {
            *f = 1;
            return;
        }
        const double e = std::exp(-(t - t0) / tau);
        *f = r + (1 - r) * e;
        *df = -(1 - r) * e / tau;
    }
    // Factor on every linear damper at t.
    double damping(double t, double seg) const {
        if (mech->id != "damping_ramp") return cScale;
        const double f = mech->param("factor"), t1 = mech->param("t0") * 1e-3;
        return seg >= t1 ? f : 1 + (f - 1) * std::max(0.0, t) / t1;
    }
};

System makeSystem(const ModelSpec& m, const Mechanism& mech) {
    System S;
    S.mech = &mech;
    const auto& gv = m.params.at("gravity").value;
    S.g0 = -gv.at(1);
    if (std::abs(gv.at(0)) > 0 || S.g0 <= 0) throw std::invalid_argument("vdt b9 truth: gravity must point down the world y");
    const BodySpec* neck = m.bodyByJoint("NP");
    const BodySpec* head = m.bodyByJoint("HN");
    if (!neck || !head || neck->joint != "pin_slider" || head->joint != "pin" || head->parent != neck->name)
        throw std::invalid_argument("vdt b9 truth: not a torso - neck (pin_slider NP) - head (pin HN) chain");
    // Derived for the slip along the neck frame's y with its centre and HN on that axis, joints at the origins.
    const auto& axis = vectorOf(m, neck->name + ".axis");
    const auto& cN = vectorOf(m, neck->name + ".com");
    const auto& pH = vectorOf(m, head->name + ".p_parent");
    auto zero = [&](const std::string& p) {
        const auto& v = vectorOf(m, p);
        return v[0] == 0 && v[1] == 0;
    };
    if (axis[0] != 0 || axis[1] <= 0 || cN[0] != 0 || pH[0] != 0 || !zero(neck->name + ".p_parent") ||
        !zero(neck->name + ".p_child") || !zero(head->name + ".p_child"))
        throw std::invalid_argument("vdt b9 truth: derived for the slip along the neck's y, its centre and HN on it");
    S.mN = paramOf(m, neck->name + ".mass");
    auto planarInertia = [&](const std::string& b) {
        const auto& v = m.params.at(b + ".inertia").value;
        return v.size() == 3 ? v[2] : v.at(0);
    };
    S.JN = planarInertia(neck->name);
    S.cN = cN[1];
    S.pH = pH[1];
    S.JH = planarInertia(head->name);
    const auto& cH = vectorOf(m, head->name + ".com");
    S.head = {{paramOf(m, head->name + ".mass"), cH[0], cH[1]}};
    S.free[0] = !isLocked(*neck, "rotation");
    S.free[1] = !isLocked(*neck, "translation");
    S.free[2] = !isLocked(*head, "rotation");
    S.start[0] = paramOf(m, neck->name + ".q0", 0);
    S.start[1] = paramOf(m, neck->name + ".x0", 0);
    S.start[2] = paramOf(m, head->name + ".q0", 0);
    S.np = pinLaw(m, "NP");
    S.hn = pinLaw(m, "HN");
    S.slip = slipLaw(m, "NP");
    const std::string& id = mech.id;
    if (id == "scales") {
        S.kScale = mech.param("stiffness");
        S.cScale = mech.param("damping");
    } else if (id == "added_head_mass") {
        S.head.push_back({mech.param("mass"), cH[0] + mech.param("dx") * 1e-3, cH[1]});
    } else if (id == "quadratic_damping") {
        S.c2Slip = mech.param("c2");
    } else if (id == "coulomb_friction") {
        S.friction = mech.param("force");
    } else if (id == "slip_stop") {
        S.stopDepth = mech.param("depth") * 1e-3;
        S.kStop = mech.param("k");
    } else if (id == "head_neck_free") {
        // The ball-and-socket the variant locks turns, with its own law (Table 4.2's HPs1, HPv1) scaled.
        S.free[2] = true;
        const double f = mech.param("factor");
        S.hn.k1 *= f, S.hn.k2 *= f, S.hn.k3 *= f, S.hn.c *= f;
    } else if (id == "rotational_quadratic_damping") {
        S.c2Pin = mech.param("c2");
    }
    return S;
}

// State: q1 s q2 u1 v u2, torso v_b y_b, W_input W_dissipated W_parameter.
constexpr int kStates = 11;

struct Outputs {
    double az = 0, ax = 0, force = 0, energy = 0;
};

// Solves the n x n symmetric positive definite system A x = b (Cholesky; A and b overwritten).
void solveSpd(int n, double A[3][3], double* b) {
    for (int j = 0; j < n; ++j) {
        for (int k = 0; k < j; ++k) A[j][j] -= A[j][k] * A[j][k];
        if (!(A[j][j] > 0)) throw std::runtime_error("vdt b9 truth: the mass matrix is not positive definite");
        A[j][j] = std::sqrt(A[j][j]);
        for (int i = j + 1; i < n; ++i) {
            for (int k = 0; k < j; ++k) A[i][j] -= A[i][k] * A[j][k];
            A[i][j] /= A[j][j];
        }
    }
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < i; ++k) b[i] -= A[i][k] * b[k];
        b[i] /= A[i][i];
    }
    for (int i = n - 1; i >= 0; --i) {
        for (int k = i + 1; k < n; ++k) b[i] -= A[k][i] * b[k];
        b[i] /= A[i][i];
    }
}

void rates(const System& S, const VdtPulse& P, double t, double seg, const double* y, double* dy, Outputs* out) {
    const double q1 = y[0], s = y[1], q2 = y[2];
    const double u1 = S.free[0] ? y[3] : 0, v = S.free[1] ? y[4] : 0, u2 = S.free[2] ? y[5] : 0, w = u1 + u2;
    const double vb = y[6];
    const double ab = P.accel(t), gamma = S.g0 + ab;
    const double LN = s + S.cN, LJ = s + S.pH;
    const double c1 = std::cos(q1), s1 = std::sin(q1), c2 = std::cos(q2), s2 = std::sin(q2);
    const double c12 = std::cos(q1 + q2), s12 = std::sin(q1 + q2);
    double MH = 0, A = 0, B = 0, P2 = S.JH, C = 0;
    for (const auto& k : S.head) {
        MH += k.m;
        A += k.m * (k.dx * c2 - k.dy * s2);
        B += k.m * (k.dx * s2 + k.dy * c2);
        P2 += k.m * (k.dx * k.dx + k.dy * k.dy);
        C += k.m * (k.dx * c12 - k.dy * s12);
    }
    const double Sm = S.mN * LN + MH * LJ;
    const double M[3][3] = {{S.mN * LN * LN + S.JN + MH * LJ * LJ + P2 + 2 * LJ * B, A, P2 + LJ * B},
                            {A, S.mN + MH, A},
                            {P2 + LJ * B, A, P2}};
    const double h[3] = {2 * (Sm + B) * v * u1 + LJ * A * u2 * (2 * u1 + u2), -Sm * u1 * u1 - B * w * w,
                         2 * B * v * u1 - LJ * A * u1 * u1};
    // Laws, resistive of their own coordinate.
    double kf, dkf;
    S.stiffness(t, seg, &kf, &dkf);
    const double cf = S.damping(t, seg);
    const double th1 = q1, x = s, th2 = q2;
    const double tauNPd = cf * S.np.c * u1 + S.c2Pin * u1 * std::abs(u1);
    const double tauHNd = cf * S.hn.c * u2;
    const double Fd = cf * S.slip.c1 * v + (S.slip.c2 + S.c2Slip) * v * std::abs(v);
    const double Fv = kf * S.slip.spring(x) + Fd;  // the Voigt force (the neck_force channel)
    const double depth = -x - S.stopDepth;
    const double Fstop = S.kStop > 0 && depth > 0 ? -S.kStop * depth : 0;
    const double Ffr = S.friction * std::tanh(v / 0.005);
    const double Q[3] = {gamma * (Sm * s1 - C) - (kf * S.np.spring(th1) + tauNPd),
                         -gamma * (S.mN + MH) * c1 - (Fv + Fstop + Ffr), -gamma * C - (kf * S.hn.spring(th2) + tauHNd)};
    int idx[3], n = 0;
    for (int j = 0; j < 3; ++j)
        if (S.free[j]) idx[n++] = j;
    double Ar[3][3], br[3];
    for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) Ar[a][b] = M[idx[a]][idx[b]];
        br[a] = Q[idx[a]] - h[idx[a]];
    }
    solveSpd(n, Ar, br);
    double ud[3] = {0, 0, 0};
    for (int a = 0; a < n; ++a) ud[idx[a]] = br[a];
    const double wd = ud[0] + ud[2];
    // Particle kinematics in the torso frame.
    const double e1x = -s1, e1y = c1, n1x = -c1, n1y = -s1;
    auto accelAlong = [&](double L, double* axo, double* ayo) {  // a point at L on the neck axis
        const double ae = ud[1] - L * u1 * u1, an = L * ud[0] + 2 * v * u1;
        *axo = ae * e1x + an * n1x;
        *ayo = ae * e1y + an * n1y;
    };
    double aNx, aNy, aJx, aJy;
    accelAlong(LN, &aNx, &aNy);
    accelAlong(LJ, &aJx, &aJy);
    double sumMAy = S.mN * aNy, aHx = 0, aHy = 0;
    for (size_t k = 0; k < S.head.size(); ++k) {
        const auto& p = S.head[k];
        const double Dx = p.dx * c12 - p.dy * s12, Dy = p.dx * s12 + p.dy * c12;
        const double ax = aJx - wd * Dy - w * w * Dx, ay = aJy + wd * Dx - w * w * Dy;
        sumMAy += p.m * ay;
        if (k == 0) aHx = ax, aHy = ay;
    }
    const double mTot = S.mN + MH;
    dy[0] = u1, dy[1] = v, dy[2] = u2;
    dy[3] = ud[0], dy[4] = ud[1], dy[5] = ud[2];
    dy[6] = ab, dy[7] = vb;
    // The torso's force on the neck at NP (vertical: it moves only vertically) times its velocity.
    dy[8] = (sumMAy + mTot * (ab + S.g0)) * vb;
    dy[9] = tauNPd * u1 + tauHNd * u2 + (Fd + Ffr) * v;
    double U = 0;  // the springs' energy at unit stiffness factor, of the free coordinates
    if (S.free[0]) U += S.np.potential(th1);
    if (S.free[1]) U += S.slip.potential(x);
    if (S.free[2]) U += S.hn.potential(th2);
    dy[10] = dkf * U;
    if (out) {
        out->az = ab + aHy;
        out->ax = aHx;
        out->force = -Fv;
        // World-frame energy: particles' velocities plus the torso's, heights plus y_b.
        double T = 0.5 * S.JN * u1 * u1 + 0.5 * S.JH * w * w, Vg = 0;
        const double vNx = v * e1x + LN * u1 * n1x, vNy = v * e1y + LN * u1 * n1y + vb;
        T += 0.5 * S.mN * (vNx * vNx + vNy * vNy);
        Vg += S.mN * S.g0 * (y[7] + LN * e1y);
        for (const auto& p : S.head) {
            const double Dx = p.dx * c12 - p.dy * s12, Dy = p.dx * s12 + p.dy * c12;
            const double vx = v * e1x + LJ * u1 * n1x - w * Dy, vy = v * e1y + LJ * u1 * n1y + w * Dx + vb;
            T += 0.5 * p.m * (vx * vx + vy * vy);
            Vg += p.m * S.g0 * (y[7] + LJ * e1y + Dy);
        }
        out->energy = T + Vg + kf * U + (depth > 0 && S.kStop > 0 ? 0.5 * S.kStop * depth * depth : 0);
    }
}

B9Trace integrate(const System& S, const VdtPulse& P, double v0, double h, double tEnd, int outEvery) {
    double y[kStates] = {S.start[0], S.start[1], S.start[2], 0, 0, 0, v0, 0, 0, 0, 0};
    B9Trace tr;
    auto record = [&](double t) {
        double dy[kStates];
        Outputs o;
        rates(S, P, t, t, y, dy, &o);
        tr.t.push_back(t);
        tr.az.push_back(o.az);
        tr.ax.push_back(o.ax);
        tr.rot.push_back(-(y[0] + y[2] - S.start[0] - S.start[2]));
        tr.slide.push_back(y[1]);
        tr.force.push_back(o.force);
        tr.rate.push_back(S.free[0] ? y[3] : 0);
        tr.energy.push_back(o.energy);
        tr.work_input.push_back(y[8]);
        tr.dissipated.push_back(y[9]);
        tr.work_parameter.push_back(y[10]);
    };
    record(0);
    // Kutta's 3/8 rule; the pulse's kinks fall on step ends (samples every 0.1 ms, h divides them).
    const int n = static_cast<int>(std::lround(tEnd / h));
    double k1[kStates], k2[kStates], k3[kStates], k4[kStates], z[kStates];
    for (int k = 0; k < n; ++k) {
        const double t = k * h;
        const double seg = t + h / 2;
        rates(S, P, t, seg, y, k1, nullptr);
        for (int i = 0; i < kStates; ++i) z[i] = y[i] + h * k1[i] / 3;
        rates(S, P, t + h / 3, seg, z, k2, nullptr);
        for (int i = 0; i < kStates; ++i) z[i] = y[i] + h * (k2[i] - k1[i] / 3);
        rates(S, P, t + 2 * h / 3, seg, z, k3, nullptr);
        for (int i = 0; i < kStates; ++i) z[i] = y[i] + h * (k1[i] - k2[i] + k3[i]);
        rates(S, P, t + h, seg, z, k4, nullptr);
        for (int i = 0; i < kStates; ++i) y[i] += h / 8 * (k1[i] + 3 * k2[i] + 3 * k3[i] + k4[i]);
        if ((k + 1) % outEvery == 0) record((k + 1) * h);
    }
    return tr;
}

const char* kDiffers =
    "Lagrange's equations in closed form (hand-derived, not Simbody, not the L7 truth's Kane form) by a 3/8-rule "
    "RK4 at h = 10 us, the pulse linear between samples as the torso frame's acceleration; ";

// cNP: the NP flexure's linear damping [N m s/rad] (sizes the pin's v|v| damping).
Mechanism makeB9Mechanism(const std::string& id, std::mt19937_64& g, const B9Trace& nominal, double cNP) {
    Mechanism m;
    m.id = id;
    m.expected = id;
    m.kind = "in_catalog";
    m.params = drawVdtSizes(id, g, nominal.slide, nominal.force);  // B9's scoring interval is 0-250 ms too
    std::string d;
    if (id == "none") {
        m.kind = "none";
        d = "table_4_2 as written (HN locked; NP turns with the flexure k1 880 in-lb/deg, k2 5 in-lb/deg^2 and slips)";
    } else if (id == "stiffness_decay") {
        d = "every spring (the NP flexure's k1 th + k2 th|th| and the slip's k1 x + k2 x|x|) times r + (1 - r) "
            "exp(-(t - t0) / tau) after t0: same law form as the catalog's";
    } else if (id == "damping_ramp") {
        d = "every linear damper (the flexure's c, the slip's c1) times 1 + (f - 1) min(t, t0) / t0: same law form";
    } else if (id == "quadratic_damping") {
        d = "c2 v|v| added to the slip's force: same law form";
    } else if (id == "added_head_mass") {
        d = "a second particle on the head's x axis, dx from its cg (the catalog recombines mass, centre and "
            "inertia; the same rigid body); NP turns, so it is not a recalibration here";
    } else if (id == "time_offset") {
        d = "every channel read at t - dt from the integrated truth, held before impact";
    } else if (id == "gravity_offset") {
        d = "the head sensor reads specific force a - g (+1 g on head_accel_z at rest, nothing on x); the model's "
            "channels are kinematic";
    } else if (id == "scales") {
        m.kind = "parameter_only";
        m.expected = "recalibrate";
        d = "every spring and every linear damper scaled (the diagnosis's two free scales, inside their 0.5-2): a "
            "recalibration";
    } else if (id == "coulomb_friction") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        d = "dry friction F tanh(v / 5 mm/s) on the slip (no catalog effect)";
    } else if (id == "slip_stop") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        d = "a linear compression stop on the slip beyond a depth, 0.6-0.9 of the nominal peak compression, 0.5-5 x "
            "the secant stiffness there (the neck bottoming out; no catalog effect)";
    } else if (id == "head_neck_free") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        m.params = {{"factor", logUni(g, 0.01, 0.5)}};
        d = "an extra degree of freedom: the head/neck ball-and-socket table_4_2 locks turns, with Table 4.2's "
            "HPs1 450 in-lb/deg, k2 and HPv1 14.9 in-lb-s/deg scaled by the factor (the catalog's "
            "upper_joint_compliance does not apply to a locked joint)";
    } else if (id == "rotational_quadratic_damping") {
        // In the catalog since 2026-12-24 (the same form: c2 om|om| beside
        // the flexure's law); out of it before, as pin_quadratic_damping.
        // c2 om|om| on the NP pin, 1-30 x the linear damper's torque at the nominal peak rate.
        const double om = std::max(peakAbs(nominal.rate), 1e-3);
        m.params = {{"c2", logUni(g, 1, 30) * cNP / om}};
        d = "velocity-squared damping c2 om|om| on the NP flexure, 1-30 x the flexure's linear damping torque "
            "at the nominal peak rate";
    } else {
        throw std::invalid_argument("unknown VDT B9 truth mechanism '" + id + "'");
    }
    m.differs = std::string(kDiffers) + d;
    return m;
}

}  // namespace

const std::vector<std::string>& listB9Mechanisms(const std::string& kind) {
    static const std::map<std::string, std::vector<std::string>> m = {
        {"none", {"none"}},
        {"in_catalog", {"stiffness_decay", "damping_ramp", "quadratic_damping", "added_head_mass", "time_offset", "gravity_offset", "rotational_quadratic_damping"}},
        {"parameter_only", {"scales"}},
        {"out_of_catalog", {"coulomb_friction", "slip_stop", "head_neck_free"}},
    };
    const auto it = m.find(kind);
    if (it == m.end()) throw std::invalid_argument("unknown truth kind '" + kind + "'");
    return it->second;
}

B9Trace solveB9(const ModelSpec& model, const VdtPulse& pulse, const Mechanism& mech, double torso_v0, double h,
                double tEnd, int outEvery) {
    const System S = makeSystem(model, mech);
    if (mech.id == "gravity_offset") {
        B9Trace tr = integrate(S, pulse, torso_v0, h, tEnd, outEvery);
        for (double& a : tr.az) a += S.g0;  // specific force a - g along up
        return tr;
    }
    if (mech.id != "time_offset") return integrate(S, pulse, torso_v0, h, tEnd, outEvery);
    // The reference's clock runs dt ahead: it reads the response at t - dt.
    const double dt = mech.param("dt") * 1e-3;
    const B9Trace full = integrate(S, pulse, torso_v0, h, tEnd + std::max(0.0, -dt) + 1e-3, outEvery);
    B9Trace out;
    for (size_t k = 0; k < full.t.size() && full.t[k] <= tEnd + 1e-12; ++k) {
        out.t.push_back(full.t[k]);
        for (auto c : {&B9Trace::az, &B9Trace::ax, &B9Trace::rot, &B9Trace::slide, &B9Trace::force, &B9Trace::rate})
            (out.*c).push_back(interpHeld(full.t, full.*c, full.t[k] - dt));
    }
    return out;
}

double calcB9RmsChange(const B9Trace& a, const B9Trace& b) {
    double sum = 0;
    for (const auto& [x, y] : {std::pair{&a.az, &b.az}, std::pair{&a.ax, &b.ax}, std::pair{&a.rot, &b.rot}}) {
        double sd = 0, sb = 0;
        for (size_t k = 0; k < std::min(x->size(), y->size()); ++k) {
            sd += ((*x)[k] - (*y)[k]) * ((*x)[k] - (*y)[k]);
            sb += (*y)[k] * (*y)[k];
        }
        sum += sb > 0 ? sd / sb : 0;
    }
    return std::sqrt(sum / 3);
}

B9Draw drawB9(const ModelSpec& model, const VdtPulse& pulse, const std::string& id, std::mt19937_64& g,
              const B9Trace& nominal, double min_rms) {
    B9Draw d;
    const double tEnd = nominal.t.back();
    const int every = nominal.t.size() > 1 ? static_cast<int>(std::lround((nominal.t[1] - nominal.t[0]) / 1e-5)) : 10;
    const double cNP = pinLaw(model, "NP").c;
    d.attempts = redrawVdt(id, min_rms, [&]() {
        d.mechanism = makeB9Mechanism(id, g, nominal, cNP);
        d.clean = solveB9(model, pulse, d.mechanism, 0, 1e-5, tEnd, every);
        return d.rms_change = calcB9RmsChange(d.clean, nominal);
    });
    return d;
}

}  // namespace neckval::truth
