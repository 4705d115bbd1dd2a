#include "truth/vdt_truth.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "truth/model_read.h"
#include "truth/util.h"

namespace neckval::truth {
namespace {

using cplx = std::complex<double>;
const cplx I(0, 1);

double dot(cplx a, cplx b) { return (std::conj(a) * b).real(); }
double scalarOf(const ModelSpec& m, const std::string& name, double fallback = NAN) {
    return readScalar(m, name, "vdt truth", fallback);
}
// A planar point (x, y) of a 3-vector parameter.
cplx pointOf(const ModelSpec& m, const std::string& name) {
    const auto& v = readVector(m, name, "vdt truth", 2);
    return {v[0], v[1]};
}
// The planar (about z) inertia of a body: a scalar, or Izz of three.
double inertiaOf(const ModelSpec& m, const std::string& body) {
    const auto& v = m.params.at(body + ".inertia").value;
    return v.size() == 3 ? v[2] : v.at(0);
}

// The ATB flexure's and the Voigt slip's coefficients (SI), typed as the
// seed writes them: tau = k1 th + k2 th|th| + k3 th^3 + c om; F = k1 x + k2 x|x| + c1 v + c2 v|v|.
struct Flexure {
    double k1 = 0, k2 = 0, k3 = 0, c = 0;
    double elastic(double th) const { return k1 * th + k2 * th * std::abs(th) + k3 * th * th * th; }
    double energy(double th) const { return k1 * th * th / 2 + k2 * std::abs(th) * th * th / 3 + k3 * th * th * th * th / 4; }
};
struct Slip {
    double k1 = 0, k2 = 0, c1 = 0, c2 = 0;
    double elastic(double x) const { return k1 * x + k2 * x * std::abs(x); }
    double energy(double x) const { return k1 * x * x / 2 + k2 * std::abs(x) * x * x / 3; }
};
Flexure flexureOf(const ModelSpec& m, const std::string& joint) {
    Flexure f;
    for (const auto& l : m.laws)
        if (l.joint == joint && l.type == "atb_flexure") {
            f.k1 = scalarOf(m, joint + ".k1");
            f.k2 = scalarOf(m, joint + ".k2", 0);
            f.k3 = scalarOf(m, joint + ".k3", 0);
            f.c = scalarOf(m, joint + ".c", 0);
            return f;
        }
    return f;  // no law: a free pin
}
Slip slipOf(const ModelSpec& m, const std::string& joint) {
    Slip s;
    for (const auto& l : m.laws)
        if (l.joint == joint && l.type == "voigt_slip") {
            s.k1 = scalarOf(m, joint + ".slip_k1");
            s.k2 = scalarOf(m, joint + ".slip_k2", 0);
            s.c1 = scalarOf(m, joint + ".slip_c1", 0);
            s.c2 = scalarOf(m, joint + ".slip_c2", 0);
            return s;
        }
    return s;
}

// Everything the right-hand side needs, resolved once from the model and the mechanism.
struct Setup {
    std::string id;
    const Mechanism* mech = nullptr;
    cplx gravity;                               // world gravity vector
    double mN = 0, JN = 0, JH = 0;              // neck mass and inertia, head central inertia (of its own mass)
    cplx cN, ax, pH;                            // neck centre, slip axis (neck frame), HN in the neck frame
    std::vector<std::pair<double, cplx>> head;  // head particles (mass, position in the head frame); [0] is the cg
    bool free[3] = {true, true, true};          // q1, s, q2
    double q0[3] = {0, 0, 0};
    Flexure np, hn;
    Slip slip;
    // Mechanism sizes (SI).
    double kScale = 1, cScale = 1;
    double friction = 0;                // N, dry friction on the slip
    double stopDepth = 0, kStop = 0;    // m (compression beyond which), N/m
    double c2Added = 0;                 // N s^2/m^2
    double stiffness(double t) const {  // factor on every elastic law at time t
        if (id != "stiffness_decay") return kScale;
        const double t0 = mech->param("t0") * 1e-3, r = mech->param("ratio"), tau = mech->param("tau") * 1e-3;
        return t <= t0 ? 1.0 : r + (1 - r) * std::exp(-(t - t0) / tau);
    }
    double damping(double t) const {  // factor on every linear damper at time t
        if (id != "damping_ramp") return cScale;
        const double f = mech->param("factor"), t0 = mech->param("t0") * 1e-3;
        return 1 + (f - 1) * std::clamp(t, 0.0, t0) / t0;
    }
};

Setup makeSetup(const ModelSpec& m, const Mechanism& mech) {
    Setup s;
    s.id = mech.id;
    s.mech = &mech;
    const auto& gv = m.params.at("gravity").value;
    s.gravity = {gv.at(0), gv.at(1)};
    const BodySpec* neck = m.bodyByJoint("NP");
    const BodySpec* head = m.bodyByJoint("HN");
    if (!neck || !head || neck->joint != "pin_slider" || head->joint != "pin" || head->parent != neck->name)
        throw std::invalid_argument("vdt truth: the model is not a torso - neck (pin_slider NP) - head (pin HN) chain");
    s.mN = scalarOf(m, neck->name + ".mass");
    s.JN = inertiaOf(m, neck->name);
    s.cN = pointOf(m, neck->name + ".com");
    s.ax = pointOf(m, neck->name + ".axis");
    s.ax /= std::abs(s.ax);
    s.pH = pointOf(m, head->name + ".p_parent");
    if (std::abs(pointOf(m, neck->name + ".p_parent")) > 0 || std::abs(pointOf(m, neck->name + ".p_child")) > 0 ||
        std::abs(pointOf(m, head->name + ".p_child")) > 0)
        throw std::invalid_argument("vdt truth: joints off the body origins are not derived here");
    s.JH = inertiaOf(m, head->name);
    s.head = {{scalarOf(m, head->name + ".mass"), pointOf(m, head->name + ".com")}};
    s.free[0] = !isLocked(*neck, "rotation");
    s.free[1] = !isLocked(*neck, "translation");
    s.free[2] = !isLocked(*head, "rotation");
    s.q0[0] = scalarOf(m, neck->name + ".q0", 0);
    s.q0[1] = scalarOf(m, neck->name + ".x0", 0);
    s.q0[2] = scalarOf(m, head->name + ".q0", 0);
    s.np = flexureOf(m, "NP");
    s.hn = flexureOf(m, "HN");
    s.slip = slipOf(m, "NP");
    const std::string& id = mech.id;
    if (id == "scales") {
        s.kScale = mech.param("stiffness");
        s.cScale = mech.param("damping");
    } else if (id == "added_head_mass") {
        // A second particle on the head's x axis, dx beyond its centre of mass.
        s.head.push_back({mech.param("mass"), s.head[0].second + mech.param("dx") * 1e-3});
    } else if (id == "quadratic_damping") {
        s.c2Added = mech.param("c2");
    } else if (id == "coulomb_friction") {
        s.friction = mech.param("force");
    } else if (id == "slip_stop") {
        s.stopDepth = mech.param("depth") * 1e-3;
        s.kStop = mech.param("k");
    } else if (id == "rotation_free") {
        // Both pins freed (the slip kept), each with its own flexure law scaled.
        s.free[0] = s.free[2] = true;
        const double f = mech.param("factor");
        for (Flexure* x : {&s.np, &s.hn}) x->k1 *= f, x->k2 *= f, x->k3 *= f;
    }
    return s;
}

// What one evaluation gives besides the derivative.
struct Outputs {
    double az = 0, ax = 0, force = 0, energy = 0;
};

constexpr int kN = 8;  // q1 s q2 u1 v u2 W_explicit W_dissipated

// tSeg: a time inside the pulse segment of this step (the slope is piecewise constant; its
// jumps fall on step ends, where a stage at the end would read the next segment's).
void evaluate(const Setup& S, const VdtPulse& P, double t, double tSeg, const double* y, double* dy, Outputs* out) {
    const double q1 = y[0], s = y[1], q2 = y[2];
    const double u[3] = {S.free[0] ? y[3] : 0, S.free[1] ? y[4] : 0, S.free[2] ? y[5] : 0};
    const double ab = P.accel(t);
    const cplx geff = S.gravity - I * ab, geffDot = -I * P.slope(tSeg);
    const cplx E1 = std::exp(I * q1), E12 = std::exp(I * (q1 + q2));
    const double w12 = u[0] + u[2];
    // Bodies as particles with partials V[j] and bias acceleration a0.
    struct Particle {
        double m;
        cplx r, V[3], a0;
    };
    std::vector<Particle> ps;
    const cplx rN = (s * S.ax + S.cN) * E1;
    ps.push_back({S.mN, rN, {I * rN, S.ax * E1, 0.0}, 2.0 * I * u[0] * u[1] * S.ax * E1 - u[0] * u[0] * rN});
    const cplx rH = (s * S.ax + S.pH) * E1;
    for (const auto& [m, d] : S.head) {
        const cplx dE = d * E12;
        ps.push_back({m, rH + dE, {I * rH + I * dE, S.ax * E1, I * dE}, 2.0 * I * u[0] * u[1] * S.ax * E1 - u[0] * u[0] * rH - w12 * w12 * dE});
    }
    // Angular: neck {1, 0, 0}, head {1, 0, 1}.
    const double wN[3] = {1, 0, 0}, wH[3] = {1, 0, 1};
    double M[3][3] = {}, r[3] = {};
    for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
            for (const auto& p : ps) M[j][k] += p.m * dot(p.V[j], p.V[k]);
            M[j][k] += S.JN * wN[j] * wN[k] + S.JH * wH[j] * wH[k];
        }
        for (const auto& p : ps) r[j] += p.m * dot(p.V[j], geff) - p.m * dot(p.V[j], p.a0);
    }
    // Joint laws, resistive of their own coordinate.
    const double ks = S.stiffness(t), cs = S.damping(t);
    const double thN = q1, thH = q2, x = s, omN = u[0], omH = u[2], v = u[1];
    const double tauNPel = ks * S.np.elastic(thN), tauNPd = cs * S.np.c * omN;
    const double tauHNel = ks * S.hn.elastic(thH), tauHNd = cs * S.hn.c * omH;
    const double Fel = ks * S.slip.elastic(x);
    const double Fd = cs * S.slip.c1 * v + (S.slip.c2 + S.c2Added) * v * std::abs(v);
    const double over = -x - S.stopDepth;  // compression beyond the stop
    const double Fstop = S.kStop > 0 && over > 0 ? -S.kStop * over : 0;
    const double Ffr = S.friction * std::tanh(v / 0.005);
    if (S.free[0]) r[0] -= tauNPel + tauNPd;
    if (S.free[1]) r[1] -= Fel + Fd + Fstop + Ffr;
    if (S.free[2]) r[2] -= tauHNel + tauHNd;
    // Reduced system: the free coordinates only (Gaussian elimination, partial pivoting).
    int idx[3], n = 0;
    for (int j = 0; j < 3; ++j)
        if (S.free[j]) idx[n++] = j;
    double A[3][4];
    for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) A[a][b] = M[idx[a]][idx[b]];
        A[a][n] = r[idx[a]];
    }
    for (int c = 0; c < n; ++c) {
        int piv = c;
        for (int a = c + 1; a < n; ++a)
            if (std::abs(A[a][c]) > std::abs(A[piv][c])) piv = a;
        for (int b = 0; b <= n; ++b) std::swap(A[c][b], A[piv][b]);
        for (int a = c + 1; a < n; ++a) {
            const double f = A[a][c] / A[c][c];
            for (int b = c; b <= n; ++b) A[a][b] -= f * A[c][b];
        }
    }
    double ud[3] = {0, 0, 0}, sol[3];
    for (int a = n - 1; a >= 0; --a) {
        double acc = A[a][n];
        for (int b = a + 1; b < n; ++b) acc -= A[a][b] * sol[b];
        sol[a] = acc / A[a][a];
    }
    for (int a = 0; a < n; ++a) ud[idx[a]] = sol[a];
    for (int j = 0; j < 3; ++j) {
        dy[j] = u[j];
        dy[3 + j] = ud[j];
    }
    // Explicit time dependence of V = -sum m dot(g_eff, r) (the pulse), and the dissipated power.
    double dVdt = 0;
    for (const auto& p : ps) dVdt -= p.m * dot(geffDot, p.r);
    dy[6] = dVdt;
    dy[7] = tauNPd * omN + tauHNd * omH + (Fd + Ffr) * v;
    if (out) {
        const auto& cg = ps[1];  // the head's own centre (where the sensor is)
        cplx a = cg.a0;
        for (int j = 0; j < 3; ++j) a += cg.V[j] * ud[j];
        out->az = ab + a.imag();
        out->ax = a.real();
        out->force = -(Fel + Fd);
        double T = 0, V = 0;
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) T += 0.5 * M[j][k] * u[j] * u[k];
        for (const auto& p : ps) V -= p.m * dot(geff, p.r);
        if (S.free[0]) V += ks * S.np.energy(thN);
        if (S.free[2]) V += ks * S.hn.energy(thH);
        if (S.free[1]) V += ks * S.slip.energy(x) + (over > 0 ? 0.5 * S.kStop * over * over : 0);
        out->energy = T + V;
    }
}

VdtTrace solve(const Setup& S, const VdtPulse& P, double h, double tEnd, int outEvery) {
    double y[kN] = {S.q0[0], S.q0[1], S.q0[2], 0, 0, 0, 0, 0};
    VdtTrace tr;
    auto record = [&](double t) {
        double dy[kN];
        Outputs o;
        evaluate(S, P, t, t, y, dy, &o);
        tr.t.push_back(t);
        tr.az.push_back(o.az);
        tr.ax.push_back(o.ax);
        tr.rot.push_back(-(y[0] + y[2] - S.q0[0] - S.q0[2]));
        tr.slide.push_back(y[1]);
        tr.force.push_back(o.force);
        tr.energy.push_back(o.energy);
        tr.work_explicit.push_back(y[6]);
        tr.dissipated.push_back(y[7]);
    };
    record(0);
    const int n = static_cast<int>(std::lround(tEnd / h));
    double k1[kN], k2[kN], k3[kN], k4[kN], tmp[kN];
    for (int k = 0; k < n; ++k) {
        const double t = k * h;
        const double tSeg = t + 0.5 * h;
        evaluate(S, P, t, tSeg, y, k1, nullptr);
        for (int i = 0; i < kN; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
        evaluate(S, P, t + 0.5 * h, tSeg, tmp, k2, nullptr);
        for (int i = 0; i < kN; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
        evaluate(S, P, t + 0.5 * h, tSeg, tmp, k3, nullptr);
        for (int i = 0; i < kN; ++i) tmp[i] = y[i] + h * k3[i];
        evaluate(S, P, t + h, tSeg, tmp, k4, nullptr);
        for (int i = 0; i < kN; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        if ((k + 1) % outEvery == 0) record((k + 1) * h);
    }
    return tr;
}

// How each truth differs from what the diagnosis fits (Simbody, rk-merson
// at accuracy 1e-5, the catalog's effect edits of the model spec).
const char* kCommon = "own RK4 (h = 10 us) on hand-derived planar torso-neck-head equations, pulse linear between samples, not Simbody; ";

Mechanism makeMechanism(const std::string& id, std::mt19937_64& g, const VdtTrace& nominal) {
    Mechanism m;
    m.id = id;
    m.expected = id;
    m.kind = "in_catalog";
    m.params = drawVdtSizes(id, g, nominal.slide, nominal.force);
    std::string d;
    if (id == "none") {
        m.kind = "none";
        d = "the case's variant as written";
    } else if (id == "stiffness_decay") {
        d = "every elastic law (the slip's k1 x + k2 x|x|) scaled by r + (1 - r) exp(-(t - t0) / tau) after t0";
    } else if (id == "damping_ramp") {
        d = "every linear damper (the slip's c1) c(t) = c0 (1 + (f - 1) min(t, t0) / t0)";
    } else if (id == "quadratic_damping") {
        d = "c2 v|v| added to the slip's force";
    } else if (id == "time_offset") {
        d = "the response read at t - dt from the integrated truth, held before impact";
    } else if (id == "gravity_offset") {
        d = "the head sensor reads specific force (a - g: +1 g at rest), the model's channel is d2z/dt2";
    } else if (id == "scales") {
        m.kind = "parameter_only";
        m.expected = "recalibrate";
        d = "the slip's stiffness (k1, k2) and damping (c1) scaled (the case's free scales): a recalibration";
    } else if (id == "added_head_mass") {
        m.kind = "parameter_only";
        m.expected = "recalibrate";
        d = "a second particle on the head's x axis; with L7's rotations locked M x'' = -M c g0 - F(x, x'), so it is "
            "exactly k1, k2, c1 scaled by M / (M + dm): a recalibration (test_hidden_effects' Mimicry closed form)";
    } else if (id == "coulomb_friction") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        d = "dry friction F tanh(v / 5 mm/s) on the slip (no catalog effect)";
    } else if (id == "slip_stop") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        d = "a linear compression stop on the slip beyond a depth (the neck bottoming out; no catalog effect)";
    } else if (id == "rotation_free") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        m.params = {{"factor", logUni(g, 0.003, 0.3)}};
        d = "an extra degree of freedom: the NP and HN rotations the variant locks are free, each with the model's "
            "flexure law scaled by the factor (the head's cg is 23 mm forward of HN, so the pulse pitches it)";
    } else {
        throw std::invalid_argument("unknown VDT truth mechanism '" + id + "'");
    }
    m.differs = std::string(kCommon) + d;
    return m;
}

}  // namespace

std::vector<std::pair<std::string, double>> drawVdtSizes(const std::string& id, std::mt19937_64& g,
                                                         const std::vector<double>& slide,
                                                         const std::vector<double>& force) {
    if (id == "stiffness_decay") return {{"t0", uni(g, 12.5, 225)}, {"ratio", logUni(g, 1e-3, 0.9)}, {"tau", logUni(g, 1, 40)}};
    if (id == "damping_ramp") return {{"factor", logUni(g, 1.1, 10)}, {"t0", uni(g, 12.5, 250)}};
    if (id == "quadratic_damping") return {{"c2", logUni(g, 1, 1e4)}};
    if (id == "time_offset") return {{"dt", uni(g, -10, 10)}};
    if (id == "scales") return {{"stiffness", uni(g, 0.6, 1.6)}, {"damping", uni(g, 0.6, 1.6)}};
    if (id == "added_head_mass") return {{"mass", logUni(g, 0.05, 2)}, {"dx", uni(g, -50, 50)}};
    if (id == "coulomb_friction") return {{"force", peakAbs(force) * logUni(g, 0.01, 0.1)}};
    if (id == "slip_stop") {
        // The stop at 60-90 % of the nominal peak compression, 0.5-5 times the secant stiffness there.
        double xPk = 0, fPk = 0;
        for (size_t k = 0; k < slide.size(); ++k)
            if (-slide[k] > xPk) xPk = -slide[k], fPk = force[k];
        return {{"depth", xPk * 1e3 * uni(g, 0.6, 0.9)}, {"k", (xPk > 0 ? fPk / xPk : 1e4) * logUni(g, 0.5, 5)}};
    }
    return {};
}

double VdtPulse::accel(double x) const {
    if (x <= t.front()) return a.front();
    if (x >= t.back()) return a.back();
    return interpHeld(t, a, x);
}
double VdtPulse::slope(double x) const {
    if (x < t.front() || x >= t.back()) return 0;
    // The segment containing x (right-continuous at samples; RK4's stages never sit on one but at step ends).
    const size_t i = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
    return (a[i] - a[i - 1]) / (t[i] - t[i - 1]);
}

VdtPulse loadVdtPulse(const CaseSpec& cs) {
    const std::string path = cs.dir + "/" + cs.input.file;
    std::ifstream f(path);
    if (!f) throw std::invalid_argument("vdt truth: cannot read " + path);
    std::string line;
    int col = -1;
    VdtPulse p;
    while (std::getline(f, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        if (col < 0) {  // the header: "time [s],chest_accel_z [g]"
            for (size_t k = 0; k < cells.size(); ++k)
                if (cells[k].rfind(cs.input.column + " ", 0) == 0 || cells[k] == cs.input.column) col = static_cast<int>(k);
            if (col < 0 || cells.at(col).find("[g]") == std::string::npos || cells.at(0).find("[s]") == std::string::npos)
                throw std::invalid_argument("vdt truth: " + path + " has no column '" + cs.input.column + " [g]' after 'time [s]'");
            continue;
        }
        p.t.push_back(std::stod(cells.at(0)));
        p.a.push_back(std::stod(cells.at(static_cast<size_t>(col))));
    }
    const auto& gv = cs.model.params.at("gravity").value;
    const double g0 = std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
    // In g; an accelerometer reads a - g (free fall 0): a = (c - 1) g0 along up.
    const double shift = cs.input.measure == "accelerometer" ? -1.0 : 0.0;
    for (double& a : p.a) a = (a + shift) * g0;
    if (p.t.size() < 2) throw std::invalid_argument("vdt truth: " + path + " has fewer than 2 samples");
    return p;
}

const std::vector<std::string>& listVdtMechanisms(const std::string& kind) {
    static const std::map<std::string, std::vector<std::string>> m = {
        {"none", {"none"}},
        {"in_catalog", {"stiffness_decay", "damping_ramp", "quadratic_damping", "time_offset", "gravity_offset"}},
        {"parameter_only", {"scales", "added_head_mass"}},
        {"out_of_catalog", {"coulomb_friction", "slip_stop", "rotation_free"}},
    };
    const auto it = m.find(kind);
    if (it == m.end()) throw std::invalid_argument("unknown truth kind '" + kind + "'");
    return it->second;
}

VdtTrace solveVdt(const ModelSpec& model, const VdtPulse& pulse, const Mechanism& mech, double h, double tEnd,
                  int outEvery) {
    const Setup S = makeSetup(model, mech);
    if (mech.id == "gravity_offset") {
        VdtTrace tr = solve(S, pulse, h, tEnd, outEvery);
        const auto& gv = model.params.at("gravity").value;
        for (double& a : tr.az) a -= gv.at(1);  // specific force: a - g, +g0 along up
        return tr;
    }
    if (mech.id != "time_offset") return solve(S, pulse, h, tEnd, outEvery);
    // The reference's clock runs dt ahead of the model's: it reads the
    // response at t - dt (held before impact and after the end).
    const double dt = mech.param("dt") * 1e-3;
    const VdtTrace full = solve(S, pulse, h, tEnd + std::max(0.0, -dt) + 1e-3, outEvery);
    VdtTrace out;
    for (size_t k = 0; k < full.t.size() && full.t[k] <= tEnd + 1e-12; ++k) {
        const double x = full.t[k] - dt;
        out.t.push_back(full.t[k]);
        out.az.push_back(interpHeld(full.t, full.az, x));
        out.ax.push_back(interpHeld(full.t, full.ax, x));
        out.rot.push_back(interpHeld(full.t, full.rot, x));
        out.slide.push_back(interpHeld(full.t, full.slide, x));
        out.force.push_back(interpHeld(full.t, full.force, x));
    }
    return out;
}

double calcVdtRmsChange(const VdtTrace& a, const VdtTrace& b) {
    double sd = 0, sb = 0;
    for (size_t k = 0; k < std::min(a.az.size(), b.az.size()); ++k) {
        sd += (a.az[k] - b.az[k]) * (a.az[k] - b.az[k]);
        sb += b.az[k] * b.az[k];
    }
    return std::sqrt(sd / sb);
}

VdtDraw drawVdt(const ModelSpec& model, const VdtPulse& pulse, const std::string& id, std::mt19937_64& g,
                const VdtTrace& nominal, double min_rms) {
    VdtDraw d;
    const double tEnd = nominal.t.back();
    const int every = nominal.t.size() > 1 ? static_cast<int>(std::lround((nominal.t[1] - nominal.t[0]) / 1e-5)) : 10;
    d.attempts = redrawVdt(id, min_rms, [&]() {
        d.mechanism = makeMechanism(id, g, nominal);
        d.clean = solveVdt(model, pulse, d.mechanism, 1e-5, tEnd, every);
        return d.rms_change = calcVdtRmsChange(d.clean, nominal);
    });
    return d;
}

}  // namespace neckval::truth
