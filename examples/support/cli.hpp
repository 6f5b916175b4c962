#pragma once
// The command lines of the example programs, on CLI11: one way to parse, to answer --help and to
// report a bad option, and the options several programs share.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace domo::examples {

/// Parses the command line into the options of `app` (built as `CLI::App app{description, "domo_<example>"}`).
/// Returns nothing when the program should go on; otherwise its exit code: 0 after --help (the help on
/// stdout), 2 after a bad option or value (on stderr: "<program>: <problem>" and a pointer to --help).
std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv);

/// Runs `body`, the work of the program `name` after its command line is parsed; an exception
/// escaping it is reported as "<name>: <what>" and gives `error_code`.
int reportErrors(const std::string& name, const std::function<int()>& body, int error_code = 1);

// Checks of an option's value; a value that fails one is reported as "<option>: <value>: must be ..."
// or "<option>: <value> is not a number".

/// Checks that an option's value is a number greater than 0.
CLI::Validator positive();
/// Checks that an option's value is a number of at least 0.
CLI::Validator nonNegative();
/// Checks that an option's value is a number from `lo` to `hi`, both included.
CLI::Validator within(double lo, double hi);
/// Checks that an option's value is a whole number from `lo` to `hi`, both included (unlike
/// CLI::Range, it says so when the value is not a number at all).
CLI::Validator wholeWithin(long long lo, long long hi);
/// Checks that an option's value is a number greater than 0 and at most `hi`.
CLI::Validator positiveUpTo(double hi);

/// The size of the simulated eye images.
struct EyeSize {
  int width = 320;   // px
  int height = 240;  // px
};

/// Adds --size WxH to `app`, one of 320x240 and 160x120; the default is what `size` holds.
CLI::Option* addEyeSize(CLI::App& app, EyeSize& size);

/// Adds --seed N to `app`, a whole number from 0 to 2^64 - 1; the default is what `seed` holds.
CLI::Option* addSeed(CLI::App& app, std::uint64_t& seed, const std::string& description);
/// Adds --seed N to `app` as addSeed() does; `seed` is set only when it is given.
CLI::Option* addOptionalSeed(CLI::App& app, std::optional<std::uint64_t>& seed, const std::string& description);

}  // namespace domo::examples
