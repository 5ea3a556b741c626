#include "engine/io/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <utility>

namespace fluid {
namespace {

constexpr int kBarWidth = 20;               // characters
constexpr double kRedrawInterval = 0.1;     // s, terminal
constexpr double kHeartbeatInterval = 5.0;  // s, plain lines
// A rate from less time than this is noise: the first frame of a render (no simulation step
// before it) gave "119961.6 frames/s".
constexpr double kMinRateSeconds = 0.5;
constexpr int kPercentStep = 5;             // plain lines

std::string format(const char* pattern, double value) {
    char text[64];
    std::snprintf(text, sizeof text, pattern, value);
    return text;
}

std::string two(long value) {
    char text[24];
    std::snprintf(text, sizeof text, "%02ld", value);
    return text;
}

ProgressOptions optionsWithQuiet(bool quiet) {
    ProgressOptions options;
    options.quiet = quiet;
    return options;
}

}  // namespace

std::string formatClock(double seconds) {
    const long total = std::lround(std::max(0.0, seconds));
    const long hours = total / 3600;
    const long minutes = (total / 60) % 60;
    const long secs = total % 60;
    if (hours > 0) {
        return std::to_string(hours) + ":" + two(minutes) + ":" + two(secs);
    }
    return std::to_string(minutes) + ":" + two(secs);
}

std::string formatDuration(double seconds) {
    seconds = std::max(0.0, seconds);
    if (seconds < 10.0) {
        return format("%.1f s", seconds);
    }
    const long total = std::lround(seconds);
    if (total < 60) {
        return std::to_string(total) + " s";
    }
    if (total < 3600) {
        return std::to_string(total / 60) + " min " + std::to_string(total % 60) + " s";
    }
    return std::to_string(total / 3600) + " h " + std::to_string((total / 60) % 60) + " min";
}

bool quietFromEnvironment() {
    const char* value = std::getenv("FLUIDSIM_QUIET");
    return value != nullptr && *value != '\0' && std::string(value) != "0";
}

Progress::Progress(int total, std::string label, ProgressOptions options)
    : m_total(std::max(0, total)),
      m_label(std::move(label)),
      m_out(options.quiet || quietFromEnvironment()
                ? nullptr
                : (options.stream != nullptr ? options.stream : &std::cerr)),
      m_terminal(options.terminal.value_or(options.stream == nullptr && isatty(STDERR_FILENO))),
      m_clock(std::move(options.clock)),
      m_start(now()) {}

Progress::Progress(int total, std::string label, bool quiet)
    : Progress(total, std::move(label), optionsWithQuiet(quiet)) {}

Progress::~Progress() {
    finish();
}

double Progress::now() const {
    if (m_clock) {
        return m_clock();
    }
    using Seconds = std::chrono::duration<double>;
    return Seconds(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Progress::update(int done) {
    if (m_finished) {
        return;
    }
    m_done = std::clamp(done, 0, m_total);
    if (m_out == nullptr) {
        return;
    }
    const double elapsed = now() - m_start;
    if (m_terminal) {
        if (m_lastDraw < 0.0 || elapsed - m_lastDraw >= kRedrawInterval || m_done == m_total) {
            drawBar(elapsed, false);
            m_lastDraw = elapsed;
        }
        return;
    }
    const int percent = m_total > 0 ? m_done * 100 / m_total : 100;
    const bool nextStep = percent / kPercentStep > m_lastReportedPercent / kPercentStep;
    const bool heartbeat = m_lastDraw >= 0.0 && elapsed - m_lastDraw >= kHeartbeatInterval;
    // Nothing at 0 (no rate yet) or at the end (finish() reports that).
    if (m_done > 0 && m_done < m_total && (nextStep || heartbeat || m_lastReportedPercent < 0)) {
        printLine(elapsed);
        m_lastDraw = elapsed;
        m_lastReportedPercent = percent;
    }
}

void Progress::drawBar(double elapsed, bool final) {
    const int filled = m_total > 0 ? m_done * kBarWidth / m_total : kBarWidth;
    std::string line(1, '[');
    line.append(static_cast<std::size_t>(filled), '#');
    line.append(static_cast<std::size_t>(kBarWidth - filled), '.');
    line += "] ";
    const double rate = elapsed >= kMinRateSeconds ? m_done / elapsed : 0.0;
    if (final) {
        line += finalText(elapsed);
    } else {
        line += m_label + " " + std::to_string(m_done) + "/" + std::to_string(m_total);
        if (rate > 0.0) {
            line += format("  %.1f ", rate) + m_label + "s/s  ETA " +
                    formatClock((m_total - m_done) / rate);
        }
    }
    // Spaces overwrite what is left of a longer previous line.
    const std::size_t length = line.size();
    line.append(m_lastBarLength > length ? m_lastBarLength - length : 0, ' ');
    m_lastBarLength = length;
    *m_out << '\r' << line << (final ? "\n" : "") << std::flush;
}

void Progress::printLine(double elapsed) {
    const int percent = m_total > 0 ? m_done * 100 / m_total : 100;
    std::string line = m_label + " " + std::to_string(m_done) + "/" + std::to_string(m_total) +
                       " (" + std::to_string(percent) + "%)";
    if (elapsed >= kMinRateSeconds && m_done > 0) {
        const double rate = m_done / elapsed;
        line += format(" %.1f ", rate) + m_label + "s/s, " +
                formatDuration((m_total - m_done) / rate) + " left";
    }
    *m_out << line << '\n' << std::flush;
}

void Progress::finish() {
    if (m_finished) {
        return;
    }
    m_finished = true;
    if (m_out == nullptr) {
        return;
    }
    const double elapsed = now() - m_start;
    if (m_terminal) {
        drawBar(elapsed, true);
        return;
    }
    *m_out << finalText(elapsed) << '\n' << std::flush;
}

std::string Progress::finalText(double elapsed) const {
    std::string text = m_label + " " + std::to_string(m_done) + "/" + std::to_string(m_total) +
                       (m_done == m_total ? " done in " : " stopped after ") +
                       formatDuration(elapsed);
    if (elapsed > 0.0 && m_done > 0) {
        text += format(" (%.1f ", m_done / elapsed) + m_label + "s/s)";
    }
    return text;
}

}  // namespace fluid
