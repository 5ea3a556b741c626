#include "engine/io/progress.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

namespace fluid {
namespace {

// Tests run with FLUIDSIM_QUIET=1 (tests/CMakeLists.txt); each test here sets it as it needs.
class ProgressTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const char* quiet = std::getenv("FLUIDSIM_QUIET");
        if (quiet != nullptr) {
            m_savedQuiet = quiet;
        }
        unsetenv("FLUIDSIM_QUIET");
    }
    void TearDown() override {
        if (m_savedQuiet) {
            setenv("FLUIDSIM_QUIET", m_savedQuiet->c_str(), 1);
        } else {
            unsetenv("FLUIDSIM_QUIET");
        }
    }

    ProgressOptions options(bool terminal) {
        ProgressOptions result;
        result.stream = &m_out;
        result.terminal = terminal;
        result.clock = [this] { return m_time; };
        return result;
    }

    std::ostringstream m_out;
    double m_time = 100.0;  // s; any origin
    std::optional<std::string> m_savedQuiet;
};

TEST_F(ProgressTest, PlainLinesEveryFivePercentAndFinalLine) {
    {
        Progress progress(40, "frame", options(false));
        for (int done = 1; done <= 40; ++done) {
            m_time += 0.5;  // 2 frames/s
            progress.update(done);
        }
        progress.finish();
    }
    std::istringstream lines(m_out.str());
    std::string line;
    std::vector<std::string> all;
    while (std::getline(lines, line)) {
        all.push_back(line);
    }
    // The first frame, then every 5 % (2 frames) up to 95 %, then the final line.
    ASSERT_EQ(all.size(), 1u + 19u + 1u) << m_out.str();
    EXPECT_EQ(all[0], "frame 1/40 (2%) 2.0 frames/s, 20 s left");
    EXPECT_EQ(all[1], "frame 2/40 (5%) 2.0 frames/s, 19 s left");
    EXPECT_EQ(all[2], "frame 4/40 (10%) 2.0 frames/s, 18 s left");
    EXPECT_EQ(all[19], "frame 38/40 (95%) 2.0 frames/s, 1.0 s left");
    EXPECT_EQ(all[20], "frame 40/40 done in 20 s (2.0 frames/s)");
}

TEST_F(ProgressTest, PlainHeartbeatEveryFiveSecondsWhenSlow) {
    Progress progress(1000, "step", options(false));
    m_time += 1.0;
    progress.update(1);
    m_time += 2.0;
    progress.update(2);
    m_time += 4.0;
    progress.update(3);
    EXPECT_EQ(m_out.str(),
              "step 1/1000 (0%) 1.0 steps/s, 16 min 39 s left\n"
              "step 3/1000 (0%) 0.4 steps/s, 38 min 46 s left\n");
}

// A render's first frame comes before any simulation step, within milliseconds: a rate from
// that alone read "119961.6 frames/s".
TEST_F(ProgressTest, NoRateFromTheFirstFewMilliseconds) {
    Progress progress(90, "frame", options(false));
    m_time += 0.002;
    progress.update(1);
    EXPECT_EQ(m_out.str(), "frame 1/90 (1%)\n");
}

TEST_F(ProgressTest, StoppedEarlySaysSo) {
    Progress progress(10, "frame", options(false));
    m_time += 5.0;
    progress.update(5);
    progress.finish();
    progress.finish();
    EXPECT_EQ(m_out.str(),
              "frame 5/10 (50%) 1.0 frames/s, 5.0 s left\n"
              "frame 5/10 stopped after 5.0 s (1.0 frames/s)\n");
}

TEST_F(ProgressTest, TerminalRedrawsOneLine) {
    Progress progress(10, "frame", options(true));
    m_time += 5.0;
    progress.update(5);
    m_time += 0.01;
    progress.update(6);  // within the redraw interval: not drawn
    m_time += 4.99;
    progress.update(10);
    progress.finish();
    EXPECT_EQ(m_out.str(),
              "\r[##########..........] frame 5/10  1.0 frames/s  ETA 0:05"
              "\r[####################] frame 10/10  1.0 frames/s  ETA 0:00"
              "\r[####################] frame 10/10 done in 10 s (1.0 frames/s)\n");
}

TEST_F(ProgressTest, QuietFlagSilences) {
    ProgressOptions quiet = options(false);
    quiet.quiet = true;
    Progress progress(10, "frame", quiet);
    m_time += 1.0;
    progress.update(5);
    progress.finish();
    EXPECT_EQ(m_out.str(), "");
}

TEST_F(ProgressTest, QuietEnvironmentSilences) {
    setenv("FLUIDSIM_QUIET", "1", 1);
    EXPECT_TRUE(quietFromEnvironment());
    {
        Progress progress(10, "frame", options(true));
        m_time += 1.0;
        progress.update(10);
    }
    EXPECT_EQ(m_out.str(), "");
    setenv("FLUIDSIM_QUIET", "0", 1);
    EXPECT_FALSE(quietFromEnvironment());
}

TEST_F(ProgressTest, QuietConstructorSilencesStderr) {
    ::testing::internal::CaptureStderr();
    {
        Progress progress(10, "frame", true);
        progress.update(5);
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(ProgressFormat, ClockAndDuration) {
    EXPECT_EQ(formatClock(19.4), "0:19");
    EXPECT_EQ(formatClock(725.0), "12:05");
    EXPECT_EQ(formatClock(3723.0), "1:02:03");
    EXPECT_EQ(formatDuration(4.14), "4.1 s");
    EXPECT_EQ(formatDuration(19.4), "19 s");
    EXPECT_EQ(formatDuration(185.0), "3 min 5 s");
    EXPECT_EQ(formatDuration(3720.0), "1 h 2 min");
}

}  // namespace
}  // namespace fluid
