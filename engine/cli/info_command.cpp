#include "engine/cli/info_command.h"

#include <iostream>

#include "engine/gl/egl_context.h"
#include "engine/gl/shader_directory.h"
#include "sim/core/parallel_for.h"
#include "sim/cuda/cuda_devices.h"

namespace fluid {

CLI::App* addInfoCommand(CLI::App& app) {
    return app.add_subcommand(
        "info", "Show build options, CUDA devices and the EGL/OpenGL device renders would use.");
}

int runInfoCommand() {
    std::cout << "FluidSim " << FLUIDSIM_VERSION << "\n"
              << "  build:          " << (cudaCompiledIn() ? "CUDA sources compiled" : "CPU only")
              << ", CPU backend, " << hardwareThreadCount() << " hardware threads\n";
    std::string whyNone;
    const auto devices = listCudaDevices(whyNone);
    if (devices.empty()) std::cout << "  CUDA devices:   none (" << whyNone << ")\n";
    for (const auto& device : devices)
        std::cout << "  CUDA device " << device.index << ":  " << device.name << ", compute "
                  << device.computeMajor << "." << device.computeMinor << ", "
                  << device.totalMemoryBytes / (1024 * 1024) << " MiB\n";
    try {
        const std::string shaders = resolveShaderDirectory().string();  // before the label
        std::cout << "  shaders:        " << shaders << "\n";
    } catch (const std::exception& error) {
        std::cout << "  shaders:        not found (" << error.what() << ")\n";
    }
    try {
        const auto context = EglContext::create(devices.empty() ? -1 : devices.front().index);
        std::cout << "  EGL:            " << context->eglVendor() << " " << context->eglVersion()
                  << ", " << context->deviceDescription() << "\n"
                  << "  OpenGL:         " << context->glVersion() << "\n"
                  << "  GL vendor:      " << context->glVendor() << "\n"
                  << "  GL renderer:    " << context->glRenderer() << "\n";
    } catch (const std::exception& error) {
        std::cout << "  EGL/OpenGL:     unavailable (" << error.what() << ")\n";
    }
    return 0;
}

}  // namespace fluid
