// fluidsim: command-line entry. Exit codes: 0 success, 1 user error (bad scene, flag, input or
// a simulation that cannot go on), 130 interrupted; anything else is a bug.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>

#include "engine/cli/bench_command.h"
#include "engine/cli/cli_checks.h"
#include "engine/cli/compare_command.h"
#include "engine/cli/info_command.h"
#include "engine/cli/render_command.h"
#include "engine/cli/validate_command.h"
#include "engine/gl/graphics_error.h"
#include "engine/io/output_error.h"
#include "engine/pipeline/interrupt.h"
#include "engine/scene/scene_error.h"
#include "sim/sph/solver.h"

namespace {

// One line, exit 1: the user can fix these (scene, flags, inputs, outputs, GPU/driver set-up).
int reportUserError(const std::exception& error) {
    std::cerr << "fluidsim: error: " << error.what() << "\n";
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"FluidSim: SPH fluid simulation rendered off-screen to PNG frames and H.264 MP4.",
                 "fluidsim"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(FLUIDSIM_VERSION));
    app.footer("Run 'fluidsim SUBCOMMAND --help' for the options of each subcommand.");

    fluid::RenderCommandOptions renderOptions;
    CLI::App* render = fluid::addRenderCommand(app, renderOptions);
    CLI::App* info = fluid::addInfoCommand(app);
    fluid::CompareCommandOptions compareOptions;
    CLI::App* compare = fluid::addCompareCommand(app, compareOptions);
    fluid::ValidateCommandOptions validateOptions;
    CLI::App* validate = fluid::addValidateCommand(app, validateOptions);
    fluid::BenchCommandOptions benchOptions;
    CLI::App* bench = fluid::addBenchCommand(app, benchOptions);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "fluidsim: error: " << fluid::describeParseError(app, e) << "\n";
        return 1;
    }

    fluid::installInterruptHandlers();
    try {
        if (render->parsed()) return fluid::runRenderCommand(renderOptions);
        if (info->parsed()) return fluid::runInfoCommand();
        if (compare->parsed()) return fluid::runCompareCommand(compareOptions);
        if (validate->parsed()) return fluid::runValidateCommand(validateOptions);
        if (fluid::benchAccuracyParsed(bench)) return fluid::runBenchAccuracyCommand(benchOptions);
    } catch (const fluid::Interrupted& e) {
        std::cerr << "fluidsim: " << e.what() << "\n";
        return 130;
    } catch (const fluid::SceneError& e) {
        return reportUserError(e);
    } catch (const fluid::SimulationError& e) {
        return reportUserError(e);
    } catch (const fluid::OutputError& e) {
        return reportUserError(e);
    } catch (const fluid::InputError& e) {
        return reportUserError(e);
    } catch (const fluid::GraphicsError& e) {
        return reportUserError(e);
    } catch (const std::bad_alloc&) {
        // Not a bug: an input too large for this machine (a scene, mesh or image).
        std::cerr << "fluidsim: error: out of memory (an input too large for this machine?)\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "fluidsim: internal error (a bug, please report it): " << e.what() << "\n";
        return 70;
    }
    return 0;
}
