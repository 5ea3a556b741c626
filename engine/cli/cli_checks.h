#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace fluid {

// Flag checks whose messages say what was expected: CLI11's Range prints DBL_MAX in full for an
// open range and calls a word "not in range".

// An integer in [min, max]: "must be an integer in [1, 1024], got abc".
CLI::Validator integerIn(long long min, long long max);

// A path that is not empty: `--out ""` would otherwise mean the scene's default.
CLI::Validator nonEmptyPath();

// One line for a command-line error, naming the subcommand's --help: unknown subcommands and
// options by name, a flag without its value as such.
std::string describeParseError(const CLI::App& app, const CLI::ParseError& error);

}  // namespace fluid
