#include "truth/biosid_truth.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <stdexcept>

#include "truth/util.h"

namespace neckval::truth {
namespace {

using cplx = std::complex<double>;
constexpr double kDeg = M_PI / 180.0;

// Seed 003 eq. 9 and 11, SI (the same numbers test_biosid_independent checks
// against the model file).
struct Seed003 {
    double l5 = 1.905, l6 = 0.0762, l7 = 0.070, l8 = 0.0, l9 = 0.140, l10 = 0.0, l11 = 0.051, l12 = 0.0;
    double mB = 1.210, mC = 4.498, JB = 0.0029, JC = 0.0159;
    double g = 9.80665;
    double q0 = 3.44 * kDeg;
};
// Seed 003 simulation 2, both joints.
constexpr double kK1 = 2.5 / kDeg, kK2 = 20.0 / kDeg, kBreak = 40 * kDeg, kC = 0.049 / kDeg;

double sgn(double x) { return (x > 0) - (x < 0); }

// Elastic loading curve: odd, slope k1 up to the break, k2 beyond.
double loading(double th, double k1, double k2, double brk) {
    const double a = std::abs(th);
    return sgn(th) * (a <= brk ? k1 * a : k1 * brk + k2 * (a - brk));
}

// The last loading point of a joint with memory.
struct Anchor {
    double th = 0, e = 0;
};

// Everything the right-hand side needs, resolved from the mechanism once.
struct Setup {
    const Mechanism& m;
    std::string id;
    double k2HN = kK2, k2NP = kK2, brk = kBreak;
    double kScaleHN = 1, kScaleNP = 1, cScale = 1;
    std::vector<std::pair<double, cplx>> headPoints;  // (mass, position in the head frame)
    double JC = 0;
    explicit Setup(const Mechanism& mech) : m(mech), id(mech.id) {}
};

double stiffnessFactor(const Setup& s, double t) {
    if (s.id != "stiffness_decay") return 1;
    const double t0 = s.m.param("t0") * 1e-3, r = s.m.param("ratio"), tau = s.m.param("tau") * 1e-3;
    return t <= t0 ? 1.0 : r + (1 - r) * std::exp(-(t - t0) / tau);
}
double dampingFactor(const Setup& s, double t) {
    if (s.id != "damping_ramp") return s.cScale;
    const double f = s.m.param("factor"), t0 = s.m.param("t0") * 1e-3;
    return 1 + (f - 1) * std::clamp(t, 0.0, t0) / t0;
}

// The elastic torque of a joint at angle th, rate om, from its anchor.
double elastic(const Setup& s, bool hn, double th, double om, const Anchor& a) {
    const double k2 = hn ? s.k2HN : s.k2NP;
    const double L = loading(th, kK1, k2, s.brk);
    if (s.id == "hysteresis") {
        // Loading follows L; unloading leaves it along a steep line (slope
        // kh = 8 k1) from the last loading point, down to the lower curve
        // U = r L, never above L.
        if (th * om >= 0) return L;
        const double r = s.m.param("ratio");
        const double U = r * L;
        if (sgn(a.th) != sgn(th)) return th > 0 ? std::min(U, L) : std::max(U, L);
        const double line = a.e - 8 * kK1 * (a.th - th);
        const double e = th > 0 ? std::max(line, U) : std::min(line, U);
        return th > 0 ? std::min(e, L) : std::max(e, L);
    }
    if (s.id == "hysteresis_smooth") {
        // Below the last peak |th_a| on its side, a power curve from the
        // origin to (th_a, L(th_a)) with exponent n = 1 / ratio > 1 (a
        // concave-up unloading, no steep line), also on reloading.
        if (sgn(a.th) != sgn(th) || std::abs(th) >= std::abs(a.th)) return L;
        const double n = 1 / s.m.param("ratio");
        return sgn(th) * std::abs(a.e) * std::pow(std::abs(th) / std::abs(a.th), n);
    }
    return L;
}
bool isLoading(const Setup& s, double th, double om, const Anchor& a) {
    if (s.id == "hysteresis_smooth") return sgn(a.th) != sgn(th) || std::abs(th) >= std::abs(a.th);
    return th * om >= 0;
}

// Resistive torque of joint HN (hn = true) or NP.
double torque(const Setup& s, bool hn, double t, double th, double om, const Anchor& a) {
    double tau = elastic(s, hn, th, om, a) * stiffnessFactor(s, t) * (hn ? s.kScaleHN : s.kScaleNP);
    tau += kC * dampingFactor(s, t) * om;
    if (s.id == "coulomb_friction") tau += s.m.param("torque") * std::tanh(om / 0.02);  // smoothed below 0.02 rad/s
    if (s.id == "rotational_quadratic_damping") tau += s.m.param("c2") * om * std::abs(om);
    if (hn && s.id == "joint_stop") {
        const double ex = std::abs(th) - s.m.param("angle") * kDeg;
        if (ex > 0) tau += sgn(th) * s.m.param("k") / kDeg * ex;
    }
    return tau;
}

Setup makeSetup(const Mechanism& m) {
    Setup s(m);
    const Seed003 seed;
    s.headPoints = {{seed.mC, cplx(seed.l11, seed.l12)}};
    s.JC = seed.JC;
    if (m.id == "bilinear_stiffness") {
        s.k2HN = s.k2NP = kK1 * m.param("ratio");
        s.brk = m.param("break") * kDeg;
    } else if (m.id == "upper_joint_compliance") {
        s.kScaleHN = m.param("factor");
    } else if (m.id == "scales") {
        s.kScaleHN = s.kScaleNP = m.param("stiffness");
        s.cScale = m.param("damping");
    } else if (m.id == "added_head_mass") {
        // A particle on the head's x axis, dx beyond its centre of mass.
        s.headPoints.push_back({m.param("mass"), cplx(seed.l11 + m.param("dx") * 1e-3, seed.l12)});
    } else if (m.id == "head_inertia") {
        s.JC *= m.param("factor");  // the head's mass redistributed about its centre: same mass and centre
    }
    return s;
}

Trace solve(const BaseDrive& drive, const Setup& S, double h, double tEnd, int outEvery) {
    const Seed003 s;
    const cplx dP(s.l5, s.l6), dB(s.l7, s.l8), dQ(s.l9, s.l10);
    const cplx I(0, 1);
    auto dot = [](cplx a, cplx b) { return (std::conj(a) * b).real(); };
    Anchor aHN, aNP;
    // y = {q1, q2, u1, u2}.
    auto deriv = [&](double t, const double* y, double* dy) {
        const double q1 = y[0], q2 = y[1], u1 = y[2], u2 = y[3];
        const double q3 = drive.calcAngle(t), W = drive.calcRate(t), Wd = drive.calcAngularAccel(t);
        const cplx E1 = std::exp(I * q1), E2 = std::exp(I * q2), E3 = std::exp(I * q3);
        const cplx aP = (I * Wd - W * W) * dP * E3;
        const cplx vB2 = I * dB * E2, aB0 = aP - u2 * u2 * dB * E2;
        const double tauHN = torque(S, true, t, q1 - q2, u1 - u2, aHN);
        const double tauNP = torque(S, false, t, q2 - q3, u2 - W, aNP);
        double M11 = S.JC, M12 = 0, M22 = s.mB * std::norm(dB) + s.JB;
        double r1 = -tauHN, r2 = s.mB * s.g * dot(vB2, 1.0) + tauHN - tauNP - s.mB * dot(vB2, aB0);
        for (const auto& [m, d] : S.headPoints) {
            const cplx v1 = I * d * E1, v2 = I * dQ * E2;
            const cplx a0 = aP - u2 * u2 * dQ * E2 - u1 * u1 * d * E1;  // with u' = 0
            M11 += m * std::norm(d);
            M12 += m * dot(v1, v2);
            M22 += m * std::norm(dQ);
            r1 += m * s.g * dot(v1, 1.0) - m * dot(v1, a0);
            r2 += m * s.g * dot(v2, 1.0) - m * dot(v2, a0);
        }
        setStateDerivative(u1, u2, M11, M12, M22, r1, r2, dy);
    };
    const double W0 = drive.calcRate(0);
    double y[4] = {s.q0, s.q0, W0, W0};
    Trace out;
    auto record = [&](double t) {
        out.t.push_back(t);
        out.hp.push_back(-(y[0] - drive.calcAngle(t)));
        out.hn.push_back(-torque(S, true, t, y[0] - y[1], y[2] - y[3], aHN));
    };
    auto updateAnchors = [&](double t) {
        const double thHN = y[0] - y[1], omHN = y[2] - y[3];
        const double thNP = y[1] - drive.calcAngle(t), omNP = y[3] - drive.calcRate(t);
        if (isLoading(S, thHN, omHN, aHN)) aHN = {thHN, loading(thHN, kK1, S.k2HN, S.brk)};
        if (isLoading(S, thNP, omNP, aNP)) aNP = {thNP, loading(thNP, kK1, S.k2NP, S.brk)};
    };
    record(0);
    const int n = static_cast<int>(std::lround(tEnd / h));
    for (int k = 0; k < n; ++k) {
        stepRk4(deriv, k * h, h, y);
        updateAnchors((k + 1) * h);
        if ((k + 1) % outEvery == 0) record((k + 1) * h);
    }
    return out;
}

}  // namespace

void setStateDerivative(double u1, double u2, double M11, double M12, double M22, double r1, double r2, double* dy) {
    const double det = M11 * M22 - M12 * M12;
    dy[0] = u1;
    dy[1] = u2;
    dy[2] = (M22 * r1 - M12 * r2) / det;
    dy[3] = (M11 * r2 - M12 * r1) / det;
}

void stepRk4(const Derivative4& f, double t, double h, double* y) {
    double k1[4], k2[4], k3[4], k4[4], tmp[4];
    f(t, y, k1);
    for (int i = 0; i < 4; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
    f(t + 0.5 * h, tmp, k2);
    for (int i = 0; i < 4; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
    f(t + 0.5 * h, tmp, k3);
    for (int i = 0; i < 4; ++i) tmp[i] = y[i] + h * k3[i];
    f(t + h, tmp, k4);
    for (int i = 0; i < 4; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

double Mechanism::param(const std::string& name) const {
    for (const auto& [n, v] : params)
        if (n == name) return v;
    throw std::invalid_argument("truth mechanism '" + id + "' has no parameter '" + name + "'");
}

const std::vector<std::string>& listMechanisms(const std::string& kind) {
    static const std::map<std::string, std::vector<std::string>> m = {
        {"none", {"none"}},
        {"in_catalog", {"stiffness_decay", "damping_ramp", "bilinear_stiffness", "hysteresis", "hysteresis_smooth", "added_head_mass", "time_offset", "upper_joint_compliance", "rotational_quadratic_damping"}},
        {"parameter_only", {"scales"}},
        {"out_of_catalog", {"coulomb_friction", "joint_stop", "head_inertia"}},
    };
    const auto it = m.find(kind);
    if (it == m.end()) throw std::invalid_argument("unknown truth kind '" + kind + "'");
    return it->second;
}

Trace solveBiosid(const BaseDrive& drive, const Mechanism& m, double h, double tEnd, int outEvery) {
    const Setup S = makeSetup(m);
    if (m.id != "time_offset") return solve(drive, S, h, tEnd, outEvery);
    // The reference's clock runs dt ahead of the model's: it reads the
    // response at t - dt (held before impact and after the end).
    const double dt = m.param("dt") * 1e-3;
    const Trace full = solve(drive, S, h, tEnd + std::max(0.0, -dt) + 1e-3, outEvery);
    Trace out;
    for (size_t k = 0; k < full.t.size() && full.t[k] <= tEnd + 1e-12; ++k) {
        out.t.push_back(full.t[k]);
        out.hp.push_back(interpHeld(full.t, full.hp, full.t[k] - dt));
        out.hn.push_back(interpHeld(full.t, full.hn, full.t[k] - dt));
    }
    return out;
}

}  // namespace neckval::truth
