#include "engine/cli/cli_checks.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace fluid {

CLI::Validator integerIn(long long min, long long max) {
    const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
    return CLI::Validator(
        [min, max, range](std::string& text) -> std::string {
            errno = 0;
            char* end = nullptr;
            const long long value = std::strtoll(text.c_str(), &end, 10);
            const bool whole = !text.empty() && end == text.c_str() + text.size() && errno == 0;
            if (whole && value >= min && value <= max) return "";
            return "must be an integer in " + range + ", got \"" + text + "\"";
        },
        "INT in " + range);
}

CLI::Validator finiteNumberCheck(const std::string& rule,
                                 const std::function<bool(double)>& accepts) {
    return CLI::Validator(
        [rule, accepts](std::string& text) -> std::string {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            if (text.empty() || end != text.c_str() + text.size())
                return "'" + text + "' is not a number";
            if (!std::isfinite(value) || !accepts(value))
                return "must be " + rule + ", got " + text;
            return "";
        },
        "");
}

CLI::Validator nonEmptyPath() {
    return CLI::Validator(
        [](std::string& text) -> std::string { return text.empty() ? "must not be empty" : ""; },
        "PATH");
}

std::string describeParseError(const CLI::App& app, const CLI::ParseError& error) {
    // The deepest subcommand the parser reached, and the command line that names it.
    const CLI::App* deepest = &app;
    std::string command = app.get_name();
    for (;;) {
        const std::vector<CLI::App*> parsed = deepest->get_subcommands();  // the parsed ones
        if (parsed.empty()) break;
        deepest = parsed.front();
        command += " " + deepest->get_name();
    }
    std::string message = error.what();
    if (dynamic_cast<const CLI::RequiredError*>(&error) != nullptr &&
        deepest->get_require_subcommand_min() > 0) {
        std::string names;
        const std::vector<const CLI::App*> subcommands =
            deepest->get_subcommands([](const CLI::App*) { return true; });
        for (const CLI::App* sub : subcommands)
            names += (names.empty() ? "" : ", ") + sub->get_name();
        const std::vector<std::string> rest = deepest->remaining();
        if (rest.empty())
            message = "a subcommand is required (" + names + ")";
        else if (rest.front().rfind('-', 0) == 0)
            message = "unknown option \"" + rest.front() + "\"";
        else
            message = "unknown subcommand \"" + rest.front() + "\" (" + names + ")";
    } else if (dynamic_cast<const CLI::ArgumentMismatch*>(&error) != nullptr) {
        // CLI11 says "1 required INT missing" for a flag without its value, and "At Most 1
        // required but received 2" for one given twice.
        const std::size_t colon = message.find(':');
        const bool missing = message.find("missing") != std::string::npos;
        if (colon != std::string::npos)
            message =
                message.substr(0, colon) + (missing ? ": needs a value" : ": given more than once");
    }
    // "fluidsim: error: " already names the program; a subcommand is named after it.
    const std::string where =
        deepest == &app ? "" : command.substr(app.get_name().size() + 1) + ": ";
    return where + message + " (see '" + command + " --help')";
}

}  // namespace fluid
