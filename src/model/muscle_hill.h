// Active (Hill-type) muscle: the contractile element in parallel with seed
// 002's passive element (model/spatial_laws.h), an activation state with
// first-order dynamics and a neural excitation of bracing plus a reflex
// step. Pure functions of the muscle's length, lengthening rate,
// activation and time, so they can be checked by hand without Simbody; the
// Simbody side (builder_spatial.cpp) keeps one activation per muscle as a
// continuous state variable (a z of the force subsystem).
//
// Theory (rigid tendon, no pennation: seed 002's two-point line elements
// have neither):
//   F_active = a f_L(l) f_V(v) sigma_max A                  (tension, N)
//   f_L(l) = exp(-(l - 1)^2 / gamma),  l = L / L_opt       Thelen 2003
//   f_V: Thelen 2003 eq. 6 solved for the force, v = (dL/dt) / ((0.25 + 0.75 a) v_max L_opt)
//        (positive lengthening):
//        v <= 0 (shortening):   f_V = (1 + v) / (1 - v / Af), 0 below v = -1  (Hill's hyperbola)
//        v >  0 (lengthening):  f_V = (Flen - 1 + c Flen v) / (Flen - 1 + c v), c = 2 + 2/Af
//        (f_V(0) = 1, f_V -> Flen; the lengthening slope at 0 is twice the shortening one, as Thelen's)
//   da/dt = (u - a) / tau,  tau = tau_act if u > a, else tau_deact
//   u(t)  = bracing for t < onset + delay, reflex after (both in [0, 1])
// Sign: the force is a tension (>= 0) pulling the two attachments together.
// Sources of the constants (models/dejager-10body.toml carries each with
// its origin): gamma 0.45, Af 0.25, Flen 1.8, tau_act 15 ms, tau_deact 50 ms
// are Thelen (2003) as OpenSim's Thelen2003Muscle sets them; v_max
// 10 L_opt/s OpenSim's muscle default; sigma_max 0.61 MPa the specific tension
// of Rajagopal et al. (2016) (a lower-limb value); A is seed 002's Table 3
// area; the reflex delay 62 ms the sternocleidomastoid EMG onset of a startle
// (Blouin et al. 2007, J Physiol 584:97, Table 2).
// Stretch reflex (muscle-spindle length feedback, the cervicocollic
// reflex; off by default): each muscle's excitation adds its own delayed
// stretch,
//   u_i(t) = clip(u(t) + g_s max(0, y_i(t) - y_th), 0, 1),
//   x_i(t) = (L_i(t) - L_i,0) / L_opt,i   (L_i,0: its length at t = 0, the
//            equilibrium start where there is one; positive lengthening),
//   y_i = x_i through a chain of n first-order lags of tau_s / n each:
//   dy_1/dt = (x_i - y_1) / (tau_s / n),  dy_k/dt = (y_(k-1) - y_k) / (tau_s / n).
// The chain is a distributed neural latency (an Erlang delay): its impulse
// response is the gamma density of shape n and mean tau_s, its step
// response the gamma CDF P(n, n t / tau_s), so the reflex answers a stretch
// after tau_s on average, spread by tau_s / sqrt(n); a pure delay is the
// limit n -> inf. Chosen over a transport delay because it is an ODE
// (n z-states per muscle, no history buffer, deterministic with any
// integrator and step). The feedback is of length only (no spindle velocity
// term, no Golgi force feedback, no vestibular loop), one gain for all 30
// muscles, on each muscle's own stretch (no cross-coupling), rectified
// after the delay (the delayed signed stretch; a shortening muscle gets no
// negative excitation below u(t)). Sources (models/dejager-10body.toml):
// the mean latency tau_s 25 ms is the splenius capitis reflex latency
// without a vestibular path (labyrinthine-defective subjects: inhibition
// of the unloaded muscle at 25 ms, excitation of the stretched antagonist
// at 24 ms; Corna et al. 1996, J Physiol 496:589, abstract), i.e. the
// proprioceptive (cervicocollic) pathway; length feedback on each neck
// muscle with a neural delay is the structure of the neuromuscular
// head-neck models of Happee et al. 2017 (J Biomech 58:203) and Putra et
// al. 2021 (Ann Biomed Eng 49:115); n = 4 stages is ASSUMED (no source
// gives the spread of the latency); the gain g_s has no source for these
// volunteers (0 = off; a fit sets it); the threshold y_th (default 0) makes
// the reflex grow faster than the stretch (silent below y_th: an assumed
// form, for testing whether a response that grows faster than the stimulus
// explains the NBDL rotation that hardly grows with severity).
// Limits: L_opt is the muscle's length in the nominal (X-ray) posture (no
// source gives the cervical fibre lengths of this model); one excitation for
// all 30 muscles (no per-muscle recruitment; feedback only through the
// stretch reflex above and the vestibular drive below, when their gains are
// not 0); Thelen's
// activation-dependent time constants (tau (0.5 + 1.5 a)) are dropped for the
// plain first-order law (its step response is the exponential); a is not
// bounded below (Thelen/OpenSim keep a >= 0.01; a bracing of 0 gives a = 0).
#pragma once

namespace neckval {

struct HillParams {
    double sigma_max = 0;                       // Pa, maximum active stress
    double gamma = 0.45;                        // -, width of the force-length Gaussian
    double v_max = 10;                          // 1/s, maximum shortening speed in optimal lengths per second
    double Af = 0.25;                           // -, force-velocity shape factor
    double Flen = 1.8;                          // -, maximum lengthening force / isometric
    double tau_act = 0.015, tau_deact = 0.050;  // s
};

struct ExcitationParams {
    double bracing = 0, reflex = 0;  // -, excitation before and after the reflex
    double onset = 0, delay = 0;     // s: the pulse onset and the reflex delay after it
};

double calcHillForceLength(const HillParams& p, double l_norm);
// v_norm: lengthening rate in (0.25 + 0.75 a) v_max L_opt per second.
double calcHillForceVelocity(const HillParams& p, double v_norm);
// The contractile force [N] at activation a, length L, lengthening rate Ldot.
double calcHillActiveForce(const HillParams& p, double area, double a, double L, double Ldot, double L_opt);
double calcExcitation(const ExcitationParams& e, double t);

struct StretchReflexParams {
    double gain = 0;       // -, excitation per unit stretch (L - L_0) / L_opt; 0 = off
    double delay = 0.025;  // s, the chain's mean latency tau_s
    int stages = 4;        // -, n first-order lags of tau_s / n each
    double threshold = 0;  // -, the stretch (in L_opt) below which the reflex is silent: g_s max(0, y - threshold)
};

// The delay chain's rates: y[0..n-1] -> ydot[0..n-1] for the input x.
void calcDelayChainRates(const StretchReflexParams& r, double x, const double* y, double* ydot);
// A muscle's excitation: the open-loop u plus the reflex on the chain's
// output y_n, clipped to [0, 1].
double calcReflexExcitation(const StretchReflexParams& r, double u, double delayed_stretch);
double calcActivationRate(const HillParams& p, double u, double a);  // da/dt, 1/s

// Vestibular drive (off by default): one excitation added to every muscle
// from the head's sensed linear acceleration (the otoliths' signal; the
// vestibulocollic reflex),
//   u_i(t) += g_v max(0, y_v(t) - y_vth),   y_v: |a_head| through a chain
//   of n lags of tau_v / n each (mean latency tau_v),
// a_head the kinematic acceleration of the head cg in ground, relative to
// the start. Its first lag acts on the head's velocity v (v relative to
// its value at t = 0): w' = (v - w) / theta, and (v - w) / theta is then
// a through one first-order lag (theta (v - w)/theta)' = a - (v - w)/theta),
// so the chain needs no acceleration (force elements see the state up to
// velocities); the magnitude goes through the other n - 1 lags. States:
// 3 + n - 1. Unlike the stretch reflex it is the same for all muscles and
// it grows with the stimulus, not with each muscle's stretch.
// Limits: the sensor is at the head cg (the labyrinths sit about 2-3 cm
// from it; their angular-acceleration term is left out), the magnitude
// only (no direction tuning, no canal (angular velocity) signal); the
// gain has no source for these volunteers (a fit sets it).
struct VestibularParams {
    double gain = 0;       // s^2/m, excitation per m/s^2 of sensed acceleration; 0 = off
    double delay = 0.013;  // s, the chain's mean latency tau_v
    int stages = 4;        // -, n lags (the first on the velocity vector)
    double threshold = 0;  // m/s^2, below which the drive is silent
};
inline int countVestibularStates(const VestibularParams& p) { return 3 + p.stages - 1; }
// Rates of the chain's states y (w[3], then the n - 1 magnitude stages)
// for the head velocity v[3] (m/s, relative to t = 0).
void calcVestibularRates(const VestibularParams& p, const double* v, const double* y, double* ydot);
// The chain's output y_v (m/s^2): the sensed acceleration magnitude after the latency.
double calcVestibularSignal(const VestibularParams& p, const double* v, const double* y);
// The excitation it adds, g_v max(0, y_v - y_vth) (not clipped: the caller clips the sum).
double calcVestibularExcitation(const VestibularParams& p, double signal);

}  // namespace neckval
