// neckval_linearize CASE_DIR [VARIANT] [ROWS]: where a case's integration
// step limit comes from (issue 20 part 2; bench/README.md "Where the NBDL
// steps go").
//
// Builds the case's model as the case does (its default variant, or
// VARIANT), takes its start state (t = 0, the prescribed base applied) and
// linearises the state derivative (qdot, udot) of the free coordinates (every
// mobility whose motion is not prescribed) by central finite differences
// through Simbody's realize; then the eigenvalues of that Jacobian (Eigen).
// For the fastest ROWS modes (default 16) it prints:
//  - lambda (1/s) and |lambda|;
//  - the coordinates that carry the mode: each free mobility's share of
//    the mode's kinetic-energy-like weight M_ii |v_u,i|^2, top two;
//  - the dominant coordinate's own diagonal stiffness and damping
//    (-d udot_i/d q_i, -d udot_i/d u_i): its undamped frequency
//    omega0 = sqrt(k), damping ratio zeta = c/(2 omega0), so a mode is named
//    stiffness dominated (zeta < 1: oscillatory) or damping dominated
//    (zeta > 1: real, lambda ~ -c);
//  - h_max, the largest step RK-Merson (Simbody's RungeKuttaMersonIntegrator,
//    the tableau of its attemptODEStep, propagating the 5-stage 4th-order
//    solution) takes with |R(h lambda)| <= 1: the step its stability region
//    allows for the mode.
// A tool, not a test: it asserts nothing.
#include <Eigen/Dense>
#include <Simbody.h>

#include <algorithm>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/simbody_guard.h"
#include "io/spec_io.h"
#include "model/builder.h"

namespace neckval {
namespace {
// (SimTK's names inside this namespace only: at global scope its operator
// templates collide with Eigen's.)
using namespace SimTK;
using cplx = std::complex<double>;

// RK-Merson's stability function R(z): one step of its tableau on y' = z y
// (Simbody RungeKuttaMersonIntegratorRep: stages at 0, h/3, h/3, h/2, h;
// y1 = y0 + h/6 (f0 + 4 f3 + f4)).
cplx mersonR(cplx z) {
    const cplx f0 = z;
    const cplx f1 = z * (1.0 + f0 / 3.0);
    const cplx f2 = z * (1.0 + (f0 + f1) / 6.0);
    const cplx f3 = z * (1.0 + (f0 + 3.0 * f2) / 8.0);
    const cplx f4 = z * (1.0 + (f0 - 3.0 * f2 + 4.0 * f3) / 2.0);
    return 1.0 + (f0 + 4.0 * f3 + f4) / 6.0;
}

// The largest h with |R(h lambda)| <= 1 on [0, h] along the ray (scanned in
// steps of 1e-3 of |z|, then bisected): the step the stability region allows.
double stableStep(cplx lambda) {
    if (std::abs(lambda) == 0) return INFINITY;
    const cplx dir = lambda / std::abs(lambda);
    double r = 0;
    const double dr = 1e-3;
    while (r < 20 && std::abs(mersonR((r + dr) * dir)) <= 1 + 1e-12) r += dr;
    if (r >= 20) return INFINITY;
    double lo = r, hi = r + dr;
    for (int i = 0; i < 60; ++i) {
        const double m = 0.5 * (lo + hi);
        (std::abs(mersonR(m * dir)) <= 1 + 1e-12 ? lo : hi) = m;
    }
    return lo / std::abs(lambda);
}

int linearize(int argc, char** argv) {
    if (const std::string problem = checkSimbodyBuild(); !problem.empty()) {
        std::fprintf(stderr, "neckval_linearize: error: %s\n", problem.c_str());
        return 1;
    }
    if (argc < 2) {
        std::fprintf(stderr, "usage: neckval_linearize CASE_DIR [VARIANT] [ROWS]\n");
        return 2;
    }
    CaseSpec cs = loadCase(argv[1]);
    const std::string variant = argc > 2 && std::string(argv[2]) != "-" ? argv[2] : cs.default_variant;
    const int rows = argc > 3 ? std::atoi(argv[3]) : 16;
    const ModelSpec spec = cs.modelFor(variant);
    SimbodyModel model(spec, loadDrive(cs));
    const MultibodySystem& sys = model.getSystem();
    const SimbodyMatterSubsystem& matter = sys.getMatterSubsystem();
    State s = model.makeInitialState();
    sys.realize(s, Stage::Acceleration);

    // The free mobilities (u = qdot for every free mobilizer of these models:
    // Bushing, pin, slider; checked below), named body:coordinate.
    const char* bushingNames[6] = {"phi_y", "phi_z", "phi_x", "t_y", "t_z", "t_x"};
    std::vector<int> qix, uix;
    std::vector<std::string> name;
    for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
        const MobilizedBody& mb = matter.getMobilizedBody(b);
        if (mb.hasMotion()) continue;
        const int nq = mb.getNumQ(s), nu = mb.getNumU(s);
        if (nq != nu) {
            std::fprintf(stderr, "neckval_linearize: body %d has nq %d != nu %d (quaternions): not handled\n",
                         static_cast<int>(b), nq, nu);
            return 1;
        }
        // (the builder adds one mobilized body per body spec, in order, for
        // models without pin_sliders: the NBDL models)
        const size_t bi = static_cast<size_t>(static_cast<int>(b)) - 1;
        const std::string bodyName = bi < spec.bodies.size() ? spec.bodies[bi].name : "body" + std::to_string(bi + 1);
        for (int i = 0; i < nq; ++i) {
            qix.push_back(mb.getFirstQIndex(s) + i);
            uix.push_back(mb.getFirstUIndex(s) + i);
            name.push_back(bodyName + ":" + (nq == 6 ? bushingNames[i] : "q" + std::to_string(i)));
        }
    }
    const int n = static_cast<int>(qix.size());
    const int N = 2 * n;

    int evaluations = 0;
    auto deriv = [&](const Eigen::VectorXd& x) {
        State w = s;
        for (int i = 0; i < n; ++i) w.updQ()[qix[i]] = x[i], w.updU()[uix[i]] = x[n + i];
        sys.realize(w, Stage::Time);
        sys.prescribe(w);
        sys.realize(w, Stage::Acceleration);
        ++evaluations;
        Eigen::VectorXd f(N);
        for (int i = 0; i < n; ++i) f[i] = w.getQDot()[qix[i]], f[n + i] = w.getUDot()[uix[i]];
        return f;
    };
    Eigen::VectorXd x0(N);
    for (int i = 0; i < n; ++i) x0[i] = s.getQ()[qix[i]], x0[n + i] = s.getU()[uix[i]];
    // Central differences; steps 1e-7 rad or m (deformations of the order
    // of 1e-3), 1e-5 rad/s or m/s: the truncation error is O(step^2) on
    // derivatives that are linear in u and nearly linear in q; a step twice
    // as large changes the eigenvalues printed by < 1e-6 relative (checked
    // on nbdl-frontal-15g).
    const double step = argc > 4 ? std::atof(argv[4]) : 1.0;
    Eigen::MatrixXd J(N, N);
    for (int j = 0; j < N; ++j) {
        const double h = (j < n ? 1e-7 : 1e-5) * step;
        Eigen::VectorXd xp = x0, xm = x0;
        xp[j] += h, xm[j] -= h;
        J.col(j) = (deriv(xp) - deriv(xm)) / (2 * h);
    }
    // u = qdot: the top-right block is the identity, the top-left zero.
    const double topErr = (J.topLeftCorner(n, n).cwiseAbs().maxCoeff());
    const double idErr = (J.topRightCorner(n, n) - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff();

    // The mass matrix's diagonal (weights of each coordinate's share).
    Matrix M;
    matter.calcM(s, M);

    Eigen::EigenSolver<Eigen::MatrixXd> es(J);
    const Eigen::VectorXcd lam = es.eigenvalues();
    const Eigen::MatrixXcd V = es.eigenvectors();
    std::vector<int> order(N);
    for (int i = 0; i < N; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(lam[a]) > std::abs(lam[b]); });

    std::printf("%s [%s]: %d free mobilities, %d states; Jacobian by %d realizations (central differences)\n",
                cs.id.c_str(), variant.c_str(), n, N, evaluations);
    std::printf("check u = qdot: max |d qdot/d q| = %.2e, max |d qdot/d u - I| = %.2e\n", topErr, idErr);
    std::printf("slowest |lambda| %.3g 1/s; stiffness ratio |lambda|max/|lambda|min %.3g\n",
                std::abs(lam[order.back()]), std::abs(lam[order[0]]) / std::abs(lam[order.back()]));
    std::printf("\n| # | lambda (1/s) | abs (1/s) | carried by (share) | k_ii (1/s^2) | c_ii (1/s) | zeta | kind | RK-Merson h_max (ms) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    int shown = 0;
    for (int r = 0; r < N && shown < rows; ++r) {
        const int m = order[r];
        if (lam[m].imag() < 0) continue;  // one line per conjugate pair
        ++shown;
        // Each coordinate's share M_ii |v_u,i|^2 (the u part: velocities).
        std::vector<std::pair<double, int>> w(n);
        double tot = 0;
        for (int i = 0; i < n; ++i) {
            w[i] = {M(uix[i], uix[i]) * std::norm(V(n + i, m)), i};
            tot += w[i].first;
        }
        std::sort(w.rbegin(), w.rend());
        const int d = w[0].second;
        const double k = -J(n + d, d), c = -J(n + d, n + d);
        const double zeta = k > 0 ? c / (2 * std::sqrt(k)) : INFINITY;
        char carried[160];
        std::snprintf(carried, sizeof carried, "%s (%.2f), %s (%.2f)", name[d].c_str(), w[0].first / tot,
                      name[w[1].second].c_str(), w[1].first / tot);
        const char* kind = std::abs(lam[m].imag()) > 0 ? "oscillatory" : "real";
        std::printf("| %d | %.4g %+.4gi | %.4g | %s | %.3g | %.3g | %.2f | %s, %s | %.4f |\n", shown, lam[m].real(),
                    lam[m].imag(), std::abs(lam[m]), carried, k, c, zeta, kind,
                    zeta > 1 ? "damping dominated" : "stiffness dominated", 1e3 * stableStep(lam[m]));
    }
    double hmin = INFINITY;
    for (int i = 0; i < N; ++i) hmin = std::min(hmin, stableStep(lam[i]));
    std::printf("\nRK-Merson stable step over all modes: %.4f ms (real-axis limit |h lambda| = %.3f)\n", 1e3 * hmin,
                stableStep(cplx(-1, 0)));
    return 0;
}

}  // namespace
}  // namespace neckval

int main(int argc, char** argv) { return neckval::linearize(argc, argv); }
