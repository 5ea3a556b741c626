#include "engine/cli/render_command.h"

#include <cstdlib>
#include <iostream>
#include <regex>

#include "engine/cli/cli_checks.h"
#include "engine/io/atomic_output.h"
#include "engine/pipeline/render_pipeline.h"
#include "engine/pipeline/solver_factory.h"
#include "engine/plan/frame_plan.h"
#include "engine/scene/scene_loader.h"
#include "sim/core/parallel_for.h"

namespace fluid {

namespace {

// Command-line flags become JSON overrides, so they pass the same validation as the file.
nlohmann::json sceneWithFlags(const RenderCommandOptions& options) {
    nlohmann::json root = readSceneJson(options.scenePath);
    if (!root.is_object()) return root;  // parseScene reports the type error
    auto& output = root["output"];
    if (output.is_null()) output = nlohmann::json::object();  // a scene may leave it out
    if (!output.is_object()) return root;
    if (options.frames > 0) {
        output.erase("duration");
        output["frames"] = options.frames;
    }
    if (!options.size.empty()) {
        std::smatch match;
        static const std::regex pattern(R"((\d{1,5})x(\d{1,5}))");
        if (!std::regex_match(options.size, match, pattern))
            throw SceneError("--size: expected WIDTHxHEIGHT, e.g. 1280x720, got \"" + options.size +
                             "\"");
        output["width"] = std::stoi(match[1]);
        output["height"] = std::stoi(match[2]);
    }
    if (!options.outPath.empty()) output["mp4"] = options.outPath;
    if (!options.pngDirectory.empty()) output["png"] = options.pngDirectory;
    if (!options.particleDirectory.empty()) output["particles"] = options.particleDirectory;
    for (const auto& assignment : options.overrides) applyOverride(root, assignment);
    return root;
}

}  // namespace

CLI::App* addRenderCommand(CLI::App& app, RenderCommandOptions& options) {
    CLI::App* render =
        app.add_subcommand("render", "Simulate a scene and render it to MP4 and/or PNG frames.");
    render->add_option("SCENE", options.scenePath, "Scene file (JSON); see scenes/README.md")
        ->required()
        ->check(nonEmptyPath());
    render
        ->add_option("--out", options.outPath,
                     "MP4 file to write (sets /output/mp4; default render_out/<scene>.mp4)")
        ->check(nonEmptyPath());
    render->add_option("--frames", options.frames, "Number of frames (sets /output/frames)")
        ->check(integerIn(1, 1000000));
    render->add_option(
        "--size", options.size,
        "Image size WIDTHxHEIGHT, even for MP4 (sets /output/width, /output/height)");
    render->add_option("--backend", options.backend, "Simulation backend")
        ->check(CLI::IsMember({"auto", "cpu", "cuda"}))
        ->default_str("auto");
    render
        ->add_option("--threads", options.threads,
                     "CPU threads (default: all hardware threads); results do not depend on it")
        ->check(integerIn(1, 1024));
    render
        ->add_option("--png", options.pngDirectory,
                     "Also write PNG frames DIR/frame_NNNNN.png (sets /output/png)")
        ->check(nonEmptyPath());
    render
        ->add_option("--set", options.overrides,
                     "Override a scene value: --set /solver/cfl=0.3 (JSON pointer = JSON value)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    render
        ->add_option("--export-particles", options.particleDirectory,
                     "Write DIR/particles_NNNNN.ply per frame: binary PLY with position, "
                     "velocity, density (sets /output/particles)")
        ->check(nonEmptyPath());
    render
        ->add_option("--stats", options.statsPath,
                     "Write per-substep solver statistics to FILE as CSV: frame, time, dt, "
                     "max speed, density errors, pressure iterations and solve errors")
        ->check(nonEmptyPath());
    render->add_flag("--plan", options.planOnly,
                     "Print which passes run and which are skipped (and why), then exit");
    render->add_flag("--quiet,-q", options.quiet, "No progress output");
    return render;
}

int runRenderCommand(const RenderCommandOptions& options) {
    const SceneDesc scene = parseScene(sceneWithFlags(options), options.scenePath);
    const Backend backend = chooseBackend(options.backend);
    const int threads = options.threads > 0 ? options.threads : hardwareThreadCount();
    const FramePlan plan = makeFramePlan(scene, backend, threads);
    std::vector<NamedPath> inputs = {{"the scene file", options.scenePath}};
    for (const SceneMesh& mesh : scene.meshes) {
        inputs.push_back({"a mesh file", mesh.file});
        inputs.push_back({"a mesh texture", mesh.material.texturePath});
    }
    const std::vector<NamedPath> outputs = {
        {"--out (/output/mp4)", plan.writeMp4 ? scene.output.mp4Path : ""},
        {"--stats", options.statsPath}};
    for (const NamedPath& output : outputs)
        if (!output.path.empty()) requireReplaceableOutput(output.path);  // --plan says so too
    requireDistinctOutputs(outputs, inputs);
    std::vector<NamedPath> files = outputs;
    files.insert(files.end(), inputs.begin(), inputs.end());
    requireOutsideFrameSeries(
        {{"--png (/output/png)", plan.writePng ? scene.output.pngDirectory : "", "frame_", ".png"},
         {"--export-particles (/output/particles)",
          plan.exportParticles ? scene.output.particleDirectory : "", "particles_", ".ply"}},
        files);
    if (options.planOnly) {
        printFramePlan(plan, scene, std::cout);
        return 0;
    }
    // Not errors: the render is still what the scene says, but rarely what was meant.
    for (const std::string& warning : sceneWarnings(scene, plan))
        std::cerr << "fluidsim: warning: " << warning << "\n";
    const bool quiet = options.quiet || std::getenv("FLUIDSIM_QUIET") != nullptr;
    runRenderPipeline(scene, plan, quiet, options.statsPath);
    return 0;
}

}  // namespace fluid
