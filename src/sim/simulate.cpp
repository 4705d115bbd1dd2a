#include "sim/simulate.h"

#include <Simbody.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "model/builder.h"
#include "sim/rosenbrock.h"

namespace neckval {
using namespace SimTK;

namespace {

// The integrator's step ends, flat: time, q, u, qdot, udot, the joint-law
// history and the step-end channel values y of every step end; kt/ky: the
// output splines' knots (the step ends and points added inside steps) and
// their channel values; ml/mr: the splines' slopes at each knot, left and
// right of it.
struct StepTable {
    int nq = 0, nu = 0, nh = 0, nz = 0;
    std::vector<double> t, q, u, qd, ud, h, y, ml, mr, kt, ky, z, zd;  // z: continuous states (muscle activations)
    void clear(int nq_, int nu_, int nh_, int nz_) {
        nq = nq_;
        nu = nu_;
        nh = nh_;
        nz = nz_;
        t.clear();
        q.clear();
        u.clear();
        qd.clear();
        ud.clear();
        h.clear();
        y.clear();
        z.clear();
        zd.clear();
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

// One interface over Simbody's integrators and the Rosenbrock-W stepper
// (sim/rosenbrock.h): a step toward a stop, the state after it, the counts.
class Stepper {
public:
    Stepper(const SimbodyModel& model, const SimulationSettings& s) {
        const MultibodySystem& sys = model.getSystem();
        if (s.integrator == "rosenbrock-w")
            rw_ = std::make_unique<RosenbrockWIntegrator>(
                sys, s.accuracy, s.t_end,
                [&model](const State& st, Matrix& K, Matrix& D) { model.calcElementStiffnessDamping(st, K, D); });
        else integ_ = makeIntegrator(sys, s);
    }
    void initialize(const State& s0) { rw_ ? rw_->initialize(s0) : integ_->initialize(s0); }
    bool isSimulationOver() const { return rw_ ? rw_->isSimulationOver() : integ_->isSimulationOver(); }
    double getTime() const { return rw_ ? rw_->getTime() : integ_->getTime(); }
    const State& getState() const { return rw_ ? rw_->getState() : integ_->getState(); }
    // Empty, or why the integrator stopped before the final time.
    std::string stepTo(double t) {
        if (rw_) {
            rw_->stepTo(t);
            return "";
        }
        const Integrator::SuccessfulStepStatus status = integ_->stepTo(t);
        if (status == Integrator::EndOfSimulation && integ_->getTerminationReason() != Integrator::ReachedFinalTime)
            return Integrator::getTerminationReasonString(integ_->getTerminationReason());
        return "";
    }
    int getNumStepsTaken() const { return rw_ ? rw_->getNumStepsTaken() : integ_->getNumStepsTaken(); }
    int getNumRealizations() const { return rw_ ? rw_->getNumRealizations() : integ_->getNumRealizations(); }

private:
    std::unique_ptr<Integrator> integ_;
    std::unique_ptr<RosenbrockWIntegrator> rw_;
};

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
                                  std::to_string(model.getDrive().endTime()) + " s)",
                              0);
    State s0 = model.makeInitialState();
    sys.realize(s0, Stage::Acceleration);
    model.recordInitialPositions(s0);

    // Step ends in per-thread buffers: a worker that simulates again reuses
    // them (no allocation per step or per run once grown).
    thread_local StepTable steps;
    std::vector<double> hist = model.getHistory(s0);
    steps.clear(s0.getNQ(), s0.getNU(), static_cast<int>(hist.size()), s0.getNZ());
    const int nq = steps.nq, nu = steps.nu, nh = steps.nh, nz = steps.nz;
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
        for (int i = 0; i < nz; ++i) steps.z.push_back(s.getZ()[i]), steps.zd.push_back(s.getZDot()[i]);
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
    for (double tb : model.getBreakpoints())
        if (tb > 0 && tb < settings.t_end) stops.push_back(tb);
    stops.push_back(settings.t_end);
    size_t nextStop = 0;

    auto integ = std::make_unique<Stepper>(model, settings);
    integ->initialize(s0);
    while (!integ->isSimulationOver()) {
        std::string stopped;
        try {
            while (nextStop + 1 < stops.size() && stops[nextStop] <= integ->getTime()) ++nextStop;
            stopped = integ->stepTo(stops[nextStop]);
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
        if (!stopped.empty())
            throw SimulationError("integration stopped at t = " + std::to_string(s.getTime()) + " s: " + stopped,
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

    std::vector<size_t> atSamples;
    for (size_t c = 0; c < channels.size(); ++c)
        if (level[c] < 0) atSamples.push_back(c);
    std::vector<size_t> slot(channels.size(), 0);
    int topLevel = -1;
    for (size_t i = 0; i < nc; ++i) slot[atSteps[i]] = i, topLevel = std::max(topLevel, level[atSteps[i]]);

    const size_t ns = steps.size();
    State sk = s0;
    size_t histOf = 0;  // the step whose history sk holds (0: none yet)
    // The interpolated state at t in step b (from step end b - 1 to b).
    auto setState = [&](size_t b, double t) {
        const size_t a = b - 1;
        const double h = steps.t[b] - steps.t[a], tau = std::clamp(t - steps.t[a], 0.0, h);
        sk.setTime(t);
        Vector& q = sk.updQ();
        for (int i = 0; i < nq; ++i)
            q[i] = hermite(steps.q[a * nq + i], steps.q[b * nq + i], steps.qd[a * nq + i], steps.qd[b * nq + i], h, tau);
        Vector& u = sk.updU();
        for (int i = 0; i < nu; ++i)
            u[i] = hermite(steps.u[a * nu + i], steps.u[b * nu + i], steps.ud[a * nu + i], steps.ud[b * nu + i], h, tau);
        for (int i = 0; i < nz; ++i)
            sk.updZ()[i] = hermite(steps.z[a * nz + i], steps.z[b * nz + i], steps.zd[a * nz + i], steps.zd[b * nz + i], h, tau);
        if (nh && histOf != b) {  // (constant over a step: set once per step)
            hist.assign(steps.h.begin() + static_cast<long>(b * nh), steps.h.begin() + static_cast<long>((b + 1) * nh));
            model.setHistory(sk, hist);
            histOf = b;
        }
    };
    int outputRealizations = 0;
    auto realizeAt = [&](size_t b, double t, int lvl) {
        setState(b, t);
        sys.realize(sk, Stage::Time);
        sys.prescribe(sk);
        const Stage stages[3] = {Stage::Position, Stage::Velocity, Stage::Acceleration};
        if (lvl >= 0) sys.realize(sk, stages[lvl]);
        ++outputRealizations;
    };

    // The realized channels are splined (not-a-knot) through knots: the
    // step ends, plus points inside steps where a spline needed more
    // (below). A spline ends at each of the input's corners (where the
    // steps end; across one a channel's slope may jump) and on both sides
    // of a segment realized at its output times instead. Segment i runs
    // from knot i to i + 1 inside step kstep[i].
    std::vector<double>& kt = steps.kt;
    std::vector<double>& ky = steps.ky;
    std::vector<size_t> kstep;
    std::vector<char> cut, perSample, checked;
    std::vector<double> mid;  // the realized channels at each segment's midpoint (checked)
    kt.assign(steps.t.begin(), steps.t.end());
    ky.assign(steps.y.begin(), steps.y.end());
    kstep.resize(ns);
    for (size_t k = 0; k < ns; ++k) kstep[k] = k + 1;
    cut.assign(ns, 0);
    cut[0] = cut[ns - 1] = 1;
    for (size_t k = 1, si = 0; k + 1 < ns; ++k) {
        while (si < stops.size() && stops[si] < steps.t[k] - 1e-12) ++si;
        if (si < stops.size() && std::abs(stops[si] - steps.t[k]) <= 1e-12) cut[k] = 1;
    }
    perSample.assign(ns, 0);
    checked.assign(ns, 0);
    mid.assign(ns * nc, 0.0);
    // Output times strictly inside segment i.
    auto inside = [&](size_t i) {
        return std::lower_bound(out.t.begin(), out.t.end(), kt[i + 1]) -
               std::upper_bound(out.t.begin(), out.t.end(), kt[i]);
    };
    auto check = [&](size_t i) {
        if (inside(i) <= 0) return;
        realizeAt(kstep[i], 0.5 * (kt[i] + kt[i + 1]), topLevel);
        checked[i] = 1;
        for (size_t c = 0; c < nc; ++c) mid[i * nc + c] = model.calcPreparedChannel(sk, atSteps[c]);
    };
    std::vector<double> yc, mc;
    auto fitSplines = [&] {
        const size_t nk = kt.size();
        steps.ml.assign(nk * nc, 0.0);
        steps.mr.assign(nk * nc, 0.0);
        for (size_t k0 = 0, k1 = 1; k1 < nk; k0 = k1++) {
            while (!cut[k1]) ++k1;
            const size_t m = k1 - k0 + 1;
            yc.resize(m), mc.resize(m);
            for (size_t c = 0; c < nc; ++c) {
                for (size_t i = 0; i < m; ++i) yc[i] = ky[(k0 + i) * nc + c];
                calcSplineSlopes(&kt[k0], yc.data(), static_cast<int>(m), mc.data());
                for (size_t i = 0; i < m; ++i) {
                    if (i + 1 < m) steps.mr[(k0 + i) * nc + c] = mc[i];
                    if (i > 0) steps.ml[(k0 + i) * nc + c] = mc[i];
                }
            }
        }
    };
    auto splineAt = [&](size_t i, size_t c, double t) {
        return hermite(ky[i * nc + c], ky[(i + 1) * nc + c], steps.mr[i * nc + c], steps.ml[(i + 1) * nc + c],
                       kt[i + 1] - kt[i], t - kt[i]);
    };

    // Each segment's splines are checked at its midpoint against the
    // channels of the realized interpolated state. Where one misses by more
    // than 0.01 % of that channel's largest magnitude (ten times inside the
    // regression tolerance; a joint law's kink, or a stretch the knots are
    // too far apart for), the segment missing worst in its spline is split:
    // its midpoint becomes a knot and its halves are checked in turn; a
    // segment with three output times or fewer inside is realized at them
    // instead, and the spline cut on both its sides (so a kink inside it does
    // not ring through the spline). Refitted and checked again (the midpoint
    // values kept) until every segment left to the splines passes.
    if (nc) {
        std::vector<double> tol(nc, 0.0);
        for (size_t k = 0; k < ns; ++k)
            for (size_t c = 0; c < nc; ++c) tol[c] = std::max(tol[c], std::abs(steps.y[k * nc + c]));
        for (double& v : tol) v = 1e-4 * v + 1e-300;
        for (size_t i = 0; i + 1 < ns; ++i) check(i);
        std::vector<size_t> worstOfSpline;
        for (bool again = true; again;) {
            fitSplines();
            worstOfSpline.clear();
            size_t worst = 0;
            double worstMiss = 1;  // in tolerances
            for (size_t i = 0; i + 1 < kt.size(); ++i) {
                if (checked[i] && !perSample[i])
                    for (size_t c = 0; c < nc; ++c) {
                        const double miss = std::abs(mid[i * nc + c] - splineAt(i, c, 0.5 * (kt[i] + kt[i + 1]))) / tol[c];
                        if (miss > worstMiss) worstMiss = miss, worst = i + 1;
                    }
                if (cut[i + 1] && worst) {  // the end of a spline
                    worstOfSpline.push_back(worst - 1);
                    worst = 0, worstMiss = 1;
                }
            }
            again = !worstOfSpline.empty();
            // From the back, so the segments ahead keep their indices.
            for (auto it = worstOfSpline.rbegin(); it != worstOfSpline.rend(); ++it) {
                const size_t i = *it;
                if (inside(i) <= 3) {
                    perSample[i] = cut[i] = cut[i + 1] = 1;
                    continue;
                }
                const long at = static_cast<long>(i + 1);
                kt.insert(kt.begin() + at, 0.5 * (kt[i] + kt[i + 1]));
                ky.insert(ky.begin() + at * static_cast<long>(nc), mid.begin() + static_cast<long>(i * nc),
                          mid.begin() + static_cast<long>((i + 1) * nc));
                kstep.insert(kstep.begin() + at, kstep[i]);
                cut.insert(cut.begin() + at, 0);
                perSample.insert(perSample.begin() + at, 0);
                checked.insert(checked.begin() + at, 0);
                mid.insert(mid.begin() + at * static_cast<long>(nc), nc, 0.0);
                checked[i] = 0;
                check(i);
                check(i + 1);
            }
        }
    } else {
        fitSplines();
    }

    for (size_t k = 0, i = 0; k < n; ++k) {
        const double t = out.t[k];
        while (i + 2 < kt.size() && kt[i + 1] < t) ++i;
        const bool realize = perSample[i] && t > kt[i] && t < kt[i + 1];
        if (!realize)
            for (size_t c : atSteps) out.channels[c].values[k] = splineAt(i, slot[c], std::clamp(t, kt[i], kt[i + 1]));
        if (atSamples.empty() && !realize) continue;
        if (realize) {
            realizeAt(kstep[i], t, topLevel);
            for (size_t c : atSteps) out.channels[c].values[k] = model.calcPreparedChannel(sk, c);
        } else {
            setState(kstep[i], t);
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
