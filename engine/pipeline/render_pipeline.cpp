#include "engine/pipeline/render_pipeline.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "engine/gl/egl_context.h"
#include "engine/gl/render_target.h"
#include "engine/gl/renderer.h"
#include "engine/gl/shader_directory.h"
#include "engine/io/mp4_writer.h"
#include "engine/io/ply_writer.h"
#include "engine/io/png_writer.h"
#include "engine/io/progress.h"
#include "engine/io/stats_csv_writer.h"
#include "engine/pipeline/fluid_frame_source.h"
#include "engine/pipeline/frame_queue.h"
#include "engine/pipeline/solver_factory.h"
#include "engine/scene/camera_path.h"
#include "engine/scene/scene_error.h"
#include "engine/scene/sun_path.h"
#include "sim/core/stop_request.h"
#include "sim/sph/solver.h"

namespace fluid {

namespace {

using Clock = std::chrono::steady_clock;

// Wall time spent in each stage, for the summary line and for benchmarks.
struct StageTimes {
    double sim = 0, surface = 0, render = 0, readback = 0, exportParticles = 0;  // s, frame loop
    double encodeWait = 0;  // s the frame loop waited for the encoder thread
    double encode = 0;      // s the encoder thread worked (overlaps the others)
    double wall = 0;        // s, whole loop
};

class StageTimer {
  public:
    explicit StageTimer(double& accumulator) : m_accumulator(accumulator), m_start(Clock::now()) {}
    ~StageTimer() {
        m_accumulator += std::chrono::duration<double>(Clock::now() - m_start).count();
    }

  private:
    double& m_accumulator;
    Clock::time_point m_start;
};

std::filesystem::path particleFramePath(const std::filesystem::path& directory, int frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "particles_%05d.ply", frame);
    return directory / name;
}

void printSummary(const FramePlan& plan, const SceneDesc& scene, const StageTimes& times,
                  int frames) {
    const double perFrame = 1000.0 / frames;  // ms per frame
    std::fprintf(stderr,
                 "%d frames in %.1f s (%.2f frames/s); per frame: sim %.1f ms, surface %.1f ms, "
                 "render %.1f ms, readback %.1f ms, particle export %.1f ms, waiting for encoder "
                 "%.1f ms; encoder thread %.1f ms (overlapped)\n",
                 frames, times.wall, times.wall > 0 ? frames / times.wall : 0.0,
                 times.sim * perFrame, times.surface * perFrame, times.render * perFrame,
                 times.readback * perFrame, times.exportParticles * perFrame,
                 times.encodeWait * perFrame, times.encode * perFrame);
    if (plan.writeMp4) std::fprintf(stderr, "wrote %s\n", scene.output.mp4Path.c_str());
    if (plan.writePng)
        std::fprintf(stderr, "wrote %s/frame_*.png\n", scene.output.pngDirectory.c_str());
    if (plan.exportParticles)
        std::fprintf(stderr, "wrote %s/particles_*.ply\n", scene.output.particleDirectory.c_str());
}

// The end of an interrupted run's message: the MP4 and statistics are whole-run files, removed
// unfinished; PNG frames and particle files are one per frame, and those of the frames done stay.
std::string whatAnInterruptLeaves(const FramePlan& plan) {
    if (!plan.writePng && !plan.exportParticles) return "; no finished output was written";
    return std::string("; no MP4 or statistics were written, the ") +
           (plan.writePng && plan.exportParticles ? "PNG frames and particle files"
            : plan.writePng                       ? "PNG frames"
                                                  : "particle files") +
           " of the frames done are kept";
}

// A scene may ask for up to 16 samples, the most any GL offers; the GL it renders with may offer
// fewer (llvmpipe: 4). The setting to change is the scene's, so the error names it.
void checkSamplesFitTheGl(const SceneDesc& scene, const EglContext& context) {
    const int most = RenderTarget::maxSamples();
    if (scene.output.msaaSamples <= most) return;
    throw SceneError(scene.sourcePath + ": /output/msaa: " +
                     std::to_string(scene.output.msaaSamples) + " samples, but this OpenGL (" +
                     context.glRenderer() + ") offers at most " + std::to_string(most));
}

}  // namespace

void runRenderPipeline(const SceneDesc& scene, const FramePlan& plan, bool quiet,
                       const std::filesystem::path& statsPath) {
    const OutputDesc& output = scene.output;
    std::unique_ptr<Solver> solver = makeSolver(scene.sph, plan);
    // The frame the running advance() leads to, for the statistics rows and error messages.
    int simulatedFrame = 0;
    std::optional<StatsCsvWriter> stats;
    if (!statsPath.empty()) {
        stats.emplace(statsPath);
        solver->setSubstepObserver(
            [&](const SubstepStats& substep) { stats->write(simulatedFrame, substep); });
    }

    std::unique_ptr<EglContext> context;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<FluidFrameSource> fluidSource;
    if (plan.render) {
        context = EglContext::create(plan.backend == Backend::Cuda ? plan.cudaDevice : -1);
        checkSamplesFitTheGl(scene, *context);
        renderer = std::make_unique<Renderer>(RenderSettings{
            output.width, output.height, output.msaaSamples, resolveShaderDirectory()});
        fluidSource = makeFluidFrameSource(scene, plan, *solver, *renderer);
    }
    std::optional<Mp4Writer> mp4;
    if (plan.writeMp4)
        mp4.emplace(output.mp4Path, output.width, output.height, output.fps, output.crf);
    // Encoding and PNG writing run on their own thread, two frames deep, while the renderer
    // keeps up to three frames in flight in its pixel-buffer ring.
    std::optional<FrameQueue> encoder;
    if (plan.render)
        encoder.emplace(2, [&](const ImageRgba8& image, int frame) {
            if (mp4) mp4->writeFrame(image);
            if (plan.writePng) writePng(framePath(output.pngDirectory, frame), image);
        });

    StageTimes times;
    int framesCollected = 0;
    ImageRgba8 spare;
    // Moves finished readbacks to the encoder; waits for the GPU only when `wait` is set.
    const auto collectFrames = [&](bool wait, bool untilEmpty) {
        for (;;) {
            if (spare.pixels.empty()) spare = encoder->acquire();
            bool collected = false;
            {
                StageTimer timer(times.readback);
                collected = renderer->collectFrame(spare, wait);
            }
            if (!collected) return;
            StageTimer timer(times.encodeWait);
            encoder->push(std::move(spare), framesCollected++);
            spare = {};
            if (!untilEmpty) return;
        }
    };

    Progress progress(output.frameCount, "frame", quiet);
    const auto loopStart = Clock::now();
    for (int frame = 0; frame < output.frameCount; ++frame) {
        if (stopRequested())
            throw Interrupted("interrupted at frame " + std::to_string(frame) +
                              whatAnInterruptLeaves(plan));
        if (frame > 0 && plan.simulate) {
            StageTimer timer(times.sim);
            simulatedFrame = frame;
            try {
                solver->advance(1.0 / output.fps);
            } catch (const SimulationError& error) {
                throw SimulationError("frame " + std::to_string(frame) + ": " + error.what());
            } catch (const Interrupted& stop) {  // within the frame's substeps
                throw Interrupted("frame " + std::to_string(frame) + ": " + stop.what() +
                                  whatAnInterruptLeaves(plan));
            }
        }
        if (plan.render) {
            const LightingDesc lighting = lightingAt(scene.lighting, frame / output.fps);
            RenderFrameInputs inputs;
            inputs.camera = cameraAt(scene.camera, frame / output.fps);
            inputs.lighting = &lighting;
            inputs.meshes = &scene.meshes;
            inputs.fluid = scene.fluid;
            inputs.domain = scene.sph.domain;
            inputs.particleRadius = 0.5f * scene.sph.particleSpacing;
            {
                StageTimer timer(times.surface);
                fluidSource->prepare(inputs);
            }
            if (renderer->readbackFull()) collectFrames(/*wait=*/true, /*untilEmpty=*/false);
            {
                StageTimer timer(times.render);
                renderer->renderAsync(inputs);
            }
            collectFrames(/*wait=*/false, /*untilEmpty=*/true);
        }
        if (plan.exportParticles) {
            StageTimer timer(times.exportParticles);
            writeParticlePly(particleFramePath(output.particleDirectory, frame),
                             solver->particles());
        }
        progress.update(frame + 1);
    }
    if (encoder) {
        collectFrames(/*wait=*/true, /*untilEmpty=*/true);
        StageTimer timer(times.encodeWait);
        encoder->drain();
        times.encode = encoder->consumerSeconds();
    }
    if (mp4) mp4->finish();
    if (stats) stats->finish();
    times.wall = std::chrono::duration<double>(Clock::now() - loopStart).count();
    progress.finish();
    if (!quiet) printSummary(plan, scene, times, output.frameCount);
    if (stats && !quiet) std::fprintf(stderr, "wrote %s\n", statsPath.string().c_str());
}

}  // namespace fluid
