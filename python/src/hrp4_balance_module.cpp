// The hrp4_balance Python module (pybind11): balance regions from a contact set given as a dict
// in the command line's JSON schema or as a JSON / stabiliplus XML file, read by the same
// parser as balance-region (balance/tools/contact_set_io.hpp). Not real-time code: exceptions
// and RTTI on. The GIL is released while parsing and computing.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "balance/balance_region.hpp"
#include "balance/region.hpp"
#include "balance/region_queries.hpp"
#include "contact_set_io.hpp"

namespace py = pybind11;

namespace {

// The statuses as the command line names them ("ok", "iteration_limit") and the others in the
// same style.
const char* status_name(balance::RegionStatus status) {
  switch (status) {
    case balance::RegionStatus::kOk:
      return "ok";
    case balance::RegionStatus::kInvalidProblem:
      return "invalid_problem";
    case balance::RegionStatus::kEmpty:
      return "empty";
    case balance::RegionStatus::kNoInterior:
      return "no_interior";
    case balance::RegionStatus::kIterationLimit:
      return "iteration_limit";
    case balance::RegionStatus::kSolverFailure:
      return "solver_failure";
    case balance::RegionStatus::kCapacityExceeded:
      return "capacity_exceeded";
  }
  return "unknown";
}

// One computed (or given) region: the C++ value, kept for the queries, and how it was made.
struct PyRegion {
  std::shared_ptr<balance::Region> region = std::make_shared<balance::Region>();
  std::string method;
  std::string message;  // why, for a status other than ok (the command line's words)
};

py::array_t<double> vertices_array(const balance::Region& r) {
  const py::ssize_t d = r.dimension == 2 ? 2 : 3;
  py::array_t<double> a({static_cast<py::ssize_t>(r.vertices.size()), d});
  auto m = a.mutable_unchecked<2>();
  for (int i = 0; i < r.vertices.size(); ++i)
    for (py::ssize_t k = 0; k < d; ++k) m(i, k) = r.vertices[i][static_cast<int>(k)];
  return a;
}

py::array_t<double> halfspaces_array(const balance::Region& r) {
  const py::ssize_t d = r.dimension == 2 ? 2 : 3;
  py::array_t<double> a({static_cast<py::ssize_t>(r.halfspaces.size()), d + 1});
  auto m = a.mutable_unchecked<2>();
  for (int i = 0; i < r.halfspaces.size(); ++i) {
    for (py::ssize_t k = 0; k < d; ++k) m(i, k) = r.halfspaces[i].normal[static_cast<int>(k)];
    m(i, d) = r.halfspaces[i].offset;
  }
  return a;
}

py::list faces_list(const balance::Region& r) {
  py::list faces;
  if (r.dimension == 2) return faces;
  for (int f = 0; f + 1 < r.face_start.size(); ++f) {
    py::list face;
    for (int k = r.face_start[f]; k < r.face_start[f + 1]; ++k) face.append(r.face_indices[k]);
    faces.append(face);
  }
  return faces;
}

py::dict stats_dict(const PyRegion& p) {
  const balance::RegionStats& s = p.region->stats;
  py::dict d;
  d["method"] = p.method;
  d["lp_solves"] = s.lp_solves;
  d["iterations"] = s.iterations;
  d["pivots"] = s.pivots;
  d["measure"] = s.measure;
  d["max_support_gap_m"] = s.max_support_gap_m;
  d["time_us"] = s.time_us;
  return d;
}

Eigen::Vector3d point_arg(const PyRegion& p, const py::array_t<double>& com) {
  const int d = p.region->dimension == 2 ? 2 : 3;
  if (com.ndim() != 1 || (com.shape(0) != d && com.shape(0) != 3))
    throw py::value_error("com: expected " + std::to_string(d) + " coordinates");
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  auto v = com.unchecked<1>();
  for (py::ssize_t k = 0; k < com.shape(0); ++k) c[static_cast<int>(k)] = v(k);
  return c;
}

double margin(const PyRegion& p, const py::array_t<double>& com) {
  return balance::signed_margin_m(*p.region, point_arg(p, com));
}

py::tuple chebyshev_center(const PyRegion& p) {
  auto data = balance::make_balance_data();
  if (!data) throw std::runtime_error("cannot allocate the solver workspace");
  balance::Ball ball;
  balance::RegionStatus st;
  {
    py::gil_scoped_release release;
    st = balance::chebyshev_center(*p.region, *data, &ball);
  }
  if (st != balance::RegionStatus::kOk)
    throw py::value_error(std::string("chebyshev_center: ") + balance::to_string(st));
  const py::ssize_t d = p.region->dimension == 2 ? 2 : 3;
  py::array_t<double> c(d);
  auto m = c.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < d; ++k) m(k) = ball.center_m[static_cast<int>(k)];
  return py::make_tuple(c, ball.radius_m);
}

// A region from half-spaces a . c <= b (rows [a_x, a_y(, a_z), b]); the normals are scaled to
// unit length, as a computed region's. For the queries on a region of one's own.
PyRegion from_halfspaces(const py::array_t<double>& rows) {
  if (rows.ndim() != 2 || (rows.shape(1) != 3 && rows.shape(1) != 4))
    throw py::value_error("halfspaces: expected an (M, 3) or (M, 4) array [a..., b]");
  if (rows.shape(0) > balance::kMaxRegionHalfspaces)
    throw py::value_error("halfspaces: more than the compiled capacity " +
                          std::to_string(balance::kMaxRegionHalfspaces));
  PyRegion p;
  p.method = "given";
  p.region->dimension = rows.shape(1) == 3 ? 2 : 3;
  p.region->status = balance::RegionStatus::kOk;
  const py::ssize_t d = rows.shape(1) - 1;
  auto m = rows.unchecked<2>();
  for (py::ssize_t i = 0; i < rows.shape(0); ++i) {
    balance::Halfspace3 h;
    h.normal.setZero();
    for (py::ssize_t k = 0; k < d; ++k) h.normal[static_cast<int>(k)] = m(i, k);
    const double n = h.normal.norm();
    if (!(n > 0.0) || !std::isfinite(n) || !std::isfinite(m(i, d)))
      throw py::value_error("halfspaces[" + std::to_string(i) + "]: zero or non-finite normal");
    h.normal /= n;
    h.offset = m(i, d) / n;
    (void)p.region->halfspaces.push_back(h);
  }
  return p;
}

balance::io::ContactSet parse_contact_set(const py::object& contact_set, std::string* source) {
  balance::io::ContactSet set;
  balance::io::IoResult r;
  if (py::isinstance<py::dict>(contact_set)) {
    *source = "contact_set";
    // numpy arrays and scalars (positions, normals) as JSON lists and numbers.
    const py::cpp_function to_list([](const py::object& o) -> py::object {
      if (py::hasattr(o, "tolist")) return o.attr("tolist")();
      throw py::type_error("contact_set: " + py::repr(o).cast<std::string>() +
                           " is not a JSON value");
    });
    const std::string text = py::module_::import("json")
                                 .attr("dumps")(contact_set, py::arg("default") = to_list)
                                 .cast<std::string>();
    py::gil_scoped_release release;
    r = balance::io::parse_json_contact_set(text, *source, set);
  } else if (py::isinstance<py::str>(contact_set) ||
             py::isinstance(contact_set, py::module_::import("os").attr("PathLike"))) {
    *source = py::module_::import("os").attr("fspath")(contact_set).cast<std::string>();
    py::gil_scoped_release release;
    r = balance::io::load_contact_set(*source, set);
  } else {
    throw py::type_error("contact_set: expected a dict (the JSON schema) or a file path");
  }
  if (!r.ok) throw py::value_error(r.message);
  return set;
}

std::string format(double v) { return balance::io::format_number(v); }

PyRegion compute_region(const py::object& contact_set, const std::string& method_name,
                        bool is_static, std::optional<double> tolerance,
                        std::optional<int> friction_sides, std::optional<int> max_iterations) {
  balance::RegionMethod method = balance::RegionMethod::kExact;
  if (method_name == "projection") {
    method = balance::RegionMethod::kProjection;
  } else if (method_name != "exact") {
    throw py::value_error("method: '" + method_name + "' is not one of: projection, exact");
  }
  if (tolerance && (!std::isfinite(*tolerance) || !(*tolerance > 0.0)))
    throw py::value_error("tolerance: must be a finite number > 0 (got " + format(*tolerance) +
                          ")");
  if (max_iterations && (*max_iterations < 1 || *max_iterations > 100000000))
    throw py::value_error("max_iterations: " + std::to_string(*max_iterations) +
                          " outside [1, 100000000]");
  if (friction_sides && (*friction_sides < balance::kMinFrictionSides ||
                         *friction_sides > balance::kMaxFrictionSides)) {
    throw py::value_error("friction_sides: " + std::to_string(*friction_sides) + " outside [" +
                          std::to_string(balance::kMinFrictionSides) + ", " +
                          std::to_string(balance::kMaxFrictionSides) + "]");
  }

  std::string source;
  balance::io::ContactSet set = parse_contact_set(contact_set, &source);
  balance::BalanceProblem& problem = set.problem;
  if (friction_sides) {
    problem.friction_sides = *friction_sides;
    if (const balance::ProblemCheck c = balance::check_problem(problem); !c.ok())
      throw py::value_error(balance::io::describe_problem_error(c, set, source));
  }
  if (is_static) {
    method = balance::RegionMethod::kStaticPolygon;
    const Eigen::Vector3d& g = problem.gravity_mps2;
    if (!(g.z() < 0.0) || g.x() != 0.0 || g.y() != 0.0) {
      throw py::value_error(source + ": gravity: [" + format(g.x()) + ", " + format(g.y()) + ", " +
                            format(g.z()) +
                            "] is not along -z, which static=True (the static polygon) needs");
    }
  }

  balance::RegionSettings settings;
  settings.tolerance_m =
      tolerance.value_or(method == balance::RegionMethod::kProjection ? 1e-3 : 1e-5);
  if (max_iterations) settings.max_iterations = *max_iterations;

  auto data = balance::make_balance_data();
  if (!data) throw std::runtime_error("cannot allocate the solver workspace");
  PyRegion out;
  out.method = is_static ? "static" : method_name;
  balance::RegionStatus st;
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    st = balance::compute_region(problem, method, settings, *data, *out.region);
    const auto t1 = std::chrono::steady_clock::now();
    out.region->stats.time_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  }
  out.region->status = st;
  switch (st) {
    case balance::RegionStatus::kOk:
      break;
    case balance::RegionStatus::kInvalidProblem: {
      const balance::ProblemCheck c = balance::check_problem(problem);
      throw py::value_error(c.ok() ? source + ": the " + out.method +
                                         " method rejected the problem as invalid"
                                   : balance::io::describe_problem_error(c, set, source));
    }
    case balance::RegionStatus::kIterationLimit:
      out.message = source + ": iteration limit (" + std::to_string(settings.max_iterations) +
                    ") reached before the tolerance; the region is valid but coarser";
      break;
    case balance::RegionStatus::kEmpty:
      out.message = source +
                    ": no CoM position is in equilibrium for every acceleration (the balance "
                    "region is empty)";
      break;
    case balance::RegionStatus::kNoInterior:
      out.message = source +
                    ": no CoM position is robustly in equilibrium: the balance region is flat "
                    "(no interior), unusable as a constraint";
      break;
    default:
      out.message = source + ": " + balance::to_string(st);
  }
  // Without a usable region nothing is returned but the status (as the command line).
  if (st != balance::RegionStatus::kOk && st != balance::RegionStatus::kIterationLimit) {
    out.region->vertices.clear();
    out.region->halfspaces.clear();
    out.region->face_start.clear();
    out.region->face_indices.clear();
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_hrp4_balance, m) {
  m.doc() = "CoM balance regions of multi-contact stances (the hrp4_balance C++ library)";
  m.attr("__version__") = HRP4_BALANCE_VERSION;

  py::class_<PyRegion>(m, "Region",
                       "A balance region: vertices, unit-normal half-spaces a . c <= b, faces")
      .def_property_readonly(
          "status", [](const PyRegion& p) { return status_name(p.region->status); },
          "'ok', 'iteration_limit' (valid, coarser), 'empty', 'no_interior', 'solver_failure', "
          "'capacity_exceeded'")
      .def_property_readonly("ok",
                             [](const PyRegion& p) {
                               return p.region->status == balance::RegionStatus::kOk ||
                                      p.region->status == balance::RegionStatus::kIterationLimit;
                             })
      .def_property_readonly("message", [](const PyRegion& p) { return p.message; })
      .def_property_readonly("dimension", [](const PyRegion& p) { return p.region->dimension; })
      .def_property_readonly(
          "vertices", [](const PyRegion& p) { return vertices_array(*p.region); },
          "(N, dimension) array of vertices (m)")
      .def_property_readonly(
          "halfspaces", [](const PyRegion& p) { return halfspaces_array(*p.region); },
          "(M, dimension + 1) array of rows [a..., b], a . c <= b, |a| = 1")
      .def_property_readonly(
          "faces", [](const PyRegion& p) { return faces_list(*p.region); },
          "vertex indices of each face (dimension 3; empty list in 2D)")
      .def_property_readonly("stats", &stats_dict)
      .def("margin", &margin, py::arg("com"),
           "Signed distance (m) from com to the nearest face: > 0 inside, < 0 outside")
      .def(
          "contains",
          [](const PyRegion& p, const py::array_t<double>& com, double margin_m) {
            return margin(p, com) >= margin_m;
          },
          py::arg("com"), py::arg("margin") = 0.0)
      .def("chebyshev_center", &chebyshev_center,
           "(centre, radius) of the largest ball (disc in 2D) inside the region")
      .def_static("from_halfspaces", &from_halfspaces, py::arg("halfspaces"),
                  "A region given by rows [a..., b] (a . c <= b), for the queries")
      .def("__repr__", [](const PyRegion& p) {
        return "<hrp4_balance.Region status=" + std::string(status_name(p.region->status)) +
               " dimension=" + std::to_string(p.region->dimension) +
               " vertices=" + std::to_string(p.region->vertices.size()) +
               " halfspaces=" + std::to_string(p.region->halfspaces.size()) + ">";
      });

  m.def("compute_region", &compute_region, py::arg("contact_set"), py::arg("method") = "exact",
        py::arg("static") = false, py::arg("tolerance") = py::none(),
        py::arg("friction_sides") = py::none(), py::arg("max_iterations") = py::none(),
        R"(Balance region of a contact set.

contact_set: a dict in balance-region's JSON schema, or the path of a JSON or stabiliplus XML
file. method: "exact" (default) or "projection"; static=True: the static CoM polygon (2D).
tolerance (m): default 1e-5 (exact, static) or 1e-3 (projection). friction_sides: 3..16,
overrides the contact set's. Bad input raises ValueError naming the field; a stance without
equilibrium is a status ("empty", "no_interior"), not an exception.)");
  m.def("margin", &margin, py::arg("region"), py::arg("com"));
  m.def("chebyshev_center", &chebyshev_center, py::arg("region"));
}
