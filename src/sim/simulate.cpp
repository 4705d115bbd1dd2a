#include "sim/simulate.h"

#include <Simbody.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "model/builder.h"

namespace neckval {
using namespace SimTK;

namespace {

// The integrator's step ends, flat: time, q, u, qdot, udot, the joint-law
// history and the step-end channel values y of every step end; ml/mr: the
// channels' spline slopes at each step end, left and right of it.
struct StepTable {
    int nq = 0, nu = 0, nh = 0;
    std::vector<double> t, q, u, qd, ud, h, y, ml, mr;
    void clear(int nq_, int nu_, int nh_) {
        nq = nq_; nu = nu_; nh = nh_;
        t.clear(); q.clear(); u.clear(); qd.clear(); ud.clear(); h.clear(); y.clear();
    }
    size_t size() const { return t.size(); }
};

std::unique_ptr<Integrator> makeIntegrator(const MultibodySystem& sys, const SimulationSettings& s) {
    std::unique_ptr<Integrator> integ;
    if (s.integrator == "rk-merson") integ = std::make_unique<RungeKuttaMersonIntegrator>(sys);
    else if (s.integrator == "rk3") integ = std::make_unique<RungeKutta3Integrator>(sys);
    else if (s.integrator == "cpodes") integ = std::make_unique<CPodesIntegrator>(sys, CPodes::BDF, CPodes::Newton);
    else if (s.integrator == "rk-feldberg") integ = std::make_unique<RungeKuttaFeldbergIntegrator>(sys);
    else throw std::invalid_argument("unknown integrator '" + s.integrator + "'");
    integ->setAccuracy(s.accuracy);
    integ->setConstraintTolerance(s.accuracy);
    integ->setReturnEveryInternalStep(true);
    integ->setAllowInterpolation(false);
    integ->setFinalTime(s.t_end);
    return integ;
}

std::string describeState(const State& s) {
    std::ostringstream os;
    os << "q = [";
    for (int i = 0; i < s.getNQ(); ++i) os << (i ? ", " : "") << s.getQ()[i];
    os << "] rad, u = [";
    for (int i = 0; i < s.getNU(); ++i) os << (i ? ", " : "") << s.getU()[i];
    os << "] rad/s";
    return os.str();
}

bool finite(const Vector& v) {
    for (int i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

// Cubic Hermite on [0, h] at tau.
double hermite(double y0, double y1, double d0, double d1, double h, double tau) {
    const double s = tau / h, s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y1 +
           (s3 - s2) * h * d1;
}

}  // namespace

// Slopes at the knots (t_i, y_i), i < n, of the not-a-knot cubic spline
// (de Boor; MATLAB's spline): fourth order on uneven knots. Fewer than four
// knots: the line or parabola through them.
void calcSplineSlopes(const double* t, const double* y, int n, double* m) {
    if (n < 2) {
        if (n == 1) m[0] = 0;
        return;
    }
    std::vector<double> h(n - 1), d(n - 1);
    for (int i = 0; i + 1 < n; ++i) h[i] = t[i + 1] - t[i], d[i] = (y[i + 1] - y[i]) / h[i];
    if (n == 2) {
        m[0] = m[1] = d[0];
        return;
    }
    if (n == 3) {
        const double c = (d[1] - d[0]) / (h[0] + h[1]);
        m[0] = d[0] - c * h[0], m[1] = d[0] + c * h[0], m[2] = d[1] + c * h[1];
        return;
    }
    // Tridiagonal rows a m[i-1] + b m[i] + c m[i+1] = r, solved by Thomas.
    std::vector<double> a(n), b(n), c(n), r(n);
    const double x0 = h[0] + h[1], xn = h[n - 2] + h[n - 3];
    b[0] = h[1], c[0] = x0, r[0] = ((h[0] + 2 * x0) * h[1] * d[0] + h[0] * h[0] * d[1]) / x0;
    for (int i = 1; i + 1 < n; ++i)
        a[i] = h[i], b[i] = 2 * (h[i - 1] + h[i]), c[i] = h[i - 1], r[i] = 3 * (h[i] * d[i - 1] + h[i - 1] * d[i]);
    a[n - 1] = xn, b[n - 1] = h[n - 3],
    r[n - 1] = (h[n - 2] * h[n - 2] * d[n - 3] + (2 * xn + h[n - 2]) * h[n - 3] * d[n - 2]) / xn;
    for (int i = 1; i < n; ++i) {
        const double w = a[i] / b[i - 1];
        b[i] -= w * c[i - 1], r[i] -= w * r[i - 1];
    }
    m[n - 1] = r[n - 1] / b[n - 1];
    for (int i = n - 2; i >= 0; --i) m[i] = (r[i] - c[i] * m[i + 1]) / b[i];
}


Series simulate(SimbodyModel& model, const SimulationSettings& settings,
                const std::vector<ChannelSpec>& channels, SimulationStats* stats) {
    const auto wall0 = std::chrono::steady_clock::now();
    const MultibodySystem& sys = model.getSystem();
    if (settings.t_end > model.getDrive().endTime() * (1 + 1e-12))
        throw SimulationError("simulated time " + std::to_string(settings.t_end) +
                                  " s runs past the end of the input pulse (" +
                                  std::to_string(model.getDrive().endTime()) + " s)", 0);
    State s0 = model.makeInitialState();
    sys.realize(s0, Stage::Acceleration);
    model.recordInitialPositions(s0);

    // Step ends in per-thread buffers: a worker that simulates again reuses
    // them (no allocation per step or per run once grown).
    thread_local StepTable steps;
    std::vector<double> hist = model.getHistory(s0);
    steps.clear(s0.getNQ(), s0.getNU(), static_cast<int>(hist.size()));
    const int nq = steps.nq, nu = steps.nu, nh = steps.nh;
    // Channels that need a realized state (level >= 0) are read at the step
    // ends, where the integrator has realized the state through
    // Acceleration anyway, and splined between them; those that read only t,
    // q, u and the history (level -1: joint laws, the input) are read at
    // each output time from the interpolated state.
    model.prepareChannels(channels);
    std::vector<int> level(channels.size());
    std::vector<size_t> atSteps;
    for (size_t c = 0; c < channels.size(); ++c) {
        level[c] = model.findChannelLevel(channels[c]);
        if (level[c] >= 0) atSteps.push_back(c);
    }
    const size_t nc = atSteps.size();
    auto record = [&](const State& s) {
        for (size_t c : atSteps) steps.y.push_back(model.calcPreparedChannel(s, c));
        steps.t.push_back(s.getTime());
        const Vector &q = s.getQ(), &u = s.getU(), &qd = s.getQDot(), &ud = s.getUDot();
        for (int i = 0; i < nq; ++i) steps.q.push_back(q[i]), steps.qd.push_back(qd[i]);
        for (int i = 0; i < nu; ++i) steps.u.push_back(u[i]), steps.ud.push_back(ud[i]);
        if (nh) {
            hist = model.getHistory(s);
            steps.h.insert(steps.h.end(), hist.begin(), hist.end());
        }
    };
    record(s0);

    // Steps end on the input's corners (where its slope changes): across a
    // corner the motion is not smooth, so a step over it is cut down by the
    // error control (costing evaluations) and interpolating inside it loses
    // accuracy. Then at t_end.
    std::vector<double> stops;
    for (double tb : model.getDrive().breakpoints())
        if (tb > 0 && tb < settings.t_end) stops.push_back(tb);
    stops.push_back(settings.t_end);
    size_t nextStop = 0;

    auto integ = makeIntegrator(sys, settings);
    integ->initialize(s0);
    while (!integ->isSimulationOver()) {
        Integrator::SuccessfulStepStatus status;
        try {
            while (nextStop + 1 < stops.size() && stops[nextStop] <= integ->getTime()) ++nextStop;
            status = integ->stepTo(stops[nextStop]);
        } catch (const std::exception& e) {
            const State& s = integ->getState();
            throw SimulationError("integration failed at t = " + std::to_string(s.getTime()) +
                                      " s (" + describeState(s) + "): " + e.what() +
                                      ". Likely cause: a joint law driven far outside its range "
                                      "(too soft or unstable parameters) or a discontinuous input.",
                                  s.getTime());
        }
        const State& s = integ->getState();
        if (!finite(s.getQ()) || !finite(s.getU()))
            throw SimulationError("state became NaN or infinite at t = " + std::to_string(s.getTime()) +
                                      " s (" + describeState(s) + "); likely an unstable parameter set",
                                  s.getTime());
        if (status == Integrator::EndOfSimulation && integ->getTerminationReason() != Integrator::ReachedFinalTime)
            throw SimulationError("integration stopped at t = " + std::to_string(s.getTime()) + " s: " +
                                      Integrator::getTerminationReasonString(integ->getTerminationReason()),
                                  s.getTime());
        if (static_cast<double>(steps.size()) > settings.max_steps)
            throw SimulationError("integrator took more than " + std::to_string(static_cast<long>(settings.max_steps)) +
                                      " steps by t = " + std::to_string(s.getTime()) + " s (" + describeState(s) +
                                      "); likely a discontinuous or chattering joint law (e.g. at a joint stop) "
                                      "or far too stiff parameters",
                                  s.getTime());
        if (s.getTime() > steps.t.back()) {
            sys.realize(s, Stage::Acceleration);  // (already: the integrator evaluated the step end)
            record(s);
        }
    }

    Series out;
    const size_t n = static_cast<size_t>(std::floor(settings.t_end / settings.output_dt + 1e-9)) + 1;
    out.t.resize(n);
    for (size_t k = 0; k < n; ++k) out.t[k] = static_cast<double>(k) * settings.output_dt;
    for (const auto& ch : channels) out.channels.push_back({ch.name, ch.unit, ch.si_unit, std::vector<double>(n)});

    // The step-end channels are splined piecewise (not-a-knot): a spline
    // ends at each of the input's corners (where the steps end; across one
    // a channel's slope may jump) and on both sides of a step realized at
    // its output times instead (below).
    const size_t ns = steps.size();
    std::vector<char> cutAt(ns, 0);  // a spline ends at step end k and the next begins
    cutAt[0] = cutAt[ns - 1] = 1;
    for (size_t k = 1, si = 0; k + 1 < ns; ++k) {
        while (si < stops.size() && stops[si] < steps.t[k] - 1e-12) ++si;
        if (si < stops.size() && std::abs(stops[si] - steps.t[k]) <= 1e-12) cutAt[k] = 1;
    }
    std::vector<double> yc, mc;
    auto fitSplines = [&] {
        steps.ml.assign(ns * nc, 0.0);
        steps.mr.assign(ns * nc, 0.0);
        for (size_t k0 = 0, k1 = 1; k1 < ns; k0 = k1++) {
            while (!cutAt[k1]) ++k1;
            const size_t m = k1 - k0 + 1;
            yc.resize(m), mc.resize(m);
            for (size_t c = 0; c < nc; ++c) {
                for (size_t i = 0; i < m; ++i) yc[i] = steps.y[(k0 + i) * nc + c];
                calcSplineSlopes(&steps.t[k0], yc.data(), static_cast<int>(m), mc.data());
                for (size_t i = 0; i < m; ++i) {
                    if (i + 1 < m) steps.mr[(k0 + i) * nc + c] = mc[i];
                    if (i > 0) steps.ml[(k0 + i) * nc + c] = mc[i];
                }
            }
        }
    };
    std::vector<size_t> atSamples;
    for (size_t c = 0; c < channels.size(); ++c)
        if (level[c] < 0) atSamples.push_back(c);
    std::vector<size_t> slot(channels.size(), 0);
    int topLevel = -1;
    for (size_t i = 0; i < nc; ++i) slot[atSteps[i]] = i, topLevel = std::max(topLevel, level[atSteps[i]]);

    State sk = s0;
    auto setState = [&](size_t a, size_t b, double t, double tau) {
        const double h = steps.t[b] - steps.t[a];
        sk.setTime(t);
        Vector& q = sk.updQ();
        for (int i = 0; i < nq; ++i)
            q[i] = hermite(steps.q[a * nq + i], steps.q[b * nq + i], steps.qd[a * nq + i], steps.qd[b * nq + i], h, tau);
        Vector& u = sk.updU();
        for (int i = 0; i < nu; ++i)
            u[i] = hermite(steps.u[a * nu + i], steps.u[b * nu + i], steps.ud[a * nu + i], steps.ud[b * nu + i], h, tau);
        if (nh) {
            hist.assign(steps.h.begin() + static_cast<long>(b * nh), steps.h.begin() + static_cast<long>((b + 1) * nh));
            model.setHistory(sk, hist);
        }
    };
    auto realizeState = [&](int lvl) {
        sys.realize(sk, Stage::Time);
        sys.prescribe(sk);
        const Stage stages[3] = {Stage::Position, Stage::Velocity, Stage::Acceleration};
        if (lvl >= 0) sys.realize(sk, stages[lvl]);
    };
    auto splineAt = [&](size_t a, size_t b, size_t i, double tau) {
        return hermite(steps.y[a * nc + i], steps.y[b * nc + i], steps.mr[a * nc + i], steps.ml[b * nc + i],
                       steps.t[b] - steps.t[a], tau);
    };

    // Each step's splines are checked at its midpoint against the channels
    // of the realized interpolated state. Where one misses by more than
    // 0.01 % of that channel's largest magnitude (ten times inside the
    // regression tolerance; a joint law's kink inside the step does that),
    // the step missing worst in its spline is realized at every output time
    // in it instead and the spline cut on both its sides: a kink rings
    // through the whole spline, so its neighbours miss too until it is cut
    // out. Refitted and checked again (the midpoint values kept) until every
    // step left to the splines passes.
    std::vector<char> realizeStep(ns, 0), checked(ns, 0);
    int outputRealizations = 0;
    if (nc) {
        std::vector<double> tol(nc, 0.0), mid(ns * nc, 0.0);
        for (size_t k = 0; k < ns; ++k)
            for (size_t i = 0; i < nc; ++i) tol[i] = std::max(tol[i], std::abs(steps.y[k * nc + i]));
        for (double& v : tol) v = 1e-4 * v + 1e-300;
        size_t k = 0;
        for (size_t b = 1; b < ns; ++b) {
            const size_t a = b - 1;
            while (k < n && out.t[k] <= steps.t[a]) ++k;
            if (k >= n || out.t[k] >= steps.t[b]) continue;  // no output time strictly inside
            const double h = steps.t[b] - steps.t[a];
            setState(a, b, steps.t[a] + h / 2, h / 2);
            realizeState(topLevel);
            ++outputRealizations;
            checked[b] = 1;
            for (size_t i = 0; i < nc; ++i) mid[b * nc + i] = model.calcPreparedChannel(sk, atSteps[i]);
        }
        for (bool again = true; again;) {
            fitSplines();
            again = false;
            size_t worst = 0;
            double worstMiss = 1;  // in tolerances
            for (size_t b = 1; b < ns; ++b) {
                if (checked[b] && !realizeStep[b]) {
                    const double h = steps.t[b] - steps.t[b - 1];
                    for (size_t i = 0; i < nc; ++i) {
                        const double miss = std::abs(mid[b * nc + i] - splineAt(b - 1, b, i, h / 2)) / tol[i];
                        if (miss > worstMiss) worstMiss = miss, worst = b;
                    }
                }
                if (cutAt[b] && worst) {  // the end of a spline
                    realizeStep[worst] = cutAt[worst - 1] = cutAt[worst] = 1;
                    again = true;
                    worst = 0, worstMiss = 1;
                }
            }
        }
    }

    size_t j = 1;
    for (size_t k = 0; k < n; ++k) {
        const double t = out.t[k];
        while (j < ns - 1 && steps.t[j] < t) ++j;
        const size_t a = j - 1, b = j;
        const double tau = std::clamp(t - steps.t[a], 0.0, steps.t[b] - steps.t[a]);
        const bool realize = realizeStep[b] && tau > 0 && tau < steps.t[b] - steps.t[a];
        if (!realize)
            for (size_t c : atSteps) out.channels[c].values[k] = splineAt(a, b, slot[c], tau);
        if (atSamples.empty() && !realize) continue;
        setState(a, b, t, tau);
        if (realize) {
            realizeState(topLevel);
            ++outputRealizations;
            for (size_t c : atSteps) out.channels[c].values[k] = model.calcPreparedChannel(sk, c);
        }
        for (size_t c : atSamples) out.channels[c].values[k] = model.calcPreparedChannel(sk, c);
    }
    // Unwrap angles so a rotation through +/-180 deg stays continuous.
    for (size_t c = 0; c < channels.size(); ++c) {
        if (channels[c].si_unit != "rad") continue;
        auto& v = out.channels[c].values;
        for (size_t k = 1; k < v.size(); ++k) {
            while (v[k] - v[k - 1] > M_PI) v[k] -= 2 * M_PI;
            while (v[k] - v[k - 1] < -M_PI) v[k] += 2 * M_PI;
        }
    }
    if (stats) {
        stats->steps = integ->getNumStepsTaken();
        stats->evaluations = integ->getNumRealizations();
        stats->output_evaluations = outputRealizations;
        stats->wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    }
    return out;
}

}  // namespace neckval
