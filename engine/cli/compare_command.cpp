#include "engine/cli/compare_command.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/cli/cli_checks.h"
#include "engine/compare/comparison.h"
#include "engine/compare/comparison_summary.h"
#include "engine/compare/heat_map.h"
#include "engine/io/output_error.h"
#include "engine/io/png_writer.h"
#include "sim/core/parallel_for.h"

namespace fluid {
namespace {

// render's bound too: each thread is started up front, and --threads 100000 hung.
constexpr int kMaxThreads = 1024;
// FLIP's filter radius grows with the pixels per degree (135 px at 1000) and overflows int
// near 1e10; displays and prints are far below 1000 (a 4K screen at arm's length: 67).
constexpr int kMaxPixelsPerDegree = 1000;

std::string formatted(const char* format, double value) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

// JSON has no infinity; identical images' PSNR is written as the string "inf", which
// float("inf") and the like read back.
nlohmann::ordered_json psnrJson(double psnrDb) {
    if (std::isinf(psnrDb)) return "inf";
    return psnrDb;
}

nlohmann::ordered_json optionalJson(const std::optional<double>& value) {
    if (value) return *value;
    return nullptr;
}

void printFrameLine(const FrameMetrics& metrics) {
    std::printf("%6d  %10s  %9.6f  %10.6f  %9.6f\n", metrics.frame,
                formatted("%.2f", metrics.psnrDb).c_str(), metrics.ssim, metrics.flipMean,
                static_cast<double>(metrics.flipMax));
}

void printText(const CompareCommandOptions& options, const Comparison& comparison,
               const ComparisonSummary& summary) {
    const FrameMetrics& only = comparison.frames.front();
    const std::string what =
        comparison.kind == MediaKind::Png
            ? "PNG images"
            : "videos, " + std::to_string(comparison.frames.size()) + " frames";
    std::printf("%s vs %s: %dx%d %s\n", options.pathA.c_str(), options.pathB.c_str(),
                comparison.width, comparison.height, what.c_str());
    if (comparison.kind == MediaKind::Png) {
        std::printf("  PSNR  %s dB\n", formatted("%.2f", only.psnrDb).c_str());
        std::printf("  SSIM  %.6f\n", only.ssim);
        std::printf("  FLIP  mean %.6f, max %.6f (%g pixels per degree)\n", only.flipMean,
                    static_cast<double>(only.flipMax), options.pixelsPerDegree);
    } else {
        std::printf("worst   PSNR %s dB (frame %d), SSIM %.6f (frame %d), FLIP %.6f (frame %d)\n",
                    formatted("%.2f", summary.worstPsnrDb).c_str(), summary.worstPsnrFrame,
                    summary.worstSsim, summary.worstSsimFrame, summary.worstFlipMean,
                    summary.worstFlipFrame);
        std::printf("mean    PSNR %s dB, SSIM %.6f, FLIP %.6f (%g pixels per degree)\n",
                    formatted("%.2f", summary.meanPsnrDb).c_str(), summary.meanSsim,
                    summary.meanFlip, options.pixelsPerDegree);
    }
}

nlohmann::ordered_json toJson(const CompareCommandOptions& options, const Comparison& comparison,
                              const ComparisonSummary& summary,
                              const std::vector<std::string>& failures) {
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    for (const FrameMetrics& metrics : comparison.frames) {
        frames.push_back({{"frame", metrics.frame},
                          {"psnr_db", psnrJson(metrics.psnrDb)},
                          {"ssim", metrics.ssim},
                          {"flip_mean", metrics.flipMean},
                          {"flip_max", metrics.flipMax}});
    }
    return {{"a", options.pathA},
            {"b", options.pathB},
            {"kind", comparison.kind == MediaKind::Png ? "png" : "video"},
            {"width", comparison.width},
            {"height", comparison.height},
            {"frame_count", comparison.frames.size()},
            {"pixels_per_degree", options.pixelsPerDegree},
            {"frames", frames},
            {"worst",
             {{"psnr_db", psnrJson(summary.worstPsnrDb)},
              {"psnr_frame", summary.worstPsnrFrame},
              {"ssim", summary.worstSsim},
              {"ssim_frame", summary.worstSsimFrame},
              {"flip_mean", summary.worstFlipMean},
              {"flip_frame", summary.worstFlipFrame}}},
            {"mean",
             {{"psnr_db", psnrJson(summary.meanPsnrDb)},
              {"ssim", summary.meanSsim},
              {"flip_mean", summary.meanFlip}}},
            {"thresholds",
             {{"max_flip", optionalJson(options.maxFlip)},
              {"min_psnr_db", optionalJson(options.minPsnrDb)},
              {"min_ssim", optionalJson(options.minSsim)}}},
            {"diff", options.diffPath.empty() ? nlohmann::ordered_json(nullptr)
                                              : nlohmann::ordered_json(options.diffPath)},
            {"pass", failures.empty()},
            {"failures", failures}};
}

// The heat map is written after the comparison, which takes minutes for long videos, so a
// destination that can't be a PNG file is refused first; one that is an input would be
// overwritten.
void checkDiffDestination(const CompareCommandOptions& options) {
    const std::filesystem::path diff = options.diffPath;
    std::error_code error;
    if (std::filesystem::is_directory(diff, error)) {
        throw OutputError(options.diffPath + ": is a directory; --diff needs a PNG file name");
    }
    // equivalent() sees through links and "./" and is false while --diff does not exist yet,
    // when writing it overwrites nothing.
    for (const std::string& input : {options.pathA, options.pathB}) {
        if (std::filesystem::equivalent(diff, input, error)) {
            throw OutputError("--diff " + options.diffPath + " is the input " + input +
                              ", which the heat map would overwrite");
        }
    }
}

}  // namespace

CLI::App* addCompareCommand(CLI::App& app, CompareCommandOptions& options) {
    CLI::App* command = app.add_subcommand(
        "compare",
        "Compare two PNG images, or two videos frame by frame, for regression tests: PSNR (RGB), "
        "SSIM (luma) and LDR-FLIP (Andersson et al. 2020), a perceptual difference from 0 "
        "(identical) to 1.");
    command->add_option("A", options.pathA, "Reference PNG or video (FLIP's reference)")
        ->required()
        ->check(nonEmptyPath());
    command->add_option("B", options.pathB, "Test PNG or video, same size (and frame count)")
        ->required()
        ->check(nonEmptyPath());
    command
        ->add_option("--diff", options.diffPath,
                     "Write the per-pixel FLIP error as a magma-like heat map PNG (black = "
                     "no difference, pale yellow = 1); for videos, of the frame with the "
                     "highest mean FLIP")
        ->type_name("OUT.png")
        ->check(nonEmptyPath());
    command
        ->add_option("--max-flip", options.maxFlip,
                     "Fail if the mean FLIP of the image (of any frame) exceeds X (0 to 1)")
        ->type_name("X")
        ->check(finiteNumberCheck("a number from 0 to 1",
                                  [](double x) { return x >= 0.0 && x <= 1.0; }));
    command
        ->add_option("--min-psnr", options.minPsnrDb,
                     "Fail if the PSNR of the image (of any frame) is below DB decibels (0 or "
                     "more; 8-bit PSNR is never below 0)")
        ->type_name("DB")
        ->check(finiteNumberCheck("a finite number of decibels, 0 or more",
                                  [](double db) { return db >= 0.0; }));
    command
        ->add_option("--min-ssim", options.minSsim,
                     "Fail if the mean SSIM of the image (of any frame) is below S (-1 to 1)")
        ->type_name("S")
        ->check(finiteNumberCheck("a number from -1 to 1",
                                  [](double s) { return s >= -1.0 && s <= 1.0; }));
    const std::string ppdRange = "above 0, at most " + std::to_string(kMaxPixelsPerDegree);
    command
        ->add_option("--ppd", options.pixelsPerDegree,
                     "FLIP observer's pixels per degree of visual angle, " + ppdRange +
                         " (67: a 0.7 m wide 4K display seen from 0.7 m)")
        ->capture_default_str()
        ->check(finiteNumberCheck("a number " + ppdRange, [](double ppd) {
            return ppd > 0.0 && ppd <= kMaxPixelsPerDegree;
        }));
    const std::string threadRange =
        "from 0 (all hardware threads) to " + std::to_string(kMaxThreads);
    command->add_option("--threads", options.threads, "Worker threads, " + threadRange)
        ->capture_default_str()
        ->check(integerIn(0, kMaxThreads));
    command->add_flag("--json", options.json, "Print the results as one JSON object");
    command->footer(
        "Inputs are told apart by content: PNG signature, otherwise a video that libav reads. "
        "Alpha is ignored. PSNR is over R, G and B at 8 bits (identical: inf; the video mean is "
        "from the mean squared error of all frames); SSIM is Wang et al. 2004 on BT.601 luma "
        "with an 11x11 Gaussian window (sigma 1.5 px); FLIP is the mean of its per-pixel error "
        "map. Without thresholds the metrics are only reported.\n"
        "Exit status: 0 = within the thresholds; 2 = images differ beyond the thresholds; "
        "1 = user error (missing or unreadable input, PNG against video, different sizes or "
        "frame counts).\n");
    return command;
}

int runCompareCommand(const CompareCommandOptions& options) {
    if (!options.diffPath.empty()) checkDiffDestination(options);
    ThreadPool pool(options.threads > 0 ? options.threads : hardwareThreadCount());
    CompareSettings settings;
    settings.pixelsPerDegree = options.pixelsPerDegree;
    settings.keepWorstErrorMap = !options.diffPath.empty();
    settings.pool = &pool;
    // Video frames print as they are measured, so a long comparison shows progress.
    const bool videoTable = !options.json && detectMediaKind(options.pathA) == MediaKind::Video;
    if (videoTable) {
        settings.onFrame = [](const FrameMetrics& metrics) {
            if (metrics.frame == 0) {
                std::printf("%6s  %10s  %9s  %10s  %9s\n", "frame", "PSNR dB", "SSIM", "FLIP mean",
                            "FLIP max");
            }
            printFrameLine(metrics);
            std::fflush(stdout);
        };
    }
    const Comparison comparison = compareFiles(options.pathA, options.pathB, settings);
    const ComparisonSummary summary = summarize(comparison.frames);
    const CompareThresholds thresholds{options.maxFlip, options.minPsnrDb, options.minSsim};
    const std::vector<std::string> failures =
        thresholdFailures(summary, thresholds, comparison.kind == MediaKind::Video);

    if (!options.diffPath.empty()) {
        const FlipResult& flip = comparison.worstFlip;
        writePng(options.diffPath, errorHeatMap(flip.errorMap, flip.width, flip.height));
    }
    if (options.json) {
        std::cout << toJson(options, comparison, summary, failures).dump(2) << "\n";
    } else {
        printText(options, comparison, summary);
        if (!options.diffPath.empty()) {
            const std::string frame =
                comparison.kind == MediaKind::Video
                    ? " (frame " + std::to_string(comparison.worstFlipFrame) + ")"
                    : "";
            std::printf("  diff  %s%s\n", options.diffPath.c_str(), frame.c_str());
        }
        for (const std::string& failure : failures) std::printf("FAIL: %s\n", failure.c_str());
        const bool anyThreshold = options.maxFlip || options.minPsnrDb || options.minSsim;
        if (anyThreshold && failures.empty()) std::printf("PASS: within the thresholds\n");
    }
    std::fflush(stdout);
    return failures.empty() ? 0 : kCompareExitDifferent;
}

}  // namespace fluid
