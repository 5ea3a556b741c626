// WCSPH's options for flows without a free surface (the Taylor–Green setup): the Wendland kernel,
// negative pressure and planar motion, their scene keys, and DFSPH refusing them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "engine/scene/scene_loader.h"
#include "sim/sph/solver.h"
#include "tests/support/scene_error.h"

namespace fluid {
namespace {

constexpr float kPi = 3.14159265f;

// A 0.2 m box periodic on every axis, filled at Δx = 2 cm (1 000 particles), no gravity.
SphParams periodicBlock() {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.2f, 0.2f, 0.2f}};
    p.periodic = {true, true, true};
    p.gravity = {};
    p.particleSpacing = 0.02f;
    p.speedOfSound = 10.0f;
    p.fluidBlocks.push_back({p.domain, {}});
    return p;
}

// The particle mass is calibrated on the Wendland lattice sum too, so the lattice starts at ρ0
// and, with nothing to push it, stays at rest.
TEST(WendlandKernel, ARestingLatticeIsAtRestDensityAndStaysStill) {
    SphParams p = periodicBlock();
    p.kernelShape = KernelShape::Wendland;
    p.smoothingRatio = 3.0f;
    auto solver = makeCpuSolver(p, 2);
    for (const float rho : solver->particles().density) ASSERT_NEAR(rho, 1000.0f, 0.01f);
    for (int frame = 0; frame < 3; ++frame) solver->advance(1.0 / 60.0);
    float fastest = 0.0f;
    for (const Vec3& v : solver->particles().velocity) fastest = std::max(fastest, length(v));
    EXPECT_LT(fastest, 1e-5f);
}

// A periodic block with a 4 cm gap along z: the layers facing the gap miss neighbours and are
// under tension. Kept, their pressure is the Tait formula's, below 0; clamped, it is 0.
TEST(NegativePressure, IsKeptOnlyWhenAsked) {
    SphParams p = periodicBlock();
    p.fluidBlocks[0].box.hi.z = 0.16f;
    auto clamped = makeCpuSolver(p, 1);
    p.negativePressure = true;
    auto tension = makeCpuSolver(p, 1);
    const ParticleState& s = tension->particles();
    ASSERT_EQ(clamped->particles().size(), s.size());
    const float stiffness = 1000.0f * 100.0f / 7.0f;  // Pa, B = ρ0·c0²/γ
    int underTension = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const float tait = stiffness * (std::pow(s.density[i] / 1000.0f, 7.0f) - 1.0f);
        ASSERT_NEAR(s.pressure[i], tait, 1e-3f * stiffness);
        ASSERT_EQ(clamped->particles().pressure[i], std::max(tait, 0.0f)) << i;
        if (s.pressure[i] < -0.01f * stiffness) ++underTension;
    }
    EXPECT_GE(underTension, 200);  // the two layers on each side of the gap: 4 × 100
}

// A periodic shear flow u = U·sin(2π y/L) along x in a slab: with planar motion no particle
// gains z velocity or moves along z, while the flow itself runs and decays.
TEST(PlanarMotion, HoldsZVelocityAndPositionAtTheirStart) {
    SphParams p = periodicBlock();
    p.planar = true;
    p.negativePressure = true;
    p.artificialViscosity = 0.0f;
    p.dynamicViscosity = 1.0f;
    p.fluidBlocks.clear();
    const float dx = p.particleSpacing;
    for (int j = 0; j < 10; ++j) {
        const float y = (static_cast<float>(j) + 0.5f) * dx;
        const Vec3 u{0.3f * std::sin(2.0f * kPi * y / 0.2f), 0.0f, 0.05f};  // z speed dropped
        p.fluidBlocks.push_back(
            {{{0, static_cast<float>(j) * dx, 0}, {0.2f, y + 0.5f * dx, 0.2f}}, u});
    }
    auto solver = makeCpuSolver(p, 2);
    std::set<float> layers;  // m, the start's z layers
    for (const Vec3& x : solver->particles().position) layers.insert(x.z);
    double startMomentum = 0.0;
    for (const Vec3& v : solver->particles().velocity) startMomentum += std::fabs(v.x);
    for (int frame = 0; frame < 3; ++frame) solver->advance(1.0 / 60.0);
    const ParticleState& s = solver->particles();
    double momentum = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        ASSERT_EQ(s.velocity[i].z, 0.0f);
        // Particles are re-sorted by cell, so each is checked against the start's z layers.
        ASSERT_EQ(layers.count(s.position[i].z), 1u) << "z = " << s.position[i].z;
        momentum += std::fabs(s.velocity[i].x);
    }
    ASSERT_EQ(layers.size(), 10u);
    EXPECT_LT(momentum, startMomentum);  // the shear decays
    EXPECT_GT(momentum, 0.5 * startMomentum);
    // The same flow without the constraint keeps the z drift it started with.
    p.planar = false;
    auto free = makeCpuSolver(p, 2);
    free->advance(1.0 / 60.0);
    EXPECT_GT(std::fabs(free->particles().velocity[0].z), 0.04f);
}

TEST(FlowOptions, DfsphRefusesThem) {
    const auto refusal = [](SphParams p) {
        p.method = PressureSolver::Dfsph;
        p.gravity = {0.0f, -9.81f, 0.0f};
        p.periodic = {false, false, false};
        try {
            makeCpuSolver(p, 1);
        } catch (const std::runtime_error& error) {
            return std::string(error.what());
        }
        return std::string("accepted");
    };
    SphParams p = periodicBlock();
    p.kernelShape = KernelShape::Wendland;
    EXPECT_NE(refusal(p).find("need the WCSPH solver"), std::string::npos) << refusal(p);
    p = periodicBlock();
    p.planar = true;
    EXPECT_NE(refusal(p).find("need the WCSPH solver"), std::string::npos) << refusal(p);
    p = periodicBlock();
    p.negativePressure = true;
    EXPECT_NE(refusal(p).find("need the WCSPH solver"), std::string::npos) << refusal(p);
    p = periodicBlock();
    p.viscosityModel = ViscosityModel::Morris;
    EXPECT_NE(refusal(p).find("need the WCSPH solver"), std::string::npos) << refusal(p);
}

TEST(FlowOptions, SceneKeysAreReadAndChecked) {
    const auto parse = [](const char* text) {
        return parseScene(nlohmann::json::parse(text), "scene.json");
    };
    const SceneDesc plain = parse("{}");
    EXPECT_EQ(plain.sph.kernelShape, KernelShape::Muller);
    EXPECT_FALSE(plain.sph.negativePressure);
    EXPECT_FALSE(plain.sph.planar);
    const SceneDesc scene =
        parse(R"({"solver": {"kernel": "wendland", "negative_pressure": true, "planar": true}})");
    EXPECT_EQ(scene.sph.kernelShape, KernelShape::Wendland);
    EXPECT_TRUE(scene.sph.negativePressure);
    EXPECT_TRUE(scene.sph.planar);
    const auto message = [](const char* text) {
        return test::sceneErrorOf(nlohmann::json::parse(text), "scene.json");
    };
    EXPECT_NE(message(R"({"solver": {"kernel": "gaussian"}})").find("/solver/kernel"),
              std::string::npos)
        << message(R"({"solver": {"kernel": "gaussian"}})");
    EXPECT_EQ(message(R"({"solver": {"planar": 1}})"),
              "scene.json: /solver/planar: must be true or false, got a number");
    EXPECT_EQ(message(R"({"solver": {"method": "dfsph", "kernel": "wendland"}})"),
              "scene.json: /solver/kernel: needs solver/method \"wcsph\"");
    EXPECT_EQ(message(R"({"solver": {"method": "dfsph", "planar": true}})"),
              "scene.json: /solver/planar: needs solver/method \"wcsph\"");
    EXPECT_EQ(message(R"({"solver": {"method": "dfsph", "negative_pressure": true}})"),
              "scene.json: /solver/negative_pressure: needs solver/method \"wcsph\"");
    EXPECT_EQ(message(R"({"solver": {"method": "dfsph", "viscosity_operator": "morris"}})"),
              "scene.json: /solver/viscosity_operator: needs solver/method \"wcsph\"");
}

}  // namespace
}  // namespace fluid
