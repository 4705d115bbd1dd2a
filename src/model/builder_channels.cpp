// The output channels of a built model: each ChannelSpec looked up once
// (bodies, stations, state slots and laws found by name, model/builder.h),
// then read from a state. The channel-quantity table
// (model/channel_quantity_entries.h) gives each quantity its stage and the
// function that prepares it; prepare() looks the quantity up and calls it.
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
using Impl = SimbodyModel::Impl;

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

namespace {

// The planar quantities, one function each, named by their table entries:
// each looks up the channel's names in the built model and returns what it
// reads from a state (before the channel's sign). The Impl they capture
// outlives its prepared channels (SimbodyModel owns both).

double angleZ(const Rotation& R) { return std::atan2(R[1][0], R[0][0]); }

PreparedChannel prepareRelativeAngle(const Impl& m, const ChannelSpec& ch) {
    const MobilizedBody& b = m.mob(ch.body);
    const MobilizedBody& r = m.mob(ch.relative_to);
    return {[&b, &r](const State& s) { return angleZ(~r.getBodyRotation(s) * b.getBodyRotation(s)); }};
}

PreparedChannel prepareBodyAngle(const Impl& m, const ChannelSpec& ch) {
    const MobilizedBody& b = m.mob(ch.body);
    return {[&b](const State& s) { return angleZ(b.getBodyRotation(s)); }};
}

// The joint's free coordinate (rotation or translation) from its q slot,
// or its initial value when locked.
PreparedChannel prepareJointCoordinate(const Impl& m, const ChannelSpec& ch, bool rot) {
    const auto it = m.coords.find(ch.joint + (rot ? ".rotation" : ".translation"));
    const BodySpec* b = m.spec.bodyByJoint(ch.joint);
    if (!b) throw std::invalid_argument("channel '" + ch.name + "': no joint '" + ch.joint + "'");
    if (it != m.coords.end()) {
        const int qx = m.matter.getMobilizedBody(it->second.mbx).getFirstQIndex(m.system.getDefaultState()) + it->second.index;
        return {[qx](const State& s) { return s.getQ()[qx]; }};
    }
    const double value = m.param(b->name + (rot ? ".q0" : ".x0"), 0);  // held at its initial value
    return {[value](const State&) { return value; }};
}
PreparedChannel prepareJointAngle(const Impl& m, const ChannelSpec& ch) { return prepareJointCoordinate(m, ch, true); }
PreparedChannel prepareJointSlide(const Impl& m, const ChannelSpec& ch) { return prepareJointCoordinate(m, ch, false); }

// The laws' resistive moment (force) on the free coordinate; 0 when the
// coordinate is locked (a constraint, not a law, holds it).
PreparedChannel prepareJointLaw(const Impl& m, const ChannelSpec& ch, bool rot) {
    std::vector<const Impl::LawEntry*> laws;
    for (const auto& e : m.laws)
        if (e.joint == ch.joint && e.rotational == rot) laws.push_back(&e);
    return {[&m, laws](const State& s) {
        double v = 0;
        for (const Impl::LawEntry* e : laws) v += m.calcLawTau(s, *e);
        return v;
    }};
}
PreparedChannel prepareJointMoment(const Impl& m, const ChannelSpec& ch) { return prepareJointLaw(m, ch, true); }
// A relative_rotation law's torque (it reads the two bodies' rotations and
// angular velocities: stage Velocity); 0 in a variant without the law.
PreparedChannel prepareContactMoment(const Impl& m, const ChannelSpec& ch) {
    std::vector<const builder_detail::BodyPairLawEntry*> pairs;
    for (const auto& e : m.pairLaws)
        if (e.name == ch.joint) pairs.push_back(&e);
    return {[&m, pairs](const State& s) {
        double v = 0;
        for (const auto* e : pairs) v += m.calcPairLawTau(s, *e);
        return v;
    }};
}
PreparedChannel prepareJointForce(const Impl& m, const ChannelSpec& ch) { return prepareJointLaw(m, ch, false); }

// About z, minus relative_to's if given.
template <bool Acceleration>
PreparedChannel prepareAngularZ(const Impl& m, const ChannelSpec& ch) {
    auto w = [](const MobilizedBody& b, const State& s) {
        return Acceleration ? b.getBodyAngularAcceleration(s)[2] : b.getBodyAngularVelocity(s)[2];
    };
    const MobilizedBody& b = m.mob(ch.body);
    if (ch.relative_to.empty()) return {[&b, w](const State& s) { return w(b, s); }};
    const MobilizedBody& r = m.mob(ch.relative_to);
    return {[&b, &r, w](const State& s) {
        double v = w(b, s);
        v -= w(r, s);
        return v;
    }};
}
PreparedChannel prepareAngularVelocity(const Impl& m, const ChannelSpec& ch) { return prepareAngularZ<false>(m, ch); }
PreparedChannel prepareAngularAcceleration(const Impl& m, const ChannelSpec& ch) { return prepareAngularZ<true>(m, ch); }

PreparedChannel preparePointAcceleration(const Impl& m, const ChannelSpec& ch) {
    const std::string& comp = ch.component;
    const bool accelerometer = ch.measure == "accelerometer";
    const MobilizedBody& b = m.mob(ch.body);
    const Vec3 station = m.station(ch.body, ch.point);
    const MobilizedBody* r = ch.relative_to.empty() ? nullptr : &m.mob(ch.relative_to);
    int component = 0;  // 0..2 x, y, z; 3 resultant
    if (comp == "x") component = 0;
    else if (comp == "y") component = 1;
    else if (comp == "z") component = 2;
    else if (comp == "resultant") component = 3;
    else throw std::invalid_argument("channel '" + ch.name + "': component '" + comp + "'; expected x, y, z or resultant");
    return {[&m, &b, r, station, accelerometer, component](const State& s) {
        Vec3 a = b.findStationAccelerationInGround(s, station);
        if (accelerometer) a -= m.gravity;  // a sensor reads a - g
        if (r) a = ~r->getBodyRotation(s) * a;
        return component == 3 ? a.norm() : a[component];
    }};
}

PreparedChannel prepareChordal(const Impl& m, const ChannelSpec& ch) {
    const MobilizedBody& b = m.mob(ch.body);
    const Vec3 station = m.station(ch.body, ch.point);
    const MobilizedBody& r = m.mob(ch.relative_to);
    const std::string key = ch.body + "." + (ch.point.empty() ? "com" : ch.point) + "|" + ch.relative_to;
    return {[&m, &b, &r, station, key](const State& s) {
        const Vec3 p_G = b.findStationLocationInGround(s, station);
        const Vec3 p_R = r.findStationAtGroundPoint(s, p_G);
        const auto it = m.initialInRef.find(key);
        if (it == m.initialInRef.end()) throw std::logic_error("chordal displacement: initial positions not recorded");
        return (p_R - it->second).norm();
    }};
}

PreparedChannel prepareInputAcceleration(const Impl& m, const ChannelSpec&) {
    return {[&m](const State& s) { return m.drive.calcInput(s.getTime()); }};
}
PreparedChannel prepareInputVelocity(const Impl& m, const ChannelSpec&) {
    return {[&m](const State& s) { return m.drive.calcInputVelocity(s.getTime()); }};
}

// A quantity of seed 002's 3-D parts: SpatialParts' function F, read when
// the channel is (the channel copied: prepareChannels' specs may move).
template <double (spatial::SpatialParts::*F)(const State&, const ChannelSpec&) const>
PreparedChannel spatialQuantity(const Impl& m, const ChannelSpec& ch) {
    return {[&m, ch](const State& s) { return (m.spatial.get()->*F)(s, ch); }};
}

using PrepareFn = PreparedChannel (*)(const Impl&, const ChannelSpec&);

// The table's functions, in the order of its entries (getChannelQuantityTable()).
#define NECKVAL_CHANNEL_QUANTITY(function, ...) function,
const PrepareFn kPrepare[] = {
#include "model/channel_quantity_entries.h"
};
#undef NECKVAL_CHANNEL_QUANTITY

}  // namespace

PreparedChannel SimbodyModel::Impl::prepare(const ChannelSpec& ch) const {
    const ChannelQuantityInfo* info = findChannelQuantity(ch.quantity);
    if (!info) throw std::invalid_argument("channel '" + ch.name + "': unknown quantity '" + ch.quantity + "'");
    return kPrepare[info - getChannelQuantityTable().data()](*this, ch);
}

double SimbodyModel::Impl::calc(const State& s, const Prepared& p, const ChannelSpec& ch) const {
    return ch.sign * p.read(s);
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
