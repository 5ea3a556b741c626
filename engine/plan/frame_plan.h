#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "engine/scene/scene_desc.h"

namespace fluid {

enum class Backend { Cpu, Cuda };

// One pass of a frame and whether it runs; `detail` says what it does, or why it was skipped.
struct PlannedPass {
    std::string name;
    bool runs = false;
    std::string detail;
};

// Which passes a scene needs, decided once from the scene and its outputs before any work, so
// nothing runs that no output uses (DESIGN.md, "Skip what a scene doesn't need").
struct FramePlan {
    Backend backend = Backend::Cpu;
    int threadCount = 1;
    int cudaDevice = 0;  // CUDA runtime ordinal when backend is Cuda
    std::size_t particleCount = 0;
    bool simulate = false;        // the SPH solver advances between frames
    bool extractSurface = false;  // scalar field + marching cubes each frame
    bool render = false;          // an EGL/OpenGL context and the render passes
    bool writeMp4 = false;
    bool writePng = false;
    bool exportParticles = false;
    std::vector<PlannedPass> passes;  // in execution order, skipped ones included
};

FramePlan makeFramePlan(const SceneDesc& scene, Backend backend, int threadCount);

// What the scene does that is rarely what was meant, one line each: fluid blocks that hold no
// particles, mesh obstacles wholly outside the domain, and obstacles with parts thinner than the
// particle spacing (sim/obstacles/thin_parts.h). --plan lists them, a render prints each as a
// warning and still runs. The thin parts' check walks the obstacles' faces (at most 10⁵ points
// each, on the plan's threads), so it runs once the command line has been checked.
std::vector<std::string> sceneWarnings(const SceneDesc& scene, const FramePlan& plan);

// The table `fluidsim render --plan` prints.
void printFramePlan(const FramePlan& plan, const SceneDesc& scene, std::ostream& out);

const char* backendName(Backend backend);

}  // namespace fluid
