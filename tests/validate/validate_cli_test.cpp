#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "tests/support/run_command.h"

namespace fluid {
namespace {

std::string fluidsim(const std::string& args) {
    return std::string("FLUIDSIM_QUIET=1 ") + FLUIDSIM_BINARY + " " + args;
}

TEST(ValidateCli, UnknownCaseIsAUserErrorNamingTheValidOnes) {
    const test::CommandResult r = test::runCommand(fluidsim("validate no_such_case"));
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("dam_break"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("taylor_green"), std::string::npos) << r.output;
    EXPECT_EQ(test::runCommand(fluidsim("validate --resolution huge")).exitCode, 1);
    EXPECT_EQ(test::runCommand(fluidsim("validate --solver sph")).exitCode, 1);
}

// An --out that cannot be a folder is a one-line error before any case runs (the fine cases run
// for minutes before their first plot).
TEST(ValidateCli, UnwritableOutputFolderFailsBeforeRunning) {
    test::TempDirectory dir("validate_out");
    const std::filesystem::path file = dir.path() / "a_file";
    std::ofstream(file) << "not a folder";
    for (const std::string& command :
         {"validate dam_break --resolution ci --out " + file.string(),
          "bench accuracy --quick --case dam_break --out " + file.string()}) {
        SCOPED_TRACE(command);
        const test::CommandResult r = test::runCommand(fluidsim(command));
        EXPECT_EQ(r.exitCode, 1) << r.output;
        EXPECT_EQ(r.output.rfind("fluidsim: error: output folder: ", 0), 0u) << r.output;
        EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    }
}

// So is a plot or CSV name that is taken by a folder: it failed after the case had run.
TEST(ValidateCli, PlotNameTakenByAFolderFailsBeforeRunning) {
    test::TempDirectory dir("validate_plot");
    std::filesystem::create_directory(dir.path() / "dam_break.png");
    std::filesystem::create_directory(dir.path() / "accuracy.csv");
    const std::string out = dir.path().string();
    for (const auto& [command, taken] :
         {std::pair{"validate dam_break --resolution ci --out " + out, "dam_break.png"},
          std::pair{"bench accuracy --quick --case dam_break --out " + out, "accuracy.csv"}}) {
        SCOPED_TRACE(command);
        const test::CommandResult r = test::runCommand(fluidsim(command));
        EXPECT_EQ(r.exitCode, 1) << r.output;
        EXPECT_EQ(r.output, "fluidsim: error: " + (dir.path() / taken).string() +
                                ": is a directory; give a file name\n");
    }
}

// The dam break at ci resolution (800 particles, ~3 s): JSON shape, and the exit code agrees
// with the verdict (0 pass, 2 fail).
TEST(ValidateCli, JsonReportAndExitCode) {
    test::TempDirectory dir("validate_cli");
    const test::CommandResult r = test::runCommand(fluidsim(
        "validate dam_break --resolution ci --json --threads 1 --out " + dir.path().string()));
    const auto start = r.output.find('{');
    ASSERT_NE(start, std::string::npos) << r.output;
    const nlohmann::json root = nlohmann::json::parse(r.output.substr(start));
    EXPECT_EQ(root["resolution"], "ci");
    EXPECT_EQ(root["solver"], "wcsph");
    ASSERT_EQ(root["cases"].size(), 1u);
    const nlohmann::json& dam = root["cases"][0];
    EXPECT_EQ(dam["name"], "dam_break");
    EXPECT_TRUE(dam["available"].get<bool>());
    EXPECT_EQ(dam["particles"], 800);
    ASSERT_GE(dam["metrics"].size(), 2u);
    for (const auto& m : dam["metrics"]) {
        EXPECT_TRUE(m["name"].is_string());
        EXPECT_TRUE(m["value"].is_number());
        EXPECT_TRUE(m["pass"].is_boolean());
    }
    EXPECT_EQ(dam["metrics"][0]["name"], "rms_rel_error_T_le_3");
    // The plot's data: the simulated front and the 15 points of Martin and Moyce.
    const nlohmann::json& series = dam["plot_data"]["series"];
    EXPECT_EQ(dam["plot_data"]["x_label"], "T = t sqrt(2g/a)");
    const auto reference = std::find_if(series.begin(), series.end(), [](const auto& s) {
        return s["label"] == "Martin and Moyce 1952";
    });
    ASSERT_NE(reference, series.end());
    EXPECT_EQ((*reference)["x"].size(), 15u);
    EXPECT_DOUBLE_EQ((*reference)["y"][0].get<double>(), 1.217);
    const auto simulated = std::find_if(series.begin(), series.end(),
                                        [](const auto& s) { return s["label"] == "simulation"; });
    ASSERT_NE(simulated, series.end());
    EXPECT_GT((*simulated)["x"].size(), 15u);
    EXPECT_EQ((*simulated)["x"].size(), (*simulated)["y"].size());
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "dam_break.png"));
    EXPECT_EQ(r.exitCode, root["pass"].get<bool>() ? 0 : 2) << r.output;
    EXPECT_EQ(root["failed"].get<int>() == 0, root["pass"].get<bool>());
}

// Under --backend cuda every case runs with both solvers, DFSPH's closed-domain vortex included
// (ci: 5 760 particles); without a CUDA device the flag is a one-line user error. Which of the two
// applies depends on the machine, and each is checked.
TEST(ValidateCli, CudaBackendRunsTheCasesOrSaysWhyNot) {
    test::TempDirectory dir("validate_cuda");
    const test::CommandResult r = test::runCommand(fluidsim(
        "validate taylor_green --solver dfsph --backend cuda --resolution ci --json --out " +
        dir.path().string()));
    if (r.exitCode == 1) {
        EXPECT_EQ(r.output.rfind("fluidsim: error: --backend cuda: ", 0), 0u) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
        return;
    }
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json root = nlohmann::json::parse(r.output.substr(r.output.find('{')));
    EXPECT_EQ(root["backend"], "cuda");
    ASSERT_EQ(root["cases"].size(), 1u);
    EXPECT_TRUE(root["cases"][0]["available"].get<bool>());
    EXPECT_TRUE(root["cases"][0]["pass"].get<bool>()) << r.output;
}

// Rows of a sweep's CSV after checking its header.
int csvRows(const std::filesystem::path& path, const std::string& expectedHeader) {
    std::ifstream csv(path);
    std::string header, line;
    std::getline(csv, header);
    EXPECT_EQ(header, expectedHeader) << path;
    int rows = 0;
    while (std::getline(csv, line)) ++rows;
    return rows;
}

TEST(BenchCli, QuickAccuracySweepWritesCsvAndPlotPerCase) {
    test::TempDirectory dir("bench_accuracy");
    const test::CommandResult r = test::runCommand(
        fluidsim("bench accuracy --quick --threads 1 --out " + dir.path().string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::string columns = "solver,backend,cells_per_width,particles,cfl,wall_seconds,steps,";
    // wcsph and dfsph at two resolutions on the CPU, per case
    EXPECT_GE(csvRows(dir.path() / "accuracy.csv", columns + "rms_rel_error_T_le_3,status"), 4);
    EXPECT_GE(
        csvRows(dir.path() / "accuracy_hydrostatic.csv", columns + "max_density_deviation,status"),
        4);
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "accuracy.png"));
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "accuracy_hydrostatic.png"));
    EXPECT_GE(csvRows(dir.path() / "accuracy_poiseuille.csv", columns + "profile_l2_error,status"),
              4);
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "accuracy_poiseuille.png"));
    EXPECT_GE(
        csvRows(dir.path() / "accuracy_taylor_green.csv", columns + "decay_rate_error,status"), 4);
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "accuracy_taylor_green.png"));
    EXPECT_NE(r.output.find("within 5 %"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("within 1 %"), std::string::npos) << r.output;
}

TEST(BenchCli, UnknownCaseIsAUserError) {
    const test::CommandResult r =
        test::runCommand(fluidsim("bench accuracy --quick --case dam_brake --out /tmp"));
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("dam_brake"), std::string::npos) << r.output;
    EXPECT_EQ(
        test::runCommand(fluidsim("bench accuracy --quick --backend gpu --out /tmp")).exitCode, 1);
}

}  // namespace
}  // namespace fluid
