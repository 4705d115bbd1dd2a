// SimbodyModel::Impl: the built system and what its output channels read,
// shared by builder.cpp (building the system: bodies, joints, the drive and
// the joint-law force) and builder_channels.cpp (the output channels: each
// ChannelSpec looked up once, then read from a state). Internal to
// neckval_model; include model/builder.h elsewhere.
#pragma once
#include <Simbody.h>

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/builder.h"
#include "model/builder_spatial.h"
#include "model/force_laws.h"

namespace neckval {
namespace builder_detail {

inline SimTK::Vec3 vec3(const Param& p) { return SimTK::Vec3(p.value.at(0), p.value.at(1), p.value.at(2)); }

// One free coordinate of a joint: the mobilized body that carries it and
// its index there.
struct Coordinate {
    SimTK::MobilizedBodyIndex mbx;
    int index = 0;
};

// One joint law acting on one coordinate.
struct LawEntry {
    SimTK::MobilizedBodyIndex mbx;
    int qi = 0;  // coordinate index within mbx
    std::string joint;
    const JointLawInfo* law = nullptr;  // its table entry
    bool rotational = true;             // acts on a rotation (else a translation)
    std::vector<Param> params;          // in the table's order, looked up by name; missing: empty
    bool time_varying = false;
    SimTK::DiscreteVariableIndex anchorIx;  // laws with history only
    // The coordinate's slots in the state's q and u (fixed from Model
    // stage on: pins and sliders have no quaternions).
    int qx = -1, ux = -1;
    LawValues values;  // a law that does not vary in time: evaluated once

    // The parameter values at t, missing ones at the table's default.
    LawValues evaluate(double t) const {
        LawValues v(params.size());
        for (size_t i = 0; i < params.size(); ++i)
            v[i] = params[i].value.empty() ? law->params[i].default_value : params[i].at(t);
        return v;
    }
    // The values at t: `scratch` holds them if they vary in time.
    const LawValues& valuesAt(double t, LawValues& scratch) const {
        return time_varying ? (scratch = evaluate(t)) : values;
    }
};

// One relative_rotation law (rotational_stop): a torque between two bodies
// on the first Bryant angle (y, z, x) of `body` relative to `parent`, from
// their relative orientation in the nominal geometry (R0, the default
// state's).
struct BodyPairLawEntry {
    SimTK::MobilizedBodyIndex body, parent;
    std::string name;
    const JointLawInfo* law = nullptr;
    std::vector<Param> params;
    SimTK::Rotation R0;  // ~R_G,parent R_G,body at rest
    // Relabels the law's axis as y (the cyclic permutation taking the order
    // (axis, next, next) to (y, z, x)): C e_axis = e_y.
    SimTK::Rotation C;
    LawValues values;  // at t = 0 (constant laws)
    bool time_varying = false;
    LawValues evaluate(double t) const {
        LawValues v(params.size());
        for (size_t i = 0; i < params.size(); ++i)
            v[i] = params[i].value.empty() ? law->params[i].default_value : params[i].at(t);
        return v;
    }
};

class JointLawForce;     // builder.cpp: the laws as one Force::Custom
class BodyPairLawForce;  // builder.cpp: the relative_rotation laws

// A channel with its names looked up: what its quantity's function
// (model/channel_quantity_entries.h) made of the channel's bodies,
// stations, state slots and laws, read from a state (before the channel's
// sign).
struct PreparedChannel {
    std::function<double(const SimTK::State&)> read;
};

}  // namespace builder_detail

struct SimbodyModel::Impl {
    using Coordinate = builder_detail::Coordinate;
    using LawEntry = builder_detail::LawEntry;
    using JointLawForce = builder_detail::JointLawForce;
    ModelSpec spec;
    BaseDrive drive;
    BaseDrive rotation;      // optional pitch of the slid base (<base>.rotation_accel_y)
    BaseDrive translation2;  // optional second slide (<base>.translation2_accel)
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    std::map<std::string, SimTK::MobilizedBodyIndex> bodyIx;
    std::map<std::string, Coordinate> coords;  // "<joint>.rotation" / "<joint>.translation"
    std::vector<LawEntry> laws;
    const JointLawForce* lawForce = nullptr;
    std::vector<builder_detail::BodyPairLawEntry> pairLaws;
    const builder_detail::BodyPairLawForce* pairForce = nullptr;
    SimTK::Vec3 gravity;
    std::map<std::string, SimTK::Vec3> initialInRef;  // "<body>.<point>|<ref>" -> p at t=0
    std::unique_ptr<spatial::SpatialParts> spatial;   // seed 002's 3-D parts and quantities
    std::unique_ptr<SimTK::State> equilibrium;        // initial_state.equilibrium: the solved start
    EquilibriumReport equilibriumReport;
    using Prepared = builder_detail::PreparedChannel;
    std::vector<Prepared> prepared;  // prepareChannels
    std::vector<ChannelSpec> preparedSpecs;
    Prepared prepare(const ChannelSpec& ch) const;                                       // builder_channels.cpp
    double calc(const SimTK::State& s, const Prepared& p, const ChannelSpec& ch) const;  // builder_channels.cpp
    void solveEquilibrium();
    // The laws' resistive moment (force) of entry e at s (builder.cpp).
    double calcLawTau(const SimTK::State& s, const LawEntry& e) const;
    double calcPairLawTau(const SimTK::State& s, const builder_detail::BodyPairLawEntry& e) const;  // builder.cpp

    const SimTK::MobilizedBody& mob(const std::string& body) const {
        if (body == "ground") return matter.getGround();
        const auto it = bodyIx.find(body);
        if (it == bodyIx.end()) throw std::invalid_argument("model " + spec.id + ": no body '" + body + "'");
        return matter.getMobilizedBody(it->second);
    }
    SimTK::Vec3 station(const std::string& body, const std::string& point) const {
        if (point.empty() || point == "com") return builder_detail::vec3(spec.params.at(body + ".com"));
        const auto it = spec.params.find(body + ".point." + point);
        if (it == spec.params.end())
            throw std::invalid_argument("model " + spec.id + ": body '" + body + "' has no point '" + point + "'");
        return builder_detail::vec3(it->second);
    }
    double param(const std::string& name, double def) const {
        const auto it = spec.params.find(name);
        return it == spec.params.end() ? def : it->second.scalar();
    }

    // Building (builder.cpp): one builder per joint kind; each returns the
    // body's mobilized body and registers its free coordinates.
    SimTK::Rotation slideFrame(const BodySpec& b) const;
    SimTK::MobilizedBodyIndex addPin(SimTK::MobilizedBody& parent, const BodySpec& b, const SimTK::Body& body,
                                     bool driven);
    SimTK::MobilizedBodyIndex addSlider(SimTK::MobilizedBody& parent, const BodySpec& b, const SimTK::Body& body,
                                        bool driven);
    BaseDrive& extraDrive(BaseDrive& d, const std::string& name);
    SimTK::MobilizedBodyIndex addSliderChain(SimTK::MobilizedBody& parent, const BodySpec& b, const SimTK::Body& body);
    SimTK::MobilizedBodyIndex addPinSlider(SimTK::MobilizedBody& parent, const BodySpec& b, const SimTK::Body& body);
    SimTK::MobilizedBodyIndex addWeld(SimTK::MobilizedBody& parent, const BodySpec& b, const SimTK::Body& body);
};

}  // namespace neckval
