// balance-region: computes the CoM balance region of a contact set (JSON or stabiliplus XML)
// and prints it as JSON. See usage() for the contract.
//
// Exit codes: 0 ok (also an iteration limit: status "iteration_limit" and a warning),
// 2 bad input or bad command line, 3 no equilibrium (empty or flat region), 4 solver failure
// or capacity exceeded. On any error stdout stays empty: the whole output is built first.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "balance/balance_region.hpp"
#include "balance/region.hpp"
#include "contact_set_io.hpp"
#include "svg_writer.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitNoEquilibrium = 3;
constexpr int kExitSolver = 4;

constexpr const char* kProgram = "balance-region";

void usage(std::ostream& os) {
  os << R"(Usage: balance-region INPUT [--static] [--method projection|exact] [--tolerance T]
                      [--max-iterations N] [--friction-sides S] [--output FILE] [--svg FILE]

Computes the region of CoM positions from which the robot can keep its balance on the given
contacts (for every CoM acceleration of the set) and prints it as JSON.

INPUT                 contact set, JSON or stabiliplus XML, decided by content (first non-space
                      character '{' = JSON, '<' = XML); "-" reads standard input.
--static              static CoM polygon (2D, x-y; ignores the accelerations, needs gravity
                      along -z).
--method M            projection | exact (default exact). Ignored with --static.
--tolerance T         tolerance in m (default 1e-5 for exact and --static, 1e-3 for projection):
                      exact: Hausdorff tolerance of each cross-section; projection: largest
                      support gap between inner and outer approximations.
--max-iterations N    iteration limit (default 2000).
--friction-sides S    sides of the linearised friction cones, 3..16 (overrides the file).
--output FILE         write the JSON to FILE instead of standard output.
--svg FILE            also draw the region and the contacts as an SVG picture.
--help                this text.

Output: {"status": "ok"|"iteration_limit", "dimension": 2|3,
         "vertices": [[x, y(, z)], ...], "halfspaces": [[a_x, a_y(, a_z), b], ...] (a . c <= b),
         "faces": [[vertex indices], ...] (dimension 3 only),
         "stats": {"method", "lp_solves", "iterations", "pivots", "measure",
                   "max_support_gap_m", "time_us"}}
Exit codes: 0 ok (an iteration limit also exits 0, with a warning), 2 bad input or option,
3 no CoM position is in equilibrium (empty or flat region), 4 solver failure or capacity.

JSON input (SI units; optional fields show their default):
  {"mass": 39.0,
   "gravity": [0, 0, -9.81],
   "friction_sides": 8,
   "com_bounds": {"min": [-1, -1, 0], "max": [1, 1, 2]},
   "accelerations": [[0, 0, 0]],            CoM accelerations (m/s^2), 1..8 vertices
   "contacts": [                            1..32 contact points in total
     {"name": "LeftFoot_0", "position": [x, y, z], "normal": [nx, ny, nz],
      "friction": 0.7, "fmin": 0.0, "fmax": 400.0},       fmax omitted or null: no bound
     {"name": "RightHand", "surface": [[x, y, z], ...], "normal": [nx, ny, nz],
      "friction": 0.7, "fmax": 100.0}]}
  A "surface" contact is a planar contact polygon: it is expanded into one point contact per
  vertex (named RightHand_0, RightHand_1, ...), each with the given fmin/fmax. Normals point
  into the robot and need not be unit. Free-text "name", "comment", "description" are allowed.

stabiliplus XML input: <data><robot><Mass/><NumFeet/><ContactPoint>...</robot>
  <accelerations><matrix>...</accelerations></data>, R = Rx(phi) Rz(theta) Rx(psi), normal =
  R[:,2]. Each acceleration matrix is the gravito-inertial vector v = gravity - a: we use
  gravity (0, 0, -9.81) and a = gravity - v. CoM bounds: the default box above.
)";
}

struct Options {
  std::string input;
  bool is_static = false;
  balance::RegionMethod method = balance::RegionMethod::kExact;
  std::string method_name = "exact";
  std::optional<double> tolerance;
  std::optional<int> max_iterations;
  std::optional<int> friction_sides;
  std::string output;
  std::string svg;
  bool help = false;
};

struct ArgError {
  std::string message;
};

bool parse_double_arg(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

bool parse_int_arg(const std::string& s, long long* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *out = v;
  return true;
}

// Returns an error message, or "" on success.
std::string parse_args(int argc, char** argv, Options* o) {
  bool have_input = false;
  bool only_positional = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (only_positional || arg == "-" || arg.empty() || arg[0] != '-') {
      if (have_input) return "more than one INPUT ('" + o->input + "' and '" + arg + "')";
      o->input = arg;
      have_input = true;
      continue;
    }
    if (arg == "--") {
      only_positional = true;
      continue;
    }
    std::string value;
    bool has_inline_value = false;
    if (const std::size_t eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_inline_value = true;
    }
    auto take_value = [&](std::string* out) -> std::string {
      if (has_inline_value) {
        *out = value;
        return "";
      }
      if (i + 1 >= argc) return arg + ": missing value";
      *out = argv[++i];
      return "";
    };
    auto no_value = [&]() -> std::string {
      return has_inline_value ? arg + ": takes no value" : "";
    };
    std::string err;
    if (arg == "--help" || arg == "-h") {
      if (!(err = no_value()).empty()) return err;
      o->help = true;
    } else if (arg == "--static") {
      if (!(err = no_value()).empty()) return err;
      o->is_static = true;
    } else if (arg == "--method") {
      std::string v;
      if (!(err = take_value(&v)).empty()) return err;
      if (v == "exact") {
        o->method = balance::RegionMethod::kExact;
      } else if (v == "projection") {
        o->method = balance::RegionMethod::kProjection;
      } else {
        return "--method: '" + v + "' is not one of: projection, exact";
      }
      o->method_name = v;
    } else if (arg == "--tolerance") {
      std::string v;
      if (!(err = take_value(&v)).empty()) return err;
      double t = 0;
      if (!parse_double_arg(v, &t)) return "--tolerance: '" + v + "' is not a number";
      if (!std::isfinite(t) || !(t > 0.0))
        return "--tolerance: must be a finite number > 0 (got " + v + ")";
      o->tolerance = t;
    } else if (arg == "--max-iterations") {
      std::string v;
      if (!(err = take_value(&v)).empty()) return err;
      long long n = 0;
      if (!parse_int_arg(v, &n)) return "--max-iterations: '" + v + "' is not an integer";
      if (n < 1 || n > 100000000) return "--max-iterations: " + v + " outside [1, 100000000]";
      o->max_iterations = static_cast<int>(n);
    } else if (arg == "--friction-sides") {
      std::string v;
      if (!(err = take_value(&v)).empty()) return err;
      long long n = 0;
      if (!parse_int_arg(v, &n)) return "--friction-sides: '" + v + "' is not an integer";
      if (n < balance::kMinFrictionSides || n > balance::kMaxFrictionSides) {
        return "--friction-sides: " + v + " outside [" +
               std::to_string(balance::kMinFrictionSides) + ", " +
               std::to_string(balance::kMaxFrictionSides) + "]";
      }
      o->friction_sides = static_cast<int>(n);
    } else if (arg == "--output" || arg == "-o") {
      if (!(err = take_value(&o->output)).empty()) return err;
      if (o->output.empty()) return arg + ": empty file name";
    } else if (arg == "--svg") {
      if (!(err = take_value(&o->svg)).empty()) return err;
      if (o->svg.empty()) return arg + ": empty file name";
    } else {
      return "unknown option '" + arg + "'";
    }
  }
  if (!o->help && !have_input) return "missing INPUT (a .json or .xml contact set)";
  return "";
}

// JSON number: shortest round-trip text; JSON has no NaN/infinity (null, which never happens
// for a valid region).
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  return balance::io::format_number(v);
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out.push_back(c);
        }
    }
  }
  return out + "\"";
}

std::string region_json(const balance::Region& r, const std::string& status,
                        const std::string& method) {
  const bool is2d = r.dimension == 2;
  std::string s = "{\n";
  s += "  \"status\": " + json_string(status) + ",\n";
  s += "  \"dimension\": " + std::to_string(r.dimension) + ",\n";
  s += "  \"vertices\": [";
  for (int i = 0; i < r.vertices.size(); ++i) {
    const Eigen::Vector3d& v = r.vertices[i];
    s += (i == 0 ? "\n    [" : ",\n    [") + num(v.x()) + ", " + num(v.y());
    if (!is2d) s += ", " + num(v.z());
    s += "]";
  }
  s += r.vertices.empty() ? "],\n" : "\n  ],\n";
  s += "  \"halfspaces\": [";
  for (int i = 0; i < r.halfspaces.size(); ++i) {
    const balance::Halfspace3& h = r.halfspaces[i];
    s += (i == 0 ? "\n    [" : ",\n    [") + num(h.normal.x()) + ", " + num(h.normal.y());
    if (!is2d) s += ", " + num(h.normal.z());
    s += ", " + num(h.offset) + "]";
  }
  s += r.halfspaces.empty() ? "],\n" : "\n  ],\n";
  if (!is2d) {
    s += "  \"faces\": [";
    const int nf = r.face_start.size() - 1;
    for (int f = 0; f < nf; ++f) {
      s += f == 0 ? "\n    [" : ",\n    [";
      for (int k = r.face_start[f]; k < r.face_start[f + 1]; ++k) {
        s += (k == r.face_start[f] ? "" : ", ") + std::to_string(r.face_indices[k]);
      }
      s += "]";
    }
    s += nf <= 0 ? "],\n" : "\n  ],\n";
  }
  const balance::RegionStats& st = r.stats;
  s += "  \"stats\": {\n";
  s += "    \"method\": " + json_string(method) + ",\n";
  s += "    \"lp_solves\": " + std::to_string(st.lp_solves) + ",\n";
  s += "    \"iterations\": " + std::to_string(st.iterations) + ",\n";
  s += "    \"pivots\": " + std::to_string(st.pivots) + ",\n";
  s += "    \"measure\": " + num(st.measure) + ",\n";
  s += "    \"max_support_gap_m\": " + num(st.max_support_gap_m) + ",\n";
  s += "    \"time_us\": " + num(st.time_us) + "\n";
  s += "  }\n}\n";
  return s;
}

bool write_file(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) {
    *error = path + ": cannot open for writing: " + std::strerror(errno);
    return false;
  }
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  f.close();
  if (!f) {
    *error = path + ": write error";
    return false;
  }
  return true;
}

int fail(int code, const std::string& message) {
  std::cerr << kProgram << ": " << message << "\n";
  return code;
}

int run(int argc, char** argv) {
  Options opt;
  if (const std::string err = parse_args(argc, argv, &opt); !err.empty()) {
    std::cerr << kProgram << ": " << err << "\nTry '" << kProgram << " --help'.\n";
    return kExitBadInput;
  }
  if (opt.help) {
    usage(std::cout);
    std::cout.flush();
    return kExitOk;
  }

  balance::io::ContactSet set;
  if (const balance::io::IoResult r = balance::io::load_contact_set(opt.input, set); !r.ok) {
    return fail(kExitBadInput, r.message);
  }
  balance::BalanceProblem& problem = set.problem;
  const std::string source = opt.input == "-" ? "<stdin>" : opt.input;
  if (opt.friction_sides) {
    problem.friction_sides = *opt.friction_sides;
    if (const balance::ProblemCheck c = balance::check_problem(problem); !c.ok()) {
      return fail(kExitBadInput, balance::io::describe_problem_error(c, set, source));
    }
  }

  const balance::RegionMethod method =
      opt.is_static ? balance::RegionMethod::kStaticPolygon : opt.method;
  const std::string method_name = opt.is_static ? "static" : opt.method_name;
  if (opt.is_static) {
    const Eigen::Vector3d& g = problem.gravity_mps2;
    if (!(g.z() < 0.0) || g.x() != 0.0 || g.y() != 0.0) {
      return fail(kExitBadInput,
                  source + ": gravity: [" + num(g.x()) + ", " + num(g.y()) + ", " + num(g.z()) +
                      "] is not along -z, which --static (the static polygon) needs");
    }
  }

  balance::RegionSettings settings;
  settings.tolerance_m =
      opt.tolerance.value_or(method == balance::RegionMethod::kProjection ? 1e-3 : 1e-5);
  if (opt.max_iterations) settings.max_iterations = *opt.max_iterations;

  auto data = balance::make_balance_data();
  if (!data) return fail(kExitSolver, "cannot allocate the solver workspace");
  auto region = std::make_unique<balance::Region>();  // large: not on the stack

  const auto t0 = std::chrono::steady_clock::now();
  const balance::RegionStatus st =
      balance::compute_region(problem, method, settings, *data, *region);
  const auto t1 = std::chrono::steady_clock::now();
  region->stats.time_us = std::chrono::duration<double, std::micro>(t1 - t0).count();

  std::string status;
  switch (st) {
    case balance::RegionStatus::kOk:
      status = "ok";
      break;
    case balance::RegionStatus::kIterationLimit:
      status = "iteration_limit";
      break;
    case balance::RegionStatus::kInvalidProblem: {
      const balance::ProblemCheck c = balance::check_problem(problem);
      return fail(kExitBadInput, c.ok() ? source + ": the " + method_name +
                                              " method rejected the problem as invalid"
                                        : balance::io::describe_problem_error(c, set, source));
    }
    case balance::RegionStatus::kEmpty:
      return fail(kExitNoEquilibrium,
                  source +
                      ": no CoM position is in equilibrium for every acceleration (the "
                      "balance region is empty)");
    case balance::RegionStatus::kNoInterior:
      return fail(kExitNoEquilibrium,
                  source +
                      ": no CoM position is robustly in equilibrium: the balance region is "
                      "flat (no interior), unusable as a constraint");
    case balance::RegionStatus::kSolverFailure:
      return fail(kExitSolver, source +
                                   ": solver failure: an LP ended numerically failed or unbounded "
                                   "(try another --method or --friction-sides)");
    case balance::RegionStatus::kCapacityExceeded:
      return fail(kExitSolver, source +
                                   ": capacity exceeded: the region needs more vertices or faces "
                                   "than the compiled capacity (try a larger --tolerance)");
    default:
      return fail(kExitSolver,
                  source + ": unexpected region status " + std::to_string(static_cast<int>(st)));
  }

  const std::string out = region_json(*region, status, method_name);
  if (!opt.svg.empty()) {
    const std::string title = "Balance region: " + (set.name.empty() ? source : set.name);
    std::string error;
    if (!write_file(opt.svg, balance::io::region_to_svg(*region, problem, set.contact_names, title),
                    &error)) {
      return fail(kExitBadInput, error);
    }
  }
  if (st == balance::RegionStatus::kIterationLimit) {
    std::cerr << kProgram << ": warning: " << source << ": iteration limit ("
              << settings.max_iterations
              << ") reached before the tolerance; the region is valid but coarser\n";
  }
  if (!opt.output.empty()) {
    std::string error;
    if (!write_file(opt.output, out, &error)) return fail(kExitBadInput, error);
  } else {
    std::fwrite(out.data(), 1, out.size(), stdout);
    if (std::fflush(stdout) != 0) return fail(kExitBadInput, "cannot write to standard output");
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << kProgram << ": internal error\n";
  }
  return kExitSolver;
}
