#include "support/cli.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>

namespace domo::examples {

namespace {

std::string sizeName(const EyeSize& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// `text` as a number, or nothing when it is not one (or not all of it is).
std::optional<double> parseNumber(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// A validator accepting the numbers (with `whole`, the whole numbers) for which `ok` holds; otherwise
/// "<value> is not a (whole) number" or "<value>: must be <what>". `brief` is what --help shows.
CLI::Validator numberCheck(const std::string& brief, const std::string& what, bool whole,
                           const std::function<bool(double)>& ok) {
  return CLI::Validator(
      [what, whole, ok](std::string& text) -> std::string {
        const std::optional<double> v = parseNumber(text);
        if (!v || (whole && *v != std::floor(*v))) {
          return text + (whole ? " is not a whole number" : " is not a number");
        }
        if (!ok(*v)) return text + ": must be " + what;
        return "";
      },
      brief);
}

/// A seed: digits only (a minus sign would wrap around to a huge number).
CLI::Validator seedCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        return digits ? "" : text + ": must be a whole number of at least 0";
      },
      ">= 0");
}

}  // namespace

std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  app.failure_message([](const CLI::App* a, const CLI::Error& e) {
    const std::string& name = a->get_name();
    return name + ": " + e.what() + "\nRun '" + name + " --help' for the options.\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == static_cast<int>(CLI::ExitCodes::Success) ? 0 : 2;
  }
  return std::nullopt;
}

int reportErrors(const std::string& name, const std::function<int()>& body, int error_code) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return error_code;
  }
}

CLI::Validator positive() {
  return numberCheck("> 0", "a number greater than 0", false, [](double v) { return v > 0.0; });
}

CLI::Validator nonNegative() {
  return numberCheck(">= 0", "a number of at least 0", false, [](double v) { return v >= 0.0; });
}

CLI::Validator within(double lo, double hi) {
  return numberCheck("in [" + number(lo) + ", " + number(hi) + "]", "a number from " + number(lo) + " to " + number(hi),
                     false, [lo, hi](double v) { return v >= lo && v <= hi; });
}

CLI::Validator wholeWithin(long long lo, long long hi) {
  const double l = static_cast<double>(lo), h = static_cast<double>(hi);
  return numberCheck("in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                     "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi), true,
                     [l, h](double v) { return v >= l && v <= h; });
}

CLI::Validator positiveUpTo(double hi) {
  return numberCheck("in (0, " + number(hi) + "]", "a number greater than 0 and at most " + number(hi), false,
                     [hi](double v) { return v > 0.0 && v <= hi; });
}

CLI::Option* addEyeSize(CLI::App& app, EyeSize& size) {
  return app
      .add_option_function<std::string>(
          "--size",
          [&size](const std::string& s) {
            size = s == "160x120" ? EyeSize{160, 120} : EyeSize{320, 240};
          },
          "size of the eye images")
      ->check(CLI::IsMember({"320x240", "160x120"}))
      ->type_name("WxH")
      ->default_str(sizeName(size));
}

CLI::Option* addSeed(CLI::App& app, std::uint64_t& seed, const std::string& description) {
  return app.add_option("--seed", seed, description)->check(seedCheck())->capture_default_str();
}

CLI::Option* addOptionalSeed(CLI::App& app, std::optional<std::uint64_t>& seed, const std::string& description) {
  return app
      .add_option_function<std::uint64_t>(
          "--seed", [&seed](std::uint64_t s) { seed = s; }, description)
      ->check(seedCheck());
}

}  // namespace domo::examples
