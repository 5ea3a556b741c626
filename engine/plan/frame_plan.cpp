#include "engine/plan/frame_plan.h"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "engine/gl/render_pass_list.h"
#include "engine/scene/scene_loader.h"
#include "sim/obstacles/thin_parts.h"
#include "sim/obstacles/triangle_bins.h"
#include "sim/sph/particle_fill.h"

namespace fluid {

namespace {

std::string meshPassDetail(const SceneDesc& scene, bool render) {
    if (scene.meshes.empty()) return "the scene has no meshes";
    if (!render) return "no image output: nothing is drawn";
    std::size_t triangles = 0;
    for (const SceneMesh& mesh : scene.meshes) triangles += mesh.geometry->triangleCount();
    const std::size_t count = scene.meshes.size();
    const bool refracted = scene.surfaceMode == SurfaceMode::Mesh && scene.fluid.refraction;
    const std::size_t obstacles = scene.sph.obstacles.size();
    const std::string collision =
        obstacles == 0 ? "none is an obstacle: the water passes through them"
        : obstacles == count
            ? "the water flows around them (boundary particles, face collision)"
            : std::to_string(obstacles) +
                  " of them obstacles the water flows around (boundary particles, face "
                  "collision), the others passed through";
    return std::to_string(count) + (count == 1 ? " mesh, " : " meshes, ") +
           std::to_string(triangles) + " triangles, drawn opaque before the water" +
           (refracted ? std::string(" (it refracts them)") : std::string()) + ", uploaded once; " +
           collision;
}

std::string probePassDetail(const SceneDesc& scene, const FramePlan& plan) {
    if (!plan.render) return "no image output: nothing is drawn";
    if (scene.surfaceMode == SurfaceMode::Particles)
        return "surface.mode is \"particles\": no water surface reflects";
    if (plan.particleCount == 0) return "the scene has no fluid particles: no water reflects";
    const std::string face = std::to_string(kReflectionProbeFacePx);
    return "6 x " + face + "x" + face + " cubemap of the floor" +
           (scene.meshes.empty() ? std::string() : std::string(", meshes")) +
           " and sky from the domain centre, parallax-corrected in the water's reflection; " +
           (scene.lighting.sunKeyframes.empty() ? "drawn once (nothing it shows moves)"
                                                : "redrawn each frame (sun keyframes)");
}

// Mesh obstacles wholly outside the domain stop no water: most likely a position in the wrong
// units, or scenery left with "obstacle": true.
void warnOfObstaclesOutsideTheDomain(const SceneDesc& scene, std::vector<std::string>& warnings) {
    std::size_t outside = 0;
    for (const ObstacleMesh& obstacle : scene.sph.obstacles)
        if (isEmpty(intersection(boundsOf(obstacle.triangles), scene.sph.domain))) ++outside;
    if (outside == 0) return;
    warnings.push_back(outside == 1
                           ? "1 obstacle lies wholly outside the domain and stops no water"
                           : std::to_string(outside) +
                                 " obstacles lie wholly outside the domain and stop no water");
}

// Obstacles with parts thinner than the particle spacing (thin_parts.h), over at least
// kThinShareToWarn of their surface: less is a tip or a blade's edge, which a finer spacing would
// barely change.
constexpr float kThinShareToWarn = 0.01f;

void warnOfThinObstacles(const SceneDesc& scene, int threadCount,
                         std::vector<std::string>& warnings) {
    const SphParams& sph = scene.sph;
    if (sph.obstacles.empty()) return;
    ThreadPool pool(threadCount);
    const std::vector<ThinSurface> surfaces =
        thinSurfaces(sph.obstacles, sph.domain, sph.periodic, sph.particleSpacing,
                     sph.smoothingRatio * sph.particleSpacing, pool);
    // sph.obstacles holds the meshes marked as obstacles, in scene order (readMeshes).
    std::vector<std::size_t> meshOf;
    for (std::size_t m = 0; m < scene.meshes.size(); ++m)
        if (scene.meshes[m].obstacle) meshOf.push_back(m);
    if (meshOf.size() != surfaces.size())
        throw std::logic_error("the scene's obstacles do not match its meshes marked as obstacles");
    for (std::size_t k = 0; k < surfaces.size(); ++k) {
        const std::size_t m = meshOf[k];
        const float share = surfaces[k].share();
        if (share < kThinShareToWarn) continue;
        std::ostringstream note;
        note << "/meshes/" << m << " (" << scene.meshes[m].file
             << "): " << std::lround(100.0f * share)
             << " % of its surface lies on parts thinner than the particle spacing ("
             << sph.particleSpacing
             << " m), which SPH cannot resolve: water beside them reads too dense; thicken them "
                "or lower /solver/spacing";
        warnings.push_back(note.str());
    }
}

}  // namespace

const char* backendName(Backend backend) {
    return backend == Backend::Cuda ? "CUDA" : "CPU";
}

FramePlan makeFramePlan(const SceneDesc& scene, Backend backend, int threadCount) {
    FramePlan plan;
    plan.backend = backend;
    plan.threadCount = threadCount;
    // The fill itself, not the lattice's count: blocks that overlap, and the points carved out
    // around obstacles, hold fewer particles than their lattices.
    plan.particleCount = countFilledParticles(scene.sph);
    const OutputDesc& out = scene.output;
    plan.writeMp4 = !out.mp4Path.empty();
    plan.writePng = !out.pngDirectory.empty();
    plan.exportParticles = !out.particleDirectory.empty();
    const bool wantsImages = plan.writeMp4 || plan.writePng;
    plan.simulate = out.frameCount > 1 && plan.particleCount > 0;
    plan.render = wantsImages;
    plan.extractSurface =
        wantsImages && scene.surfaceMode == SurfaceMode::Mesh && plan.particleCount > 0;

    auto add = [&](std::string name, bool runs, std::string detail) {
        plan.passes.push_back({std::move(name), runs, std::move(detail)});
    };
    const std::string threads =
        backend == Backend::Cpu ? ", " + std::to_string(threadCount) + " threads" : std::string();
    add("sim", plan.simulate,
        plan.simulate ? std::string(scene.sph.method == PressureSolver::Dfsph ? "DFSPH" : "WCSPH") +
                            ", " + std::to_string(plan.particleCount) + " particles, " +
                            backendName(backend) + " backend" + threads
        : plan.particleCount == 0 ? "the scene has no fluid particles"
                                  : "a single frame shows the initial state");
    std::string surfaceReason = "metaball field + marching cubes over occupied bricks";
    if (!wantsImages)
        surfaceReason = "no image output (MP4 or PNG) is asked for";
    else if (scene.surfaceMode == SurfaceMode::Particles)
        surfaceReason = "surface.mode is \"particles\": particles are drawn directly";
    else if (plan.particleCount == 0)
        surfaceReason = "the scene has no fluid particles";
    add("surface", plan.extractSurface, surfaceReason);
    const bool mesh = scene.surfaceMode == SurfaceMode::Mesh;
    const bool meshes = !scene.meshes.empty();
    add("meshes", plan.render && meshes, meshPassDetail(scene, plan.render));
    add("probe", plan.extractSurface, probePassDetail(scene, plan));
    const RenderPassNeeds needs{mesh, !mesh, scene.fluid.refraction, meshes};
    std::string renderDetail =
        "EGL/OpenGL " + std::to_string(out.width) + "x" + std::to_string(out.height) +
        ", passes: " + describeRenderPasses(needs) +
        (out.msaaSamples > 1 ? " + " + std::to_string(out.msaaSamples) + "x MSAA resolve"
                             : std::string()) +
        // --plan has no GL context to ask; Mesa's software GL offers 4 samples.
        (out.msaaSamples > 4 ? " (more samples than Mesa's llvmpipe offers; the render checks "
                               "this GL's limit)"
                             : "") +
        ", readback";
    if (mesh && !scene.fluid.refraction) renderDetail += "; no refraction: no opaque-scene copy";
    if (!mesh) renderDetail += "; particles are drawn opaque: no refraction";
    add("render", plan.render,
        plan.render ? renderDetail : "no image output: no GL context is created");
    add("mp4", plan.writeMp4,
        plan.writeMp4 ? out.mp4Path + " (H.264 yuv420p, crf " + std::to_string(out.crf) + ")"
                      : "no MP4 path (output.mp4 is empty)");
    add("png", plan.writePng,
        plan.writePng ? out.pngDirectory + "/frame_NNNNN.png" : "no --png directory or output.png");
    add("particles", plan.exportParticles,
        plan.exportParticles ? out.particleDirectory + "/particles_NNNNN.ply (binary PLY)"
                             : "no --export-particles directory or output.particles");
    return plan;
}

void printFramePlan(const FramePlan& plan, const SceneDesc& scene, std::ostream& out) {
    const OutputDesc& o = scene.output;
    out << "Frame plan for " << scene.sourcePath << ": " << o.frameCount << " frames at " << o.fps
        << " fps (" << std::fixed << std::setprecision(2) << o.frameCount / o.fps << " s)\n";
    out.unsetf(std::ios::fixed);
    for (const auto& pass : plan.passes)
        out << "  " << (pass.runs ? "run " : "skip") << "  " << std::left << std::setw(10)
            << pass.name << pass.detail << "\n";
    for (const std::string& warning : sceneWarnings(scene, plan))
        out << "  warning: " << warning << "\n";
}

std::vector<std::string> sceneWarnings(const SceneDesc& scene, const FramePlan& plan) {
    std::vector<std::string> warnings;
    // A scene without fluid blocks is empty on purpose; blocks that hold nothing are not.
    if (!scene.sph.fluidBlocks.empty() && plan.particleCount == 0)
        warnings.push_back(
            "the fluid blocks hold no particles (obstacles fill them, or they are thinner than "
            "the particle spacing): the render shows no water");
    warnOfObstaclesOutsideTheDomain(scene, warnings);
    warnOfThinObstacles(scene, plan.threadCount, warnings);
    return warnings;
}

}  // namespace fluid
