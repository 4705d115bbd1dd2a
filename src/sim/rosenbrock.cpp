#include "sim/rosenbrock.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace neckval {
using namespace SimTK;

namespace {

// ROS34PW2, Rang & Angermann 2005 (BIT 45:761, Table 2.2), the untransformed
// coefficients: alpha (stage arguments), gamma (the J terms), b (order 3),
// bhat (order 2). Stiffly accurate: b_i = alpha_4i + gamma_4i, b_4 = gamma.
constexpr double kGamma = 4.3586652150845900e-01;
constexpr double kAlpha[4][4] = {{0, 0, 0, 0},
                                 {8.7173304301691801e-01, 0, 0, 0},
                                 {8.4457060015369423e-01, -1.1299064236484185e-01, 0, 0},
                                 {0, 0, 1, 0}};
constexpr double kGam[4][4] = {{0, 0, 0, 0},
                               {-8.7173304301691801e-01, 0, 0, 0},
                               {-9.0338057013044082e-01, 5.4180672388095326e-02, 0, 0},
                               {2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0}};
constexpr double kB[4] = {2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00, kGamma};
constexpr double kBhat[4] = {3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01, 2.1793326075422950e-01};

}  // namespace

struct RosenbrockWIntegrator::Impl {
    const MultibodySystem& sys;
    double acc, tEnd;
    State s;                    // the current (accepted) state, realized through Acceleration
    State w;                    // scratch state for evaluations
    std::vector<int> qix, uix;  // free q and u indices
    int nq = 0, nu = 0, nz = 0, n = 0;
    Eigen::VectorXd y, f0, ytmp, ftmp, y1, err;
    // The Jacobian's pieces on the free mobilities: M, K, D (nu x nu).
    Eigen::MatrixXd M, K, D;
    Eigen::LDLT<Eigen::MatrixXd> ldlt;  // of S = M + h gamma D + (h gamma)^2 K
    Eigen::VectorXd k[4], rq, bu, gq, gu;
    double h = 0, hFactored = -1;
    bool factored = false;
    int steps = 0, evals = 0, jacs = 0, rej = 0;

    RosenbrockWIntegrator::StiffnessDamping structured;
    Matrix Ms, Ks, Ds;

    Impl(const MultibodySystem& sys_, double a, double te, RosenbrockWIntegrator::StiffnessDamping sd)
        : sys(sys_), acc(a), tEnd(te), structured(std::move(sd)) {}

    void pack(const State& st, Eigen::VectorXd& v) const {
        for (int i = 0; i < nq; ++i) v[i] = st.getQ()[qix[i]];
        for (int i = 0; i < nu; ++i) v[nq + i] = st.getU()[uix[i]];
        for (int i = 0; i < nz; ++i) v[nq + nu + i] = st.getZ()[i];
    }
    void unpack(const Eigen::VectorXd& v, double t, State& st) const {
        st.setTime(t);
        for (int i = 0; i < nq; ++i) st.updQ()[qix[i]] = v[i];
        for (int i = 0; i < nu; ++i) st.updU()[uix[i]] = v[nq + i];
        for (int i = 0; i < nz; ++i) st.updZ()[i] = v[nq + nu + i];
    }
    // f(t, v) into out; the state st left realized through Acceleration.
    void eval(double t, const Eigen::VectorXd& v, State& st, Eigen::VectorXd& out) {
        unpack(v, t, st);
        sys.realize(st, Stage::Time);
        sys.prescribe(st);
        sys.realize(st, Stage::Acceleration);
        ++evals;
        for (int i = 0; i < nq; ++i) out[i] = st.getQDot()[qix[i]];
        for (int i = 0; i < nu; ++i) out[nq + i] = st.getUDot()[uix[i]];
        for (int i = 0; i < nz; ++i) out[nq + nu + i] = st.getZDot()[i];
    }
    void buildStructuredJacobian() {
        // M every step: every 4th step saved 7 % of the instructions but
        // moved 8 g's worst channel from 0.0116 to 0.0160 % (of the 0.02 %
        // gate; measured on nbdl-frontal-15g and -8g).
        sys.getMatterSubsystem().calcM(s, Ms);
        structured(s, Ks, Ds);
        // Through the contiguous storage (an element access of Debian's
        // checked Simbody costs more than the copy itself); symmetric
        // matrices, so the storage order does not matter.
        const int ld = Ms.nrow();
        const double *pm = Ms.getContiguousScalarData(), *pk = Ks.getContiguousScalarData(),
                     *pd = Ds.getContiguousScalarData();
        for (int j = 0; j < nu; ++j)
            for (int i = 0; i < nu; ++i) {
                const size_t at = static_cast<size_t>(uix[i]) + static_cast<size_t>(uix[j]) * static_cast<size_t>(ld);
                M(i, j) = pm[at], K(i, j) = pk[at], D(i, j) = pd[at];
            }
        ++jacs;
        factored = false;
    }
    void factor() {
        if (factored && hFactored == h) return;
        const double hg = h * kGamma;
        ldlt.compute(M + hg * D + (hg * hg) * K);
        hFactored = h;
        factored = true;
    }
    // Solves (I - h gamma J) k = r + h J g for k, with r = h f the stage's
    // derivative term and g = sum gamma_ij k_j, J = [0 I 0; -M^-1 K  -M^-1 D 0; 0 0 0]
    // on (q, u, z), qdot = u: eliminating k_q = r_q + h g_u + h gamma k_u
    // leaves the symmetric nu x nu system
    //   (M + h gamma D + (h gamma)^2 K) k_u = M r_u - h (K g_q + D g_u) - h gamma K (r_q + h g_u),
    // solved by LDLT (no M^-1 is formed).
    void solveStage(const Eigen::VectorXd& r, const Eigen::VectorXd* g, Eigen::VectorXd& kOut) {
        const double hg = h * kGamma;
        rq = r.head(nq);
        bu = M * r.segment(nq, nu);
        if (g) {
            gq = g->head(nq), gu = g->segment(nq, nu);
            rq += h * gu;
            bu -= h * (K * gq + D * gu);
        }
        bu -= hg * (K * rq);
        kOut.segment(nq, nu) = ldlt.solve(bu);
        kOut.head(nq) = rq + hg * kOut.segment(nq, nu);
        kOut.tail(nz) = r.tail(nz);
    }
    // One attempt of size h from s; returns the error norm (y1 and err set).
    double attempt() {
        factor();
        const double t = s.getTime();
        Eigen::VectorXd gsum(n);
        for (int i = 0; i < 4; ++i) {
            if (i == 0) {
                ftmp = f0;
            } else {
                ytmp = y;
                double ai = 0;
                for (int j = 0; j < i; ++j) ytmp += kAlpha[i][j] * k[j], ai += kAlpha[i][j];
                eval(t + ai * h, ytmp, w, ftmp);
            }
            ftmp *= h;
            if (i > 0) {
                gsum.setZero();
                for (int j = 0; j < i; ++j) gsum += kGam[i][j] * k[j];
            }
            solveStage(ftmp, i > 0 ? &gsum : nullptr, k[i]);
        }
        y1 = y;
        err.setZero();
        for (int i = 0; i < 4; ++i) y1 += kB[i] * k[i], err += (kB[i] - kBhat[i]) * k[i];
        double sum = 0;
        for (int i = 0; i < n; ++i) {
            const double e = err[i] / (acc * (std::max(std::abs(y[i]), std::abs(y1[i])) + 1));
            sum += e * e;
        }
        const double norm = std::sqrt(sum / n);
        return std::isfinite(norm) ? norm : INFINITY;
    }
};

RosenbrockWIntegrator::RosenbrockWIntegrator(const MultibodySystem& sys, double accuracy, double t_end,
                                             StiffnessDamping structured)
    : impl_(std::make_unique<Impl>(sys, accuracy, t_end, std::move(structured))) {}
RosenbrockWIntegrator::~RosenbrockWIntegrator() = default;

void RosenbrockWIntegrator::initialize(const State& s0) {
    Impl& m = *impl_;
    m.s = s0;
    m.sys.realize(m.s, Stage::Acceleration);
    const SimbodyMatterSubsystem& matter = m.sys.getMatterSubsystem();
    if (matter.getNumConstraints() > 0)
        throw std::invalid_argument("integrator rosenbrock-w: the model has constraints (not handled)");
    m.qix.clear(), m.uix.clear();
    for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
        const MobilizedBody& mb = matter.getMobilizedBody(b);
        if (mb.hasMotion()) continue;
        if (mb.getNumQ(m.s) != mb.getNumU(m.s))
            throw std::invalid_argument("integrator rosenbrock-w: a mobilizer with quaternions (not handled)");
        for (int i = 0; i < mb.getNumQ(m.s); ++i) m.qix.push_back(mb.getFirstQIndex(m.s) + i);
        for (int i = 0; i < mb.getNumU(m.s); ++i) m.uix.push_back(mb.getFirstUIndex(m.s) + i);
    }
    m.nq = static_cast<int>(m.qix.size());
    m.nu = static_cast<int>(m.uix.size());
    m.nz = m.s.getNZ();
    m.n = m.nq + m.nu + m.nz;
    m.y.resize(m.n), m.f0.resize(m.n), m.ytmp.resize(m.n), m.ftmp.resize(m.n), m.y1.resize(m.n), m.err.resize(m.n);
    m.M.resize(m.nu, m.nu), m.K.resize(m.nu, m.nu), m.D.resize(m.nu, m.nu);
    for (auto& v : m.k) v.resize(m.n);
    m.w = m.s;
    m.pack(m.s, m.y);
    m.eval(m.s.getTime(), m.y, m.s, m.f0);
    m.steps = 0, m.evals = 1, m.jacs = 0;
    m.h = 1e-4;  // s; the first step, cut or grown by the error control
    m.factored = false;
    m.buildStructuredJacobian();
}

void RosenbrockWIntegrator::stepTo(double tStop) {
    Impl& m = *impl_;
    const double t = m.s.getTime();
    tStop = std::min(tStop, m.tEnd);
    if (tStop <= t) return;
    for (int rejected = 0;; ++rejected) {
        const double hWant = m.h;
        const bool toStop = t + m.h >= tStop - 1e-12 * std::max(1.0, std::abs(tStop));
        if (toStop) m.h = tStop - t;
        const double e = m.attempt();
        if (e <= 1) {
            const double tNew = toStop ? tStop : t + m.h;
            m.y = m.y1;
            m.eval(tNew, m.y, m.s, m.f0);
            m.s.autoUpdateDiscreteVariables();
            ++m.steps;
            // Growth at most 2 (5 rejected 20 % more steps: measured), none
            // right after a rejection.
            const double grow = std::clamp(0.9 * std::pow(std::max(e, 1e-10), -1.0 / 3.0), 0.2, rejected ? 1.0 : 2.0);
            // A step cut short to reach the stop says little about the size
            // wanted: keep the controller's proposal.
            m.h = toStop && m.h < hWant ? std::max(hWant, m.h * grow) : m.h * grow;
            m.rej += rejected;
            m.buildStructuredJacobian();
            return;
        }
        if (!std::isfinite(e) && rejected > 50)
            throw std::runtime_error("rosenbrock-w: the derivatives are not finite");
        if (m.h < 1e-14 * std::max(1.0, std::abs(t)))
            throw std::runtime_error("rosenbrock-w: step size underflow at error norm " + std::to_string(e));
        m.h *= std::isfinite(e) ? std::clamp(0.9 * std::pow(e, -1.0 / 3.0), 0.2, 0.9) : 0.2;
    }
}

bool RosenbrockWIntegrator::isSimulationOver() const {
    return impl_->s.getTime() >= impl_->tEnd * (1 - 1e-14);
}
double RosenbrockWIntegrator::getTime() const { return impl_->s.getTime(); }
const State& RosenbrockWIntegrator::getState() const { return impl_->s; }
int RosenbrockWIntegrator::getNumStepsTaken() const { return impl_->steps; }
int RosenbrockWIntegrator::getNumRealizations() const { return impl_->evals; }
int RosenbrockWIntegrator::getNumJacobians() const { return impl_->jacs; }
int RosenbrockWIntegrator::getNumRejected() const { return impl_->rej; }

}  // namespace neckval
