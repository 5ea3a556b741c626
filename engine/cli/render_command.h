#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace fluid {

struct RenderCommandOptions {
    std::string scenePath;
    std::string outPath;
    int frames = 0;    // 0 = the scene's
    std::string size;  // "WxH", empty = the scene's
    std::string backend = "auto";
    int threads = 0;  // 0 = all hardware threads
    std::string pngDirectory;
    std::vector<std::string> overrides;
    std::string particleDirectory;
    std::string statsPath;  // CSV of per-substep solver statistics, empty = none
    bool planOnly = false;
    bool quiet = false;
};

CLI::App* addRenderCommand(CLI::App& app, RenderCommandOptions& options);
int runRenderCommand(const RenderCommandOptions& options);

}  // namespace fluid
