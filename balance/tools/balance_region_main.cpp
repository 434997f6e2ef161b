// balance-region: computes the CoM balance region of a contact set (JSON or stabiliplus XML)
// and prints it as JSON. See --help (kDescription, kFooter) for the contract.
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
#include <nlohmann/json.hpp>
#include <optional>
#include <program_cli.hpp>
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

constexpr const char* kDescription =
    "Computes the region of CoM positions from which the robot can keep its balance on the "
    "given contacts (for every CoM acceleration of the set) and prints it as JSON.";

constexpr const char* kFooter =
    R"(INPUT is a contact set, JSON or stabiliplus XML, decided by content (first non-space
character '{' = JSON, '<' = XML); "-" reads standard input. A value follows its flag or comes
after '='; a flag given twice keeps the last value.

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
  gravity (0, 0, -9.81) and a = gravity - v. CoM bounds: the default box above.)";

struct Options {
  std::string input;
  bool is_static = false;
  balance::RegionMethod method = balance::RegionMethod::kExact;
  std::string method_name = "exact";
  std::optional<double> tolerance;
  std::optional<int> max_iterations;
  std::optional<int> friction_sides;
  double tolerance_value = 0.0;  // as parsed: the optionals above say whether they were given
  int max_iterations_value = 0;
  int friction_sides_value = 0;
  std::string output;
  std::string svg;
};

// The option table (one line per flag) and the checks CLI11 cannot express. Prints the help,
// the version or the error: -1 to run, otherwise the exit code (0 help / version, 2 bad).
int parse_args(int argc, char** argv, Options* o) {
  using program_cli::add_choice;
  using program_cli::add_number;
  using program_cli::add_switch;
  using program_cli::add_text;
  CLI::App app;
  program_cli::configure(app, kProgram, kFooter);
  app.description(kDescription);
  std::vector<std::string> inputs;
  app.add_option("INPUT", inputs, "contact set: a .json or .xml file, or - (standard input)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  add_switch(app, "--static", o->is_static,
             "static CoM polygon (2D, x-y; ignores the accelerations, needs gravity along -z)");
  add_choice(app, "--method", o->method,
             {{"projection", balance::RegionMethod::kProjection},
              {"exact", balance::RegionMethod::kExact}},
             "projection | exact (default exact). Ignored with --static.");
  add_number(app, "--tolerance", o->tolerance_value,
             "tolerance in m (default 1e-5 for exact and --static, 1e-3 for projection): exact: "
             "Hausdorff tolerance of each cross-section; projection: largest support gap "
             "between inner and outer approximations",
             program_cli::positive())
      ->type_name("T");
  add_number(app, "--max-iterations", o->max_iterations_value, "iteration limit (default 2000)",
             program_cli::closed(1, 100'000'000));
  add_number(app, "--friction-sides", o->friction_sides_value,
             "sides of the linearised friction cones (overrides the file)",
             program_cli::closed(balance::kMinFrictionSides, balance::kMaxFrictionSides))
      ->type_name("S");
  add_text(app, "--output,-o", o->output, "write the JSON to FILE instead of standard output",
           "FILE");
  add_text(app, "--svg", o->svg, "also draw the region and the contacts as an SVG picture", "FILE");
  const program_cli::Parsed parsed = program_cli::parse(app, argc, argv);
  if (parsed.action != program_cli::Parsed::Action::kRun) return program_cli::report(app, parsed);
  program_cli::Parsed check;
  check.action = program_cli::Parsed::Action::kError;
  if (inputs.size() > 1) {
    check.message = "more than one INPUT ('" + inputs[0] + "' and '" + inputs[1] + "')";
    return program_cli::report(app, check);
  }
  if (inputs.empty()) {
    check.message = "missing INPUT (a .json or .xml contact set)";
    return program_cli::report(app, check);
  }
  o->input = inputs[0];
  o->method_name = o->method == balance::RegionMethod::kExact ? "exact" : "projection";
  if (app.count("--tolerance") > 0) o->tolerance = o->tolerance_value;
  if (app.count("--max-iterations") > 0) o->max_iterations = o->max_iterations_value;
  if (app.count("--friction-sides") > 0) o->friction_sides = o->friction_sides_value;
  return -1;
}

// JSON number: shortest round-trip text; JSON has no NaN/infinity (null, which never happens
// for a valid region).
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  return balance::io::format_number(v);
}

using Json = nlohmann::ordered_json;  // keys in the order written

// A number, or null when it is not finite (never for a valid region).
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// The text of j: every value encoded by nlohmann-json (numbers as the shortest text that reads
// back to the same double); laid out one key per line and one row (a vertex, a half-space, a
// face: an array of scalars) per line.
void layout(const Json& j, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string inner(static_cast<std::size_t>(indent + 2), ' ');
  if (j.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& item : j.items()) {
      out += first ? "\n" : ",\n";
      first = false;
      out += inner + Json(item.key()).dump() + ": ";
      layout(item.value(), indent + 2, out);
    }
    out += first ? "}" : "\n" + pad + "}";
  } else if (j.is_array() && !j.empty() && j.front().is_structured()) {
    out += '[';
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += (i == 0 ? "\n" : ",\n") + inner;
      layout(j[i], indent + 2, out);
    }
    out += "\n" + pad + "]";
  } else if (j.is_array()) {
    out += '[';
    for (std::size_t i = 0; i < j.size(); ++i) out += (i == 0 ? "" : ", ") + j[i].dump();
    out += ']';
  } else {
    out += j.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
}

std::string region_json(const balance::Region& r, const std::string& status,
                        const std::string& method) {
  const bool is2d = r.dimension == 2;
  Json j;
  j["status"] = status;
  j["dimension"] = r.dimension;
  j["vertices"] = Json::array();
  for (int i = 0; i < r.vertices.size(); ++i) {
    const Eigen::Vector3d& v = r.vertices[i];
    Json row = {number(v.x()), number(v.y())};
    if (!is2d) row.push_back(number(v.z()));
    j["vertices"].push_back(std::move(row));
  }
  j["halfspaces"] = Json::array();
  for (int i = 0; i < r.halfspaces.size(); ++i) {
    const balance::Halfspace3& h = r.halfspaces[i];
    Json row = {number(h.normal.x()), number(h.normal.y())};
    if (!is2d) row.push_back(number(h.normal.z()));
    row.push_back(number(h.offset));
    j["halfspaces"].push_back(std::move(row));
  }
  if (!is2d) {
    j["faces"] = Json::array();
    const int nf = r.face_start.size() - 1;
    for (int f = 0; f < nf; ++f) {
      Json face = Json::array();
      for (int k = r.face_start[f]; k < r.face_start[f + 1]; ++k) face.push_back(r.face_indices[k]);
      j["faces"].push_back(std::move(face));
    }
  }
  const balance::RegionStats& st = r.stats;
  j["stats"] = {{"method", method},
                {"lp_solves", st.lp_solves},
                {"iterations", st.iterations},
                {"pivots", st.pivots},
                {"measure", number(st.measure)},
                {"max_support_gap_m", number(st.max_support_gap_m)},
                {"time_us", number(st.time_us)}};
  std::string out;
  layout(j, 0, out);
  return out + "\n";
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
  if (const int code = parse_args(argc, argv, &opt); code >= 0) return code;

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
