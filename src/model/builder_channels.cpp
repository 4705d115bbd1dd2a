// The output channels of a built model: each ChannelSpec looked up once
// (bodies, stations, state slots and laws found by name, model/builder.h),
// then read from a state; the channel-quantity table
// (model/channel_quantities.h) says which stage each needs.
#include "model/builder.h"

#include <Simbody.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/builder_impl.h"
#include "model/channel_quantities.h"

namespace neckval {
using namespace SimTK;
using builder_detail::PreparedChannel;

int SimbodyModel::findChannelLevel(const ChannelSpec& ch) const {
    // The laws read q, u, t and their history straight from the state; the
    // input only t: their table stage is -1 (no realization needed).
    const ChannelQuantityInfo* q = findChannelQuantity(ch.quantity);
    if (!q) throw std::invalid_argument("channel '" + ch.name + "': unknown quantity '" + ch.quantity + "'");
    return q->stage;
}

void SimbodyModel::recordInitialPositions(const State& s) {
    Impl& m = *impl_;
    for (const auto& b : m.spec.bodies) {
        std::vector<std::string> pts = b.points;
        pts.push_back("com");
        for (const auto& p : pts)
            for (const auto& r : m.spec.bodies) {
                const Vec3 p_G = m.mob(b.name).findStationLocationInGround(s, m.station(b.name, p));
                m.initialInRef[b.name + "." + p + "|" + r.name] =
                    m.mob(r.name).findStationAtGroundPoint(s, p_G);
            }
    }
}

PreparedChannel SimbodyModel::Impl::prepare(const ChannelSpec& ch) const {
    Prepared p;
    const std::string& q = ch.quantity;
    const ChannelQuantityInfo* info = findChannelQuantity(q);
    if (info && info->spatial) return p;  // spatial->calcChannel computes it
    auto ix = [&](const std::string& body) { return mob(body).getMobilizedBodyIndex(); };
    if (q == "relative_angle" || q == "body_angle") {
        p.kind = q == "body_angle" ? Prepared::BodyAngle : Prepared::RelativeAngle;
        p.body = ix(ch.body);
        if (p.kind == Prepared::RelativeAngle) p.ref = ix(ch.relative_to);
    } else if (q == "joint_angle" || q == "joint_slide") {
        const bool rot = q == "joint_angle";
        const auto it = coords.find(ch.joint + (rot ? ".rotation" : ".translation"));
        const BodySpec* b = spec.bodyByJoint(ch.joint);
        if (!b) throw std::invalid_argument("channel '" + ch.name + "': no joint '" + ch.joint + "'");
        if (it != coords.end()) {
            p.kind = Prepared::JointCoordinate;
            p.qx = matter.getMobilizedBody(it->second.mbx).getFirstQIndex(system.getDefaultState()) + it->second.index;
        } else {
            p.kind = Prepared::LockedCoordinate;  // held at its initial value
            p.value = param(b->name + (rot ? ".q0" : ".x0"), 0);
        }
    } else if (q == "joint_moment" || q == "joint_force") {
        // The laws' resistive moment (force) on the free coordinate; 0 when
        // the coordinate is locked (a constraint, not a law, holds it).
        p.kind = Prepared::JointLaw;
        const bool rot = q == "joint_moment";
        for (const auto& e : laws)
            if (e.joint == ch.joint && e.rotational == rot) p.laws.push_back(&e);
    } else if (q == "angular_velocity" || q == "angular_acceleration") {
        p.kind = q == "angular_velocity" ? Prepared::AngularVelocity : Prepared::AngularAcceleration;
        p.body = ix(ch.body);
        if (!ch.relative_to.empty()) p.ref = ix(ch.relative_to);
    } else if (q == "point_acceleration") {
        p.kind = Prepared::PointAcceleration;
        const std::string& comp = ch.component;
        p.accelerometer = ch.measure == "accelerometer";
        p.body = ix(ch.body);
        p.station = station(ch.body, ch.point);
        if (!ch.relative_to.empty()) p.ref = ix(ch.relative_to);
        if (comp == "x") p.component = 0;
        else if (comp == "y") p.component = 1;
        else if (comp == "z") p.component = 2;
        else if (comp == "resultant") p.component = 3;
        else throw std::invalid_argument("channel '" + ch.name + "': component '" + comp + "'; expected x, y, z or resultant");
    } else if (q == "chordal_displacement") {
        p.kind = Prepared::Chordal;
        p.body = ix(ch.body);
        p.station = station(ch.body, ch.point);
        p.ref = ix(ch.relative_to);
        p.key = ch.body + "." + (ch.point.empty() ? "com" : ch.point) + "|" + ch.relative_to;
    } else if (q == "input_acceleration") {
        p.kind = Prepared::InputAcceleration;
    } else if (q == "input_velocity") {
        p.kind = Prepared::InputVelocity;
    } else {
        throw std::invalid_argument("channel '" + ch.name + "': unknown quantity '" + q + "'");
    }
    return p;
}

double SimbodyModel::Impl::calc(const State& s, const Prepared& p, const ChannelSpec& ch) const {
    auto angleZ = [](const Rotation& R) { return std::atan2(R[1][0], R[0][0]); };
    auto body = [&](MobilizedBodyIndex i) -> const MobilizedBody& { return matter.getMobilizedBody(i); };
    double v = 0;
    switch (p.kind) {
        case Prepared::Spatial: return ch.sign * spatial->calcChannel(s, ch);
        case Prepared::RelativeAngle: v = angleZ(~body(p.ref).getBodyRotation(s) * body(p.body).getBodyRotation(s)); break;
        case Prepared::BodyAngle: v = angleZ(body(p.body).getBodyRotation(s)); break;
        case Prepared::JointCoordinate: v = s.getQ()[p.qx]; break;
        case Prepared::LockedCoordinate: v = p.value; break;
        case Prepared::JointLaw:
            for (const LawEntry* e : p.laws) v += calcLawTau(s, *e);
            break;
        case Prepared::AngularVelocity:
            v = body(p.body).getBodyAngularVelocity(s)[2];
            if (p.ref.isValid()) v -= body(p.ref).getBodyAngularVelocity(s)[2];
            break;
        case Prepared::AngularAcceleration:
            v = body(p.body).getBodyAngularAcceleration(s)[2];
            if (p.ref.isValid()) v -= body(p.ref).getBodyAngularAcceleration(s)[2];
            break;
        case Prepared::PointAcceleration: {
            Vec3 a = body(p.body).findStationAccelerationInGround(s, p.station);
            if (p.accelerometer) a -= gravity;  // a sensor reads a - g
            if (p.ref.isValid()) a = ~body(p.ref).getBodyRotation(s) * a;
            v = p.component == 3 ? a.norm() : a[p.component];
            break;
        }
        case Prepared::Chordal: {
            const Vec3 p_G = body(p.body).findStationLocationInGround(s, p.station);
            const Vec3 p_R = body(p.ref).findStationAtGroundPoint(s, p_G);
            const auto it = initialInRef.find(p.key);
            if (it == initialInRef.end()) throw std::logic_error("chordal displacement: initial positions not recorded");
            v = (p_R - it->second).norm();
            break;
        }
        case Prepared::InputAcceleration: v = drive.calcInput(s.getTime()); break;
        case Prepared::InputVelocity: v = drive.calcInputVelocity(s.getTime()); break;
    }
    return ch.sign * v;
}

double SimbodyModel::calcChannel(const State& s, const ChannelSpec& ch) const {
    return impl_->calc(s, impl_->prepare(ch), ch);
}

void SimbodyModel::prepareChannels(const std::vector<ChannelSpec>& chs) {
    impl_->preparedSpecs = chs;
    impl_->prepared.clear();
    for (const auto& ch : chs) impl_->prepared.push_back(impl_->prepare(ch));
}

double SimbodyModel::calcPreparedChannel(const State& s, size_t i) const {
    return impl_->calc(s, impl_->prepared[i], impl_->preparedSpecs[i]);
}

}  // namespace neckval
