#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace fluid {

// Flag checks whose messages say what was expected: CLI11's Range prints DBL_MAX in full for an
// open range and calls a word "not in range".

// An integer in [min, max]: "must be an integer in [1, 1024], got abc".
CLI::Validator integerIn(long long min, long long max);

// A finite number that `accepts`: "must be <rule>, got 2" or "'abc' is not a number". CLI11's
// Range lets NaN through (every comparison with it is false), so a NaN threshold always passed.
CLI::Validator finiteNumberCheck(const std::string& rule,
                                 const std::function<bool(double)>& accepts);

// A path that is not empty: `--out ""` would otherwise mean the scene's default.
CLI::Validator nonEmptyPath();

// One line for a command-line error, naming the subcommand's --help: unknown subcommands and
// options by name, a flag without its value as such.
std::string describeParseError(const CLI::App& app, const CLI::ParseError& error);

}  // namespace fluid
