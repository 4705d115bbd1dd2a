#include "model/builder_spatial.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/muscle_hill.h"
#include "model/section_loads.h"

namespace neckval {
namespace spatial {
using namespace SimTK;

namespace {

Vec3 vec3(const Param& p) { return Vec3(p.value.at(0), p.value.at(1), p.value.at(2)); }

// Columns e_y, e_z, e_x of the body frame: Bushing axes 1, 2, 3 are body
// y, z, x (a cyclic permutation, a proper rotation).
const Rotation& permutation() {
    static const Rotation P(Mat33(0, 0, 1, 1, 0, 0, 0, 1, 0), true);
    return P;
}

// Paper index i (t_x, t_y, t_z, phi_x, phi_y, phi_z) -> Bushing q index.
constexpr int kBushingOf[6] = {5, 3, 4, 2, 0, 1};

struct Element {
    std::string joint;
    MobilizedBodyIndex mbx;
    IntervertebralParams p;  // A as at t = 0
    Param A;                 // the level factor, read at the state's time when it varies
    // The element's parameters at time t (a stiffness_decay on A varies it).
    IntervertebralParams at(double t) const {
        IntervertebralParams q = p;
        if (A.of_time) q.A = A.at(t);
        return q;
    }
};

struct Muscle {
    std::string name;
    MobilizedBodyIndex origin, insertion;  // ground never (checked at load)
    Vec3 p_origin, p_insertion;            // stations in the bodies' frames
    MuscleParams p;
    double rest_length = 0;  // also the contractile element's optimal length
};

}  // namespace

struct SpatialParts::Data {
    const SimbodyMatterSubsystem* matter = nullptr;
    ModelSpec spec;
    std::map<std::string, MobilizedBodyIndex> bodyIx;
    std::vector<Element> elements;
    std::vector<Muscle> muscles;
    // The contractile elements (model/muscle_hill.h): one activation per
    // muscle, z[zStart + i] of the force subsystem; with the stretch reflex
    // on (reflex.gain != 0) its delay chain after them, muscle i's stage k
    // at z[zStart + N + i n + k] (N muscles, n stages).
    bool active = false;
    HillParams hill;
    ExcitationParams excitation;
    StretchReflexParams reflex;
    // The vestibular drive (vestibular.gain != 0): its chain after the
    // stretch reflex's stages (vStart()), sensed at the head's cg.
    VestibularParams vestibular;
    MobilizedBodyIndex vestibularBody;
    Vec3 vestibularStation, vestibularV0;  // the head cg (body frame); its velocity at t = 0 (ground)
    std::vector<double> length0;           // each muscle's length at t = 0 (recordPoses): the stretch's zero
    const GeneralForceSubsystem* forces = nullptr;
    mutable ZIndex zStart;
    std::map<std::string, Vec3> initialPos;  // "<body>.<point>|<ref>" -> p - ref origin, ground axes
    // Each muscle's ends (origin, insertion; ground) and tension in the
    // initial pose: what a spine-only cut zeroes out with the rest load.
    std::vector<Vec3> muscleOrigin0, muscleInsertion0;
    std::vector<double> muscleTension0;
    std::map<std::string, Rotation> initialRot;  // "<body>|<ref>" -> R_RB at rest

    const MobilizedBody& mob(const std::string& body) const {
        if (body.empty() || body == "ground") return matter->getGround();
        const auto it = bodyIx.find(body);
        if (it == bodyIx.end()) throw std::invalid_argument("model " + spec.id + ": no body '" + body + "'");
        return matter->getMobilizedBody(it->second);
    }
    Vec3 station(const std::string& body, const std::string& point) const {
        if (point.empty() || point == "com") return vec3(spec.params.at(body + ".com"));
        if (point == "origin") return Vec3(0);
        const auto it = spec.params.find(body + ".point." + point);
        if (it == spec.params.end())
            throw std::invalid_argument("model " + spec.id + ": body '" + body + "' has no point '" + point + "'");
        return vec3(it->second);
    }
    const Element& element(const std::string& joint) const {
        for (const auto& e : elements)
            if (e.joint == joint) return e;
        throw std::invalid_argument("model " + spec.id + ": joint '" + joint + "' has no 6x6 element");
    }
    Vec6d deformation(const State& s, const Element& e) const {
        return paperFromBushing(matter->getMobilizedBody(e.mbx).getQAsVector(s));
    }
    Vec6d rate(const State& s, const Element& e) const {
        return paperFromBushing(matter->getMobilizedBody(e.mbx).getUAsVector(s));  // u = qdot (Bushing)
    }
    double length(const State& s, const Muscle& m) const {
        const Vec3 a = matter->getMobilizedBody(m.origin).findStationLocationInGround(s, m.p_origin);
        const Vec3 b = matter->getMobilizedBody(m.insertion).findStationLocationInGround(s, m.p_insertion);
        return (b - a).norm();
    }
    // The muscle's line: unit vector origin -> insertion, length, lengthening rate.
    void line(const State& s, const Muscle& m, Vec3& u, double& L, double& Ldot) const {
        const MobilizedBody& o = matter->getMobilizedBody(m.origin);
        const MobilizedBody& in = matter->getMobilizedBody(m.insertion);
        const Vec3 d = in.findStationLocationInGround(s, m.p_insertion) - o.findStationLocationInGround(s, m.p_origin);
        L = d.norm();
        u = L > 0 ? d / L : Vec3(0);
        Ldot = active ? dot(u, in.findStationVelocityInGround(s, m.p_insertion) -
                                   o.findStationVelocityInGround(s, m.p_origin))
                      : 0;
    }
    double activation(const State& s, size_t i) const { return forces->getZ(s)[zStart + static_cast<int>(i)]; }
    int nStretchStates() const { return reflex.gain != 0 ? static_cast<int>(muscles.size()) * reflex.stages : 0; }
    int nVestibularStates() const { return vestibular.gain != 0 ? countVestibularStates(vestibular) : 0; }
    int vStart() const { return zStart + static_cast<int>(muscles.size()) + nStretchStates(); }
    // The head cg's velocity relative to t = 0 (ground, m/s) and the
    // vestibular chain's states, as arrays for muscle_hill.h's functions.
    void vestibularInputs(const State& s, double v[3], std::vector<double>& y) const {
        const Vec3 vel =
            matter->getMobilizedBody(vestibularBody).findStationVelocityInGround(s, vestibularStation) - vestibularV0;
        for (int k = 0; k < 3; ++k) v[k] = vel[k];
        const Vector& z = forces->getZ(s);
        y.resize(static_cast<size_t>(nVestibularStates()));
        for (int k = 0; k < nVestibularStates(); ++k) y[static_cast<size_t>(k)] = z[vStart() + k];
    }
    // The open-loop excitation plus the vestibular drive (clipped to [0, 1]):
    // what every muscle gets before its own stretch reflex. With zdot, also
    // the drive's chain rates there (one read of its inputs for both).
    double commonExcitation(const State& s, Vector* zdot = nullptr) const {
        const double u = calcExcitation(excitation, s.getTime());  // in [0, 1]
        if (vestibular.gain == 0) return u;
        double v[3];
        std::vector<double> y;
        vestibularInputs(s, v, y);
        if (zdot) {
            std::vector<double> ydot(y.size());
            calcVestibularRates(vestibular, v, y.data(), ydot.data());
            for (size_t k = 0; k < ydot.size(); ++k) (*zdot)[vStart() + static_cast<int>(k)] = ydot[k];
        }
        return std::min(1.0, u + calcVestibularExcitation(vestibular, calcVestibularSignal(vestibular, v, y.data())));
    }
    // Passive plus (if active) contractile tension of muscle i [N].
    double tension(const State& s, size_t i, double L, double Ldot) const {
        const Muscle& m = muscles[i];
        double F = neckval::calcMuscleForce(m.p, L, m.rest_length);
        if (active) F += calcHillActiveForce(hill, m.p.area, activation(s, i), L, Ldot, m.rest_length);
        return F;
    }
};

namespace {

class SpatialForce : public Force::Custom::Implementation {
public:
    explicit SpatialForce(std::shared_ptr<const SpatialParts::Data> d) : d_(std::move(d)) {}
    void calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                   Vector& mobilityForces) const override {
        for (const auto& e : d_->elements) {
            const Vec6d f = calcIntervertebralLoad(e.at(s.getTime()), d_->deformation(s, e), d_->rate(s, e));
            const MobilizedBody& mb = d_->matter->getMobilizedBody(e.mbx);
            for (int i = 0; i < 6; ++i) mb.applyOneMobilityForce(s, kBushingOf[i], -f[i], mobilityForces);
        }
        for (size_t i = 0; i < d_->muscles.size(); ++i) {
            const Muscle& m = d_->muscles[i];
            Vec3 u;
            double L, Ldot;
            d_->line(s, m, u, L, Ldot);
            const double F = d_->tension(s, i, L, Ldot);
            if (F == 0 || L == 0) continue;
            // Tension pulls the insertion toward the origin.
            d_->matter->getMobilizedBody(m.insertion).applyForceToBodyPoint(s, m.p_insertion, -F * u, bodyForces);
            d_->matter->getMobilizedBody(m.origin).applyForceToBodyPoint(s, m.p_origin, F * u, bodyForces);
        }
    }
    // One activation per muscle, starting at the bracing excitation (its
    // steady state before the reflex).
    // With the stretch reflex, n delay stages per muscle after them, at 0
    // (no stretch at t = 0).
    void realizeTopology(State& s) const override {
        if (!d_->active) return;
        const int N = static_cast<int>(d_->muscles.size());
        Vector z(N + d_->nStretchStates() + d_->nVestibularStates(), 0.0);
        for (int i = 0; i < N; ++i) z[i] = calcExcitation(d_->excitation, -1e9);
        d_->zStart = d_->forces->allocateZ(s, z);
    }
    void realizeAcceleration(const State& s) const override {
        if (!d_->active) return;
        Vector& zdot = d_->forces->updZDot(s);
        const double u = d_->commonExcitation(s, &zdot);
        const Vector& z = d_->forces->getZ(s);
        const int N = static_cast<int>(d_->muscles.size()), n = d_->reflex.stages;
        std::vector<double> y(static_cast<size_t>(n)), ydot(static_cast<size_t>(n));  // (a Vector's elements may be strided)
        for (int i = 0; i < N; ++i) {
            double ui = u;  // the open-loop excitation; the stretch reflex adds to it when on
            if (d_->reflex.gain != 0) {
                const Muscle& m = d_->muscles[static_cast<size_t>(i)];
                const int c = d_->zStart + N + i * n;  // the chain's first stage
                for (int k = 0; k < n; ++k) y[static_cast<size_t>(k)] = z[c + k];
                const double x = (d_->length(s, m) - d_->length0[static_cast<size_t>(i)]) / m.rest_length;
                calcDelayChainRates(d_->reflex, x, y.data(), ydot.data());
                for (int k = 0; k < n; ++k) zdot[c + k] = ydot[static_cast<size_t>(k)];
                ui = calcReflexExcitation(d_->reflex, u, y.back());
            }
            zdot[d_->zStart + i] = calcActivationRate(d_->hill, ui, d_->activation(s, static_cast<size_t>(i)));
        }
    }
    // Reported through SpatialParts::calcElasticEnergy (SimbodyModel::calcEnergy).
    Real calcPotentialEnergy(const State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }

private:
    std::shared_ptr<const SpatialParts::Data> d_;
};

}  // namespace

Vec6d paperFromBushing(const Vector& v) {
    Vec6d out{};
    for (int i = 0; i < 6; ++i) out[i] = v[kBushingOf[i]];
    return out;
}

IntervertebralParams elementParams(const ModelSpec& spec, const std::string& joint) {
    auto v = [&](const std::string& n) { return spec.params.at(joint + "." + n).scalar(); };
    IntervertebralParams p;
    p.A = v("A");
    p.k11_pos = v("k11_pos");
    p.k11_neg = v("k11_neg");
    p.k22 = v("k22");
    p.k33_pos = v("k33_pos");
    p.k33_neg = v("k33_neg");
    p.k44 = v("k44");
    p.k55_pos = v("k55_pos");
    p.k55_neg = v("k55_neg");
    p.k66 = v("k66");
    p.k13 = v("k13");
    p.k15 = v("k15");
    p.k24 = v("k24");
    p.k26 = v("k26");
    p.k35 = v("k35");
    p.k46 = v("k46");
    p.d = {v("d11"), v("d22"), v("d33"), v("d44"), v("d55"), v("d66")};
    return p;
}

MobilizedBodyIndex addBushing6(MobilizedBody& parent, const ModelSpec& spec, const BodySpec& b) {
    const std::string pre = b.name + ".";
    const double mass = spec.params.at(pre + "mass").scalar();
    const Vec3 com = vec3(spec.params.at(pre + "com"));
    const auto& in = spec.params.at(pre + "inertia").value;
    if (in.size() != 3)
        throw std::invalid_argument("model " + spec.id + ": bushing6 body '" + b.name + "' needs [Ixx, Iyy, Izz]");
    Vec3 prod(0);
    if (const auto it = spec.params.find(pre + "inertia_products"); it != spec.params.end()) prod = vec3(it->second);
    const Inertia central(in[0], in[1], in[2], prod[0], prod[1], prod[2]);  // throws if not physical
    Body::Rigid body(MassProperties(mass, com, central.shiftFromMassCenter(-com, mass)));
    const double th = spec.params.at(pre + "rest_angle_y").scalar();
    const Transform X_PF(Rotation(th, YAxis) * permutation(), vec3(spec.params.at(pre + "p_parent")));
    const Transform X_BM(permutation(), vec3(spec.params.at(pre + "p_child")));
    if (b.joint == "weld") {  // seed 002's T1 on T2: rigid, at its rest pose
        MobilizedBody::Weld w(parent, X_PF, body, X_BM);
        return w.getMobilizedBodyIndex();
    }
    MobilizedBody::Bushing mb(parent, X_PF, body, X_BM);
    return mb.getMobilizedBodyIndex();
}

SpatialParts::SpatialParts(SimbodyMatterSubsystem& matter, GeneralForceSubsystem& forces,
                           const ModelSpec& spec, const std::map<std::string, MobilizedBodyIndex>& bodyIx)
    : d_(std::make_shared<Data>()) {
    d_->matter = &matter;
    d_->spec = spec;
    d_->bodyIx = bodyIx;
    for (const auto& j : spec.elements6) {
        const BodySpec* b = spec.bodyByJoint(j);
        Element e{j, bodyIx.at(b->name), elementParams(spec, j), spec.params.at(j + ".A")};
        if (!isIntervertebralPositiveDefinite(e.p))
            throw std::invalid_argument("model " + spec.id + ": joint '" + j +
                                        "': the 6x6 stiffness is not positive definite (unstable joint)");
        d_->elements.push_back(e);
    }
    for (const auto& ms : spec.muscles) {
        Muscle m;
        m.name = ms.name;
        m.origin = bodyIx.at(ms.origin_body);
        m.insertion = bodyIx.at(ms.insertion_body);
        m.p_origin = vec3(spec.params.at("muscle." + ms.name + ".origin"));
        m.p_insertion = vec3(spec.params.at("muscle." + ms.name + ".insertion"));
        m.p.k = spec.params.at("muscle.k").scalar();
        m.p.a = spec.params.at("muscle.a").scalar();
        m.p.cap_fraction = spec.params.at("muscle.cap_fraction").scalar();
        m.p.area = spec.params.at("muscle." + ms.name + ".area").scalar();
        d_->muscles.push_back(m);
    }
    d_->forces = &forces;
    auto act = [&](const char* k) { return spec.params.at(std::string("muscle.active.") + k).scalar(); };
    if (!d_->muscles.empty() && spec.params.count("muscle.active.enabled") && act("enabled") > 0.5) {
        d_->active = true;
        d_->hill = {act("sigma_max"), act("gamma"), act("v_max"), act("Af"), act("Flen"), act("tau_act"), act("tau_deact")};
        d_->excitation = {act("bracing"), act("reflex"), act("onset"), act("delay")};
        // The stretch reflex: keys absent (a model file older than it) mean off.
        auto opt = [&](const char* k, double dflt) {
            const auto it = spec.params.find(std::string("muscle.active.") + k);
            return it == spec.params.end() ? dflt : it->second.scalar();
        };
        d_->reflex.gain = opt("stretch_gain", 0);
        d_->reflex.delay = opt("stretch_delay", d_->reflex.delay);
        d_->reflex.stages = static_cast<int>(std::lround(opt("stretch_stages", d_->reflex.stages)));
        d_->reflex.threshold = opt("stretch_threshold", 0);
        if (d_->reflex.gain != 0 && !(d_->reflex.delay > 0 && d_->reflex.stages >= 1))
            throw std::invalid_argument("model " + spec.id +
                                        ": the stretch reflex needs stretch_delay > 0 and stretch_stages >= 1");
        d_->vestibular.gain = opt("vestibular_gain", 0);
        d_->vestibular.delay = opt("vestibular_delay", d_->vestibular.delay);
        d_->vestibular.stages = static_cast<int>(std::lround(opt("vestibular_stages", d_->vestibular.stages)));
        d_->vestibular.threshold = opt("vestibular_threshold", 0);
        if (d_->vestibular.gain != 0) {
            if (!(d_->vestibular.delay > 0 && d_->vestibular.stages >= 1))
                throw std::invalid_argument("model " + spec.id +
                                            ": the vestibular drive needs vestibular_delay > 0 and vestibular_stages >= 1");
            const auto head = bodyIx.find("head");
            if (head == bodyIx.end())
                throw std::invalid_argument("model " + spec.id +
                                            ": vestibular_gain is not 0 but the model has no body 'head' (its sensor)");
            d_->vestibularBody = head->second;
            d_->vestibularStation = d_->station("head", "com");
        }
    }
    if (!d_->elements.empty() || !d_->muscles.empty()) Force::Custom(forces, new SpatialForce(d_));
}

void SpatialParts::initialize(const MultibodySystem& system) {
    State s = system.getDefaultState();
    system.realize(s, Stage::Position);
    for (auto& m : d_->muscles) {
        m.rest_length = d_->length(s, m);
        if (!(m.rest_length > 1e-6))
            throw std::invalid_argument("model " + d_->spec.id + ": muscle '" + m.name + "' has zero rest length");
    }
    recordPoses(s);
}

void SpatialParts::recordPoses(const State& s) {
    d_->muscleOrigin0.clear();
    d_->muscleInsertion0.clear();
    d_->muscleTension0.clear();
    d_->length0.clear();
    // The vestibular drive's zero: the head's velocity at the start, with
    // the prescribed speeds (an initial speed of the base) set as the
    // integrator will set them (the default state holds u = 0 for them).
    if (d_->vestibular.gain != 0) {
        State c = s;
        const System& sys = d_->matter->getSystem();
        sys.realize(c, Stage::Position);
        sys.prescribeU(c);
        sys.realize(c, Stage::Velocity);
        d_->vestibularV0 =
            d_->matter->getMobilizedBody(d_->vestibularBody).findStationVelocityInGround(c, d_->vestibularStation);
    }
    for (size_t i = 0; i < d_->muscles.size(); ++i) {
        const Muscle& m = d_->muscles[i];
        d_->length0.push_back(d_->length(s, m));
        const Vec3 o = d_->matter->getMobilizedBody(m.origin).findStationLocationInGround(s, m.p_origin);
        const Vec3 in = d_->matter->getMobilizedBody(m.insertion).findStationLocationInGround(s, m.p_insertion);
        d_->muscleOrigin0.push_back(o);
        d_->muscleInsertion0.push_back(in);
        // At rest (the state may be realized to Position only): no lengthening rate.
        d_->muscleTension0.push_back(d_->tension(s, i, (in - o).norm(), 0.0));
    }
    std::vector<std::string> bodies = {"ground"};
    for (const auto& b : d_->spec.bodies) bodies.push_back(b.name);
    for (const auto& b : d_->spec.bodies) {
        std::vector<std::string> pts = b.points;
        pts.push_back("com");
        pts.push_back("origin");
        for (const auto& r : bodies) {
            // insert_or_assign: no default Rotation (GCC 12 misreads its inlined initialiser as out of bounds).
            d_->initialRot.insert_or_assign(b.name + "|" + r, ~d_->mob(r).getBodyRotation(s) * d_->mob(b.name).getBodyRotation(s));
            for (const auto& p : pts)
                d_->initialPos[b.name + "." + p + "|" + r] =
                    d_->mob(b.name).findStationLocationInGround(s, d_->station(b.name, p)) -
                    d_->mob(r).getBodyOriginLocation(s);
        }
    }
}

Vec6d SpatialParts::calcElementDeformation(const State& s, const std::string& joint) const {
    return d_->deformation(s, d_->element(joint));
}

Vec6d SpatialParts::calcElementLoad(const State& s, const std::string& joint) const {
    const Element& e = d_->element(joint);
    return calcIntervertebralLoad(e.at(s.getTime()), d_->deformation(s, e), d_->rate(s, e));
}

double SpatialParts::calcMuscleForce(const State& s, const std::string& muscle) const {
    for (size_t i = 0; i < d_->muscles.size(); ++i)
        if (d_->muscles[i].name == muscle) {
            Vec3 u;
            double L, Ldot;
            d_->line(s, d_->muscles[i], u, L, Ldot);
            return d_->tension(s, i, L, Ldot);
        }
    throw std::invalid_argument("model " + d_->spec.id + ": no muscle '" + muscle + "'");
}

double SpatialParts::calcActiveMusclePower(const State& s) const {
    if (!d_->active) return 0;
    double p = 0;
    for (size_t i = 0; i < d_->muscles.size(); ++i) {
        const Muscle& m = d_->muscles[i];
        Vec3 u;
        double L, Ldot;
        d_->line(s, m, u, L, Ldot);
        // A tension F on a line lengthening at Ldot takes F Ldot out of the bodies.
        p -= calcHillActiveForce(d_->hill, m.p.area, d_->activation(s, i), L, Ldot, m.rest_length) * Ldot;
    }
    return p;
}

double SpatialParts::calcMuscleExcitation(const State& s, const std::string& muscle) const {
    if (!d_->active) throw std::invalid_argument("model " + d_->spec.id + ": the muscles are not active (no excitation)");
    const int N = static_cast<int>(d_->muscles.size()), n = d_->reflex.stages;
    for (int i = 0; i < N; ++i)
        if (d_->muscles[static_cast<size_t>(i)].name == muscle) {
            const double u = d_->commonExcitation(s);
            if (d_->reflex.gain == 0) return u;
            return calcReflexExcitation(d_->reflex, u, d_->forces->getZ(s)[d_->zStart + N + i * n + n - 1]);
        }
    throw std::invalid_argument("model " + d_->spec.id + ": no muscle '" + muscle + "'");
}

bool SpatialParts::hasActiveMuscles() const { return d_->active; }

std::vector<double> SpatialParts::getBreakpoints() const {
    if (!d_->active) return {};
    return {d_->excitation.onset + d_->excitation.delay};
}

double SpatialParts::calcElasticEnergy(const State& s) const {
    double u = 0;
    for (const auto& e : d_->elements) u += calcIntervertebralElasticEnergy(e.at(s.getTime()), d_->deformation(s, e));
    for (const auto& m : d_->muscles) u += calcMuscleEnergy(m.p, d_->length(s, m), m.rest_length);
    return u;
}

void SpatialParts::addElementStiffnessDamping(const State& s, Matrix& K, Matrix& D) const {
    for (const auto& e : d_->elements) {
        const IntervertebralParams p = e.at(s.getTime());
        const auto Ke = calcIntervertebralStiffness(p, d_->deformation(s, e));
        const int u0 = d_->matter->getMobilizedBody(e.mbx).getFirstUIndex(s);
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < 6; ++j) K(u0 + kBushingOf[i], u0 + kBushingOf[j]) += Ke[i][j];
            D(u0 + kBushingOf[i], u0 + kBushingOf[i]) += p.A * p.d[i];
        }
    }
    // The active muscles' tension along its line, F(L, Ldot): K += dF/dL
    // g g^T, D += dF/dLdot g g^T with g = dL/du (the line's unit forces
    // mapped to the mobilities); the geometric term F dg/dq (F/L ~ 1e3 N/m)
    // is left out. Without [muscle_active] the muscles are left out: the
    // passive runs' steps are not held by them (accuracy-limited steps,
    // bench/README.md), and each muscle costs a pass over the tree here.
    // With it, the active variant of nbdl-frontal-15g took 2130 steps
    // without these terms, 749 with them (the force-velocity damping
    // otherwise sets an explicit stability limit).
    if (!d_->active) return;
    const int nu = s.getNU();
    Vector g(nu);
    if (!K.hasContiguousData() || !D.hasContiguousData())
        throw std::logic_error("addElementStiffnessDamping: K and D must own contiguous storage");
    double* Kp = K.updContiguousScalarData();
    double* Dp = D.updContiguousScalarData();
    std::vector<int> nz;
    std::vector<double> gv;
    for (size_t i = 0; i < d_->muscles.size(); ++i) {
        const Muscle& m = d_->muscles[i];
        Vec3 n;
        double L, Ldot;
        d_->line(s, m, n, L, Ldot);
        if (L == 0) continue;
        // Central differences of the scalar laws: steps 1e-7 of the length
        // and 1e-5 m/s (|Ldot| up to about 1 m/s in these runs).
        const double dL = 1e-7 * L, dV = 1e-5;
        const double kF = (d_->tension(s, i, L + dL, Ldot) - d_->tension(s, i, L - dL, Ldot)) / (2 * dL);
        const double cF = (d_->tension(s, i, L, Ldot + dV) - d_->tension(s, i, L, Ldot - dV)) / (2 * dV);
        if (kF == 0 && cF == 0) continue;
        const Array_<MobilizedBodyIndex> bodies{m.insertion, m.origin};
        const Array_<Vec3> stations{m.p_insertion, m.p_origin};
        Vector_<Vec3> unit(2);
        unit[0] = n, unit[1] = -n;
        d_->matter->multiplyByStationJacobianTranspose(s, bodies, stations, unit, g);
        nz.clear();
        for (int r = 0; r < nu; ++r)
            if (g[r] != 0) nz.push_back(r), gv.push_back(g[r]);
        // (the outer products are symmetric: the storage order does not matter)
        for (size_t a = 0; a < nz.size(); ++a)
            for (size_t b = 0; b < nz.size(); ++b) {
                const size_t at = static_cast<size_t>(nz[a]) * static_cast<size_t>(nu) + static_cast<size_t>(nz[b]);
                const double gg = gv[a] * gv[b];
                Kp[at] += kF * gg, Dp[at] += cF * gg;
            }
        gv.clear();
    }
}

double SpatialParts::calcDissipationPower(const State& s) const {
    double p = 0;
    for (const auto& e : d_->elements) {
        const Vec6d v = d_->rate(s, e);
        const double A = e.at(s.getTime()).A;
        for (int i = 0; i < 6; ++i) p += A * e.p.d[i] * v[i] * v[i];
    }
    return p;
}

// Quantities (component picks the axis; ground = laboratory axes), one
// function each, named by their entries in model/channel_quantity_entries.h:
//  angular_velocity_3d / angular_acceleration_3d: of `body` in ground axes,
//    minus relative_to's if given; component x, y or z.
//  displacement_lab: `point` of `body` (com by default) relative to the
//    ORIGIN of relative_to (ground if empty), in ground axes, minus its
//    value at rest: the T1-anatomical-frame displacement of seed 002 (a
//    frame at T1's origin kept parallel to the lab); x, y, z or resultant.
//  rotation_bryant: rotation of `body` relative to relative_to since rest,
//    R_inc = R_RB(t) R_RB(0)^T in relative_to's axes; component y: first
//    Bryant angle of the order y, z, x (frontal flexion); z: its second;
//    x: first angle of the order x, z, y (lateral bending, the volunteer
//    data's order, seed 002).
//  line_angle: rotation of the line from relative_to's origin to `point`
//    of `body` since rest, ground axes; y: atan2(dx, dz) (positive: top
//    toward +x), x: atan2(-dy, dz) (positive: right-handed about x).
//  line_lead_angle: line_angle - rotation_bryant relative to ground, same
//    component: how far the neck line leads the head (seed 002's head lag).
//  element6_force / element6_moment: the resistive load A(Kq + Dqdot) of
//    `joint`'s element, components x, y, z of its rest frame.
//  section_force / section_moment / mobilizer_reaction_force / _moment:
//    calcLoad below.
namespace {

// The component of v the channel names; `resultant` only where allowed.
double pick(const Vec3& v, const ChannelSpec& ch, bool resultant) {
    const std::string& c = ch.component;
    if (c == "x") return v[0];
    if (c == "y") return v[1];
    if (c == "z") return v[2];
    if (c == "resultant" && resultant) return v.norm();
    throw std::invalid_argument("channel '" + ch.name + "': component '" + c + "' for " + ch.quantity +
                                "; expected x, y or z" + (resultant ? " or resultant" : ""));
}

std::string refOf(const ChannelSpec& ch) { return ch.relative_to.empty() ? std::string("ground") : ch.relative_to; }

Vec3 angular3d(const SpatialParts::Data& d, const State& s, const ChannelSpec& ch, bool acc) {
    Vec3 w = acc ? d.mob(ch.body).getBodyAngularAcceleration(s) : d.mob(ch.body).getBodyAngularVelocity(s);
    if (!ch.relative_to.empty())
        w -= acc ? d.mob(ch.relative_to).getBodyAngularAcceleration(s) : d.mob(ch.relative_to).getBodyAngularVelocity(s);
    return w;
}

double lineAngle(const SpatialParts::Data& d, const State& s, const ChannelSpec& ch) {
    const std::string& c = ch.component;
    const std::string pt = ch.point.empty() ? "com" : ch.point;
    const Vec3 v = d.mob(ch.body).findStationLocationInGround(s, d.station(ch.body, pt)) -
                   d.mob(refOf(ch)).getBodyOriginLocation(s);
    const Vec3& v0 = d.initialPos.at(ch.body + "." + pt + "|" + refOf(ch));
    if (c == "y") return std::atan2(v[0], v[2]) - std::atan2(v0[0], v0[2]);
    if (c == "x") return std::atan2(-v[1], v[2]) - std::atan2(-v0[1], v0[2]);
    throw std::invalid_argument("channel '" + ch.name + "': component '" + c + "' for " + ch.quantity + "; expected y or x");
}

double bryant(const SpatialParts::Data& d, const State& s, const ChannelSpec& ch, const std::string& r) {
    const std::string& c = ch.component;
    const Rotation R = ~d.mob(r).getBodyRotation(s) * d.mob(ch.body).getBodyRotation(s);
    const Rotation Rinc = R * ~d.initialRot.at(ch.body + "|" + r);
    double M[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) M[i][j] = Rinc[i][j];
    double a, b, cc;
    if (c == "x") {
        calcBryantXZY(M, a, b, cc);
        return a;
    }
    calcBryantYZX(M, a, b, cc);
    if (c == "y") return a;
    if (c == "z") return b;
    throw std::invalid_argument("channel '" + ch.name + "': component '" + c + "' for " + ch.quantity + "; expected y, z or x");
}

// `off` 0: the force, 3: the moment.
double element6(const SpatialParts& parts, const State& s, const ChannelSpec& ch, int off) {
    const Vec6d f = parts.calcElementLoad(s, ch.joint);
    const std::string& c = ch.component;
    if (c == "x") return f[off];
    if (c == "y") return f[off + 1];
    if (c == "z") return f[off + 2];
    throw std::invalid_argument("channel '" + ch.name + "': component '" + c + "'; expected x, y or z");
}

}  // namespace

double SpatialParts::calcAngularVelocity3d(const State& s, const ChannelSpec& ch) const {
    return pick(angular3d(*d_, s, ch, false), ch, false);
}
double SpatialParts::calcAngularAcceleration3d(const State& s, const ChannelSpec& ch) const {
    return pick(angular3d(*d_, s, ch, true), ch, false);
}
double SpatialParts::calcDisplacementLab(const State& s, const ChannelSpec& ch) const {
    const Data& d = *d_;
    const std::string pt = ch.point.empty() ? "com" : ch.point;
    const Vec3 v = d.mob(ch.body).findStationLocationInGround(s, d.station(ch.body, pt)) -
                   d.mob(refOf(ch)).getBodyOriginLocation(s);
    return pick(v - d.initialPos.at(ch.body + "." + pt + "|" + refOf(ch)), ch, true);
}
double SpatialParts::calcRotationAngle(const State& s, const ChannelSpec& ch) const {
    const Data& d = *d_;
    const std::string r = refOf(ch);
    const Rotation R = ~d.mob(r).getBodyRotation(s) * d.mob(ch.body).getBodyRotation(s);
    // The angle-axis angle of the turn since rest (0..pi): about any fixed axis it is the turn itself.
    return (R * ~d.initialRot.at(ch.body + "|" + r)).convertRotationToAngleAxis()[0];
}
double SpatialParts::calcRotationBryant(const State& s, const ChannelSpec& ch) const {
    return bryant(*d_, s, ch, refOf(ch));
}
double SpatialParts::calcLineAngle(const State& s, const ChannelSpec& ch) const { return lineAngle(*d_, s, ch); }
// The line's angle is in ground axes, so the head's rotation is too (the
// same as relative to a base that does not rotate).
double SpatialParts::calcLineLeadAngle(const State& s, const ChannelSpec& ch) const {
    return lineAngle(*d_, s, ch) - bryant(*d_, s, ch, "ground");
}
double SpatialParts::calcElement6Force(const State& s, const ChannelSpec& ch) const { return element6(*this, s, ch, 0); }
double SpatialParts::calcElement6Moment(const State& s, const ChannelSpec& ch) const { return element6(*this, s, ch, 3); }
double SpatialParts::calcSectionForce(const State& s, const ChannelSpec& ch) const {
    return pick(calcLoad(s, ch, false, true), ch, false);
}
double SpatialParts::calcSectionMoment(const State& s, const ChannelSpec& ch) const {
    return pick(calcLoad(s, ch, false, false), ch, false);
}
double SpatialParts::calcMobilizerReactionForce(const State& s, const ChannelSpec& ch) const {
    return pick(calcLoad(s, ch, true, true), ch, false);
}
double SpatialParts::calcMobilizerReactionMoment(const State& s, const ChannelSpec& ch) const {
    return pick(calcLoad(s, ch, true, false), ch, false);
}

// The section load below `body` (model/section_loads.h; cut = above_body:
// below its outboard bodies, `body` itself excluded; a *_spine cut leaves
// out the muscles that cross it), or Simbody's
// reaction across `joint`'s mobilizer: the force or the moment, in
// relative_to's axes (ground by default).
Vec3 SpatialParts::calcLoad(const State& s, const ChannelSpec& ch, bool mobilizer, bool force) const {
    const Data& d = *d_;
    SpatialVec load;
    if (mobilizer) {
        load = calcMobilizerReaction(*d.matter, s, d.bodyIx.at(d.spec.bodyByJoint(ch.joint)->name));
    } else {
        const Vec3 g = vec3(d.spec.params.at("gravity"));
        const std::string pt = ch.point.empty() ? "origin" : ch.point;
        std::vector<MobilizedBodyIndex> ix;
        std::vector<double> mass;
        std::vector<Vec3> c0;
        const bool above = ch.cut == "above_body" || ch.cut == "above_body_spine";
        for (const auto& b : findSectionBodies(d.spec, ch.body)) {
            if (above && b == ch.body) continue;
            ix.push_back(d.bodyIx.at(b));
            mass.push_back(d.spec.params.at(b + ".mass").scalar());
            c0.push_back(d.initialPos.at(b + ".com|ground"));
        }
        const Vec3 p_G = d.mob(ch.body).findStationLocationInGround(s, d.station(ch.body, pt));
        const Vec3 p0_G = d.initialPos.at(ch.body + "." + pt + "|ground");
        load = calcSectionLoad(*d.matter, s, ix, g, p_G);
        if (ch.measure == "zeroed") load -= calcRestSectionLoad(mass, c0, g, p0_G);
        if (ch.cut == "below_body_spine" || ch.cut == "above_body_spine") {
            // The muscles that cross the cut pull on the section at their
            // section end; a spine-only cut carries the rest (zeroed: less
            // the same muscles' pull in the initial pose).
            const auto inSection = [&](MobilizedBodyIndex b) { return std::find(ix.begin(), ix.end(), b) != ix.end(); };
            for (size_t i = 0; i < d.muscles.size(); ++i) {
                const Muscle& m = d.muscles[i];
                const bool o = inSection(m.origin), in = inSection(m.insertion);
                if (o == in) continue;
                Vec3 u;
                double L, Ldot;
                d.line(s, m, u, L, Ldot);
                // The tension pulls each end toward the other; u runs origin -> insertion.
                const double T = d.tension(s, i, L, Ldot);
                const Vec3 r_G = o ? d.matter->getMobilizedBody(m.origin).findStationLocationInGround(s, m.p_origin)
                                   : d.matter->getMobilizedBody(m.insertion).findStationLocationInGround(s, m.p_insertion);
                const Vec3 f_G = o ? T * u : -T * u;
                load -= SpatialVec((r_G - p_G) % f_G, f_G);
                if (ch.measure == "zeroed") {
                    const Vec3 d0 = d.muscleInsertion0[i] - d.muscleOrigin0[i];
                    const Vec3 u0 = d0.norm() > 0 ? d0 / d0.norm() : Vec3(0);
                    const Vec3 r0 = o ? d.muscleOrigin0[i] : d.muscleInsertion0[i];
                    const Vec3 f0 = o ? d.muscleTension0[i] * u0 : -d.muscleTension0[i] * u0;
                    load += SpatialVec((r0 - p0_G) % f0, f0);
                }
            }
            // A rig's constraint (a held head) loads the section from outside the spine too.
            if (d.matter->getNumConstraints() > 0) {
                if (ch.measure == "zeroed")
                    throw std::invalid_argument("channel " + ch.name +
                                                ": a zeroed spine-only cut with a body held by the rig is not "
                                                "defined (no settled start); use measure = total");
                Vector_<SpatialVec> f_body;
                Vector f_mobility;
                // Simbody's multipliers carry the reaction's sign; negated, the forces as applied.
                d.matter->calcConstraintForcesFromMultipliers(s, -s.getMultipliers(), f_body, f_mobility);
                for (const MobilizedBodyIndex b : ix) {
                    const Vec3 r_G = d.matter->getMobilizedBody(b).getBodyOriginLocation(s);
                    load -= SpatialVec(f_body[b][0] + (r_G - p_G) % f_body[b][1], f_body[b][1]);
                }
            }
        }
    }
    const Vec3 v = force ? load[1] : load[0];
    return ch.relative_to.empty() ? v : ~d.mob(ch.relative_to).getBodyRotation(s) * v;
}

}  // namespace spatial
}  // namespace neckval
