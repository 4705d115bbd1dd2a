// The joint-law table: names matched by name, defaults from the law's
// struct, bounds, roles, and docs/case-format.md generated from it.
#include <gtest/gtest.h>

#include <set>

#include "common/generated_docs.h"
#include "model/force_laws.h"

namespace neckval {
namespace {

TEST(LawTable, EveryLawHasItsFunctionsAndUniqueParameterNames) {
    for (const auto& l : getJointLawTable()) {
        SCOPED_TRACE(l.type);
        EXPECT_TRUE(l.coordinate == "rotation" || l.coordinate == "translation" || l.coordinate == "relative_rotation");
        EXPECT_TRUE(l.torque && l.elastic_energy && l.elastic_torque);
        EXPECT_EQ(bool(l.update_history), l.has_history);
        std::set<std::string> names;
        int damping = 0, roles = 0;
        for (const auto& p : l.params) {
            EXPECT_TRUE(names.insert(p.name).second) << p.name;
            EXPECT_FALSE(p.si_unit.empty()) << p.name;
            damping += p.role == ParamRole::damping;
            roles += p.role != ParamRole::none;
        }
        // A contact between two bodies is no joint: the joint effects'
        // stiffness and damping scales must not reach it.
        if (l.coordinate == "relative_rotation") EXPECT_EQ(roles, 0) << "a contact's parameters have no joint role";
        else EXPECT_EQ(damping, 1) << "the damping effects scale exactly one parameter per law";
    }
    EXPECT_THROW(findJointLaw("maxwell"), std::invalid_argument);
}

// A value set through the table reaches the struct field of the same name:
// ATB with only the stop set (k1 = 0) gives the stop torque k_stop (th - th_stop).
TEST(LawTable, ParametersReachTheirFieldByName) {
    const JointLawInfo& atb = findJointLaw("atb_flexure");
    LawValues v;
    for (const auto& p : atb.params) v.push_back(p.default_value);
    v[atb.findParamIndex("th_stop")] = 0.5;
    v[atb.findParamIndex("k_stop")] = 100.0;
    // 100 N m/rad * (0.6 - 0.5) rad = 10 N m; at rest no friction, no damping.
    EXPECT_NEAR(atb.torque(v, 0.6, 0.0, {}), 10.0, 1e-12);
    EXPECT_NEAR(atb.elastic_energy(v, 0.6), 0.5 * 100.0 * 0.01, 1e-12);
    // Defaults are those of the law's struct (om_full = 1 rad/s: no division by 0).
    EXPECT_EQ(atb.params[atb.findParamIndex("om_full")].default_value, 1.0);
    EXPECT_THROW(atb.findParamIndex("kl1"), std::invalid_argument);
}

TEST(LawTable, BoundsNameTheMeaning) {
    const JointLawInfo& atb = findJointLaw("atb_flexure");
    EXPECT_EQ(atb.params[atb.findParamIndex("E")].findProblem(1.5),
              "must lie in [0, 1] (energy dissipation coefficient (stop unloading))");
    EXPECT_EQ(atb.params[atb.findParamIndex("th_stop")].findProblem(0), "must be > 0 (joint stop angle)");
    EXPECT_EQ(atb.params[atb.findParamIndex("k1")].findProblem(-1), "must be >= 0 (linear flexure spring coefficient)");
    const JointLawInfo& sd = findJointLaw("spring_damper");
    EXPECT_NE(sd.params[sd.findParamIndex("e_lo")].findProblem(0.1), "");
    EXPECT_EQ(sd.params[sd.findParamIndex("th0")].findProblem(-1), "");
}

TEST(LawTable, CaseFormatDocMatchesTheTable) {
    EXPECT_EQ(testing::checkGeneratedBlock(std::string(NECKVAL_SOURCE_DIR) + "/docs/case-format.md", "joint laws",
                                           formatJointLawTable()),
              "");
}

}  // namespace
}  // namespace neckval
