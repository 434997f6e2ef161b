#pragma once
// The command-line conventions of the three programs (hrp4-controller, balance-region,
// hrp4-joint-emulator), on CLI11 (Debian's libcli11-dev). Program code only: CLI11 throws, so
// this header is never included by the real-time libraries (built -fno-exceptions); it is
// linked through the program_cli CMake target (cli/program_cli.cmake).
//
// The style: --opt=value and --opt value; a flag given twice keeps the last value; switches
// take no value (--plots=yes is an error); --help (also -h) prints the help on stdout, exit 0;
// --version prints "PROGRAM VERSION" (the CMake project version), exit 0; every number is the
// whole argument, finite and in its range (CLI11 alone would take "nan", "inf", "0x10"); an
// error is one line "PROGRAM: MESSAGE" on stderr naming the flag and the value, exit 2.
//
// Adding a flag: one line in the program's option table, e.g.
//   program_cli::add_number(app, "--duration-s", o.duration_s, "stop after S s", positive());
//   program_cli::add_choice(app, "--backend", o.backend, {{"sim", kSim}, {"can", kCan}}, "...");
//   program_cli::add_text(app, "--summary", o.summary_path, "write the summary to FILE");
//   program_cli::add_switch(app, "--plots", o.plots, "plot the log after the run");
// An old spelling kept as a deprecated alias: "--can-ifaces,--ifaces" (the first is shown).
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#ifndef HRP4_BALANCE_VERSION
#error "HRP4_BALANCE_VERSION is set by the program_cli CMake target (cli/program_cli.cmake)"
#endif

namespace program_cli {

inline constexpr const char* kProjectVersion = HRP4_BALANCE_VERSION;

// What went wrong, for callers that report a status rather than a text.
enum class ErrorKind : uint8_t {
  kUnknownOption,    // not a flag of the program, or a stray positional argument
  kMissingValue,     // a flag that needs a value was the last argument, or got "" / "--flag="
  kBadValue,         // a value that does not parse or is out of range
  kUnexpectedValue,  // "--plots=yes": a switch takes no value
};

// Thrown from the value callbacks below; CLI11 passes a ParseError through App::parse.
class ValueError : public CLI::ParseError {
 public:
  ValueError(ErrorKind kind, std::string message)
      : CLI::ParseError("ValueError", std::move(message), CLI::ExitCodes::ValidationError),
        kind_(kind) {}
  [[nodiscard]] ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

// A closed or open interval for a number; the text says what is expected ("a number > 0").
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
};
inline Bounds positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Bounds non_negative() {
  return {0.0, std::numeric_limits<double>::infinity(), false, false};
}
inline Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Bounds any_finite() { return {}; }

inline std::string describe(const Bounds& b, bool integer) {
  std::string s = integer ? "an integer" : "a number";
  const auto num = [integer](double v) {
    if (integer) return std::to_string(static_cast<long long>(v));
    std::string t = CLI::detail::to_string(v);
    return t;
  };
  const bool has_lo = std::isfinite(b.lo), has_hi = std::isfinite(b.hi);
  if (has_lo && has_hi) {
    s += std::string(" in ") + (b.lo_open ? "(" : "[") + num(b.lo) + ", " + num(b.hi) +
         (b.hi_open ? ")" : "]");
  } else if (has_lo) {
    s += std::string(b.lo_open ? " > " : " >= ") + num(b.lo);
  } else if (has_hi) {
    s += std::string(b.hi_open ? " < " : " <= ") + num(b.hi);
  }
  return s;
}

inline bool within(double v, const Bounds& b) {
  if (b.lo_open ? !(v > b.lo) : !(v >= b.lo)) return false;
  if (b.hi_open ? !(v < b.hi) : !(v <= b.hi)) return false;
  return true;
}

// The whole text is one finite decimal number (strtod alone accepts "1x", "nan", "inf", hex).
inline bool parse_finite(const std::string& s, double* out) {
  if (s.empty() || s.find_first_of("xXnNiI") != std::string::npos) return false;
  if (std::isspace(static_cast<unsigned char>(s.front())) != 0) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// The whole text is one decimal integer that fits a long long.
inline bool parse_integer(const std::string& s, long long* out) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s.front())) != 0) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *out = v;
  return true;
}

inline ValueError bad_value(const std::string& flag, const std::string& value,
                            const std::string& expected) {
  return ValueError(ErrorKind::kBadValue, flag + " '" + value + "': expected " + expected);
}

inline void require_value(const std::string& flag, const std::string& value) {
  if (value.empty()) throw ValueError(ErrorKind::kMissingValue, flag + " needs a value");
}

// The option names: "--name" or "--name,--old-name" (the old spelling a deprecated alias).
inline std::string first_name(const std::string& names) { return names.substr(0, names.find(',')); }

// A number (double, int, long long, ...) in bounds, converted from the whole argument.
template <class T>
CLI::Option* add_number(CLI::App& app, const std::string& names, T& target, const std::string& help,
                        Bounds bounds = any_finite()) {
  static_assert(std::is_arithmetic_v<T>);
  const std::string flag = first_name(names);
  return app
      .add_option_function<std::string>(
          names,
          [&target, flag, bounds](const std::string& v) {
            require_value(flag, v);
            if constexpr (std::is_integral_v<T>) {
              long long n = 0;
              if (!parse_integer(v, &n) || !within(static_cast<double>(n), bounds) ||
                  n < static_cast<long long>(std::numeric_limits<T>::min()) ||
                  static_cast<unsigned long long>(n) >
                      static_cast<unsigned long long>(std::numeric_limits<T>::max()))
                throw bad_value(flag, v, describe(bounds, true));
              target = static_cast<T>(n);
            } else {
              double x = 0.0;
              if (!parse_finite(v, &x) || !within(x, bounds))
                throw bad_value(flag, v, describe(bounds, false));
              target = static_cast<T>(x);
            }
          },
          help)
      ->type_name(std::is_integral_v<T> ? "N" : "X");
}

// A non-empty text (file names, interface lists).
inline CLI::Option* add_text(CLI::App& app, const std::string& names, std::string& target,
                             const std::string& help, const std::string& type = "TEXT") {
  const std::string flag = first_name(names);
  return app
      .add_option_function<std::string>(
          names,
          [&target, flag](const std::string& v) {
            require_value(flag, v);
            target = v;
          },
          help)
      ->type_name(type);
}

// One of a fixed set of names, each mapped to a value (several names may map to one value: the
// old spellings; only the names in `shown` are listed in the help and the error message).
template <class T>
CLI::Option* add_choice(CLI::App& app, const std::string& names, T& target,
                        std::vector<std::pair<std::string, T>> choices, const std::string& help,
                        std::vector<std::string> shown = {}) {
  const std::string flag = first_name(names);
  if (shown.empty())
    for (const auto& c : choices) shown.push_back(c.first);
  std::string list;
  for (const std::string& s : shown) list += (list.empty() ? "" : "|") + s;
  return app
      .add_option_function<std::string>(
          names,
          [&target, flag, choices = std::move(choices), list](const std::string& v) {
            require_value(flag, v);
            for (const auto& c : choices) {
              if (c.first == v) {
                target = c.second;
                return;
              }
            }
            throw bad_value(flag, v, "one of " + list);
          },
          help)
      ->type_name(list);
}

// A flag that may be given several times (each value kept, in order): `each` gets every value
// and throws bad_value() for a bad one.
template <class Each>
CLI::Option* add_repeated(CLI::App& app, const std::string& names, Each each,
                          const std::string& help, const std::string& type = "SPEC") {
  const std::string flag = first_name(names);
  return app
      .add_option_function<std::vector<std::string>>(
          names,
          [flag, each](const std::vector<std::string>& values) {
            for (const std::string& v : values) {
              require_value(flag, v);
              each(flag, v);
            }
          },
          help)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false)
      ->expected(1)
      ->type_name(type);
}

// A switch: sets target to `value`; "--switch=anything" is an error.
inline CLI::Option* add_switch(CLI::App& app, const std::string& names, bool& target,
                               const std::string& help, bool value = true) {
  return app
      .add_flag_callback(
          names, [&target, value] { target = value; }, help)
      ->disable_flag_override();
}

// The app with the shared conventions; `footer` documents the exit codes (and more).
inline void configure(CLI::App& app, const std::string& program, const std::string& footer) {
  app.name(program);
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.set_version_flag("--version", program + " " + kProjectVersion, "print the version and exit");
  app.footer(footer);
  app.get_formatter()->column_width(34);
}

// The outcome of parsing: run, print the help or the version, or an error.
struct Parsed {
  enum class Action : uint8_t { kRun, kHelp, kVersion, kError };
  Action action = Action::kRun;
  ErrorKind error = ErrorKind::kBadValue;
  std::string message;  // kError: names the flag (and the value); kVersion: the version line
};

// CLI11's own messages reworded in the style of ours ("--log needs a value").
inline Parsed to_parsed(const CLI::ParseError& e) {
  Parsed p;
  p.action = Parsed::Action::kError;
  std::string what = e.what();
  if (const auto* v = dynamic_cast<const ValueError*>(&e)) {
    p.error = v->kind();
    p.message = what;
  } else if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr ||
             dynamic_cast<const CLI::ExcludesError*>(&e) != nullptr) {
    p.error = ErrorKind::kUnknownOption;
    const std::string prefix = ": ";
    const std::size_t colon = what.rfind(prefix);
    const std::string args = colon == std::string::npos ? what : what.substr(colon + 2);
    p.message =
        (args.rfind('-', 0) == 0 && args != "-" ? "unknown option " : "unexpected argument ") +
        args;
  } else if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) {
    if (const std::size_t at = what.find(" was given a disallowed flag override");
        at != std::string::npos) {
      p.error = ErrorKind::kUnexpectedValue;
      p.message = "--" + what.substr(0, at) + " takes no value";
    } else {
      p.error = ErrorKind::kMissingValue;
      const std::size_t colon = what.find(':');
      p.message = (colon == std::string::npos ? what : what.substr(0, colon)) + " needs a value";
    }
  } else {
    p.error = ErrorKind::kBadValue;
    p.message = what;
  }
  return p;
}

// "--switch=value" for any switch (CLI11 itself lets "--switch=true" through).
inline bool switch_given_a_value(const CLI::App& app, int argc, const char* const* argv,
                                 std::string* message) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") return false;
    const std::size_t eq = arg.find('=');
    if (arg.rfind("--", 0) != 0 || eq == std::string::npos) continue;
    const std::string name = arg.substr(2, eq - 2);
    for (const CLI::Option* opt : app.get_options()) {
      if (opt->get_expected_max() != 0) continue;  // takes a value
      for (const std::string& lname : opt->get_lnames()) {
        if (lname == name) {
          *message = "--" + name + " takes no value";
          return true;
        }
      }
    }
  }
  return false;
}

// Parses; never prints.
inline Parsed parse(CLI::App& app, int argc, const char* const* argv) {
  if (std::string message; switch_given_a_value(app, argc, argv, &message))
    return {Parsed::Action::kError, ErrorKind::kUnexpectedValue, message};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    return {Parsed::Action::kHelp, ErrorKind::kBadValue, {}};
  } catch (const CLI::CallForAllHelp&) {
    return {Parsed::Action::kHelp, ErrorKind::kBadValue, {}};
  } catch (const CLI::CallForVersion& e) {
    return {Parsed::Action::kVersion, ErrorKind::kBadValue, e.what()};
  } catch (const CLI::ParseError& e) {
    return to_parsed(e);
  }
  return {};
}

// Prints what `parsed` asks for; the exit code (0 help / version, 2 error), or -1: run.
inline int report(const CLI::App& app, const Parsed& parsed) {
  switch (parsed.action) {
    case Parsed::Action::kRun:
      return -1;
    case Parsed::Action::kHelp:
      std::fputs(app.help().c_str(), stdout);
      return 0;
    case Parsed::Action::kVersion:
      std::printf("%s\n", parsed.message.c_str());
      return 0;
    case Parsed::Action::kError:
      break;
  }
  std::fprintf(stderr, "%s: %s\nRun with --help for the options.\n", app.get_name().c_str(),
               parsed.message.c_str());
  return 2;
}

}  // namespace program_cli
