#pragma once
// Reading contact sets into a balance::BalanceProblem (tool code: allocates, never throws out
// of this API; every failure is an IoResult with a message naming the file and the field).
//
// JSON format (the command-line contract):
//   {"mass": 39.0,                                   required, kg, > 0
//    "gravity": [0, 0, -9.81],                       optional, m/s^2, default [0, 0, -9.81]
//    "friction_sides": 8,                            optional, integer in [3, 16], default 8
//    "com_bounds": {"min": [-1, -1, 0], "max": [1, 1, 2]},   optional box (m), this default
//    "accelerations": [[ax, ay, az], ...],           optional CoM accelerations (m/s^2),
//                                                    1..8 entries, default [[0, 0, 0]]
//    "contacts": [                                   required, 1..32 points in total
//      {"name": "LeftFoot_0", "position": [x, y, z], "normal": [nx, ny, nz],
//       "friction": 0.7, "fmin": 0.0, "fmax": 400.0},
//      {"name": "RightHand", "surface": [[x, y, z], ...], "normal": [nx, ny, nz],
//       "friction": 0.7, "fmin": 0.0, "fmax": 100.0}, ...]}
//   A contact has either "position" (one point) or "surface" (the vertices of a planar contact
//   polygon, expanded into one point contact per vertex with add_surface_contact(); fmin/fmax
//   apply to each vertex, the names become "<name>_0", "<name>_1", ...). "name" is optional
//   (default "contact_<i>"), "fmin" defaults to 0, "fmax" to none (+infinity; null also means
//   none). Normals need not be unit (they are normalised; zero is rejected); the tangent is
//   default_tangent(normal). Optional free-text fields: top-level "name", "comment",
//   "description", and "comment" in a contact. Any other field is an error (typos such as
//   "fMax" would otherwise silently change the result).
//
// stabiliplus XML format (github.com/JulienRo7/stabiliplus contact-set files):
//   <data><robot name=".."><Mass mass=".."/><NumFeet n_feet=".."/>
//     <ContactPoint name=".."><friction mu=".."/><flim fmax=".." fmin=".."/>
//       <matrix name="position" row="3" column="1"><line><v>x</v></line>...(3 lines)</matrix>
//       <rotation phi=".." theta=".." psi=".."/>  or  <matrix name="rotation" row="3"
//       column="3"> given row by row; optional <contactType type="support"/></ContactPoint>...
//   </robot><accelerations><matrix row="3" column="1">(3 lines)</matrix>...</accelerations>
//   </data>
//   R = Rx(phi) Rz(theta) Rx(psi); normal = R[:,2], tangent1 = R[:,0]. Each acceleration matrix
//   is stabiliplus' gravito-inertial vector v = gravity - (CoM acceleration), so we set
//   gravity = (0, 0, -9.81) and the CoM acceleration a = gravity - v (v = (0, 0, -9.81) gives
//   a = 0). Defaults: mass 1, fmax 1000, fmin 0, a = 0 if there is no <accelerations>. CoM
//   bounds: the default box above. friction_sides: 8. Comments are ignored; unknown elements,
//   a "constrained" contactType, and NumFeet different from the number of ContactPoint are
//   errors.
#include <string>
#include <string_view>
#include <vector>

#include "balance/problem.hpp"

namespace balance::io {

struct ContactSet {
  BalanceProblem problem;
  std::vector<std::string> contact_names;  // one per problem.contacts entry
  std::string name;                        // JSON "name" or XML <robot name>; may be empty
};

struct IoResult {
  bool ok = false;
  std::string message;  // on failure: "<source>: <field>: <what is wrong>"
};

enum class InputFormat { kUnknown, kJson, kXml };

// By content: the first non-space character (after an optional UTF-8 BOM) is '{' for JSON,
// '<' for XML.
[[nodiscard]] InputFormat detect_format(std::string_view text);

// `source` names the input in messages (usually the file path). On failure `out` is unchanged.
[[nodiscard]] IoResult parse_json_contact_set(std::string_view text, std::string_view source,
                                              ContactSet& out);
[[nodiscard]] IoResult parse_xml_contact_set(std::string_view text, std::string_view source,
                                             ContactSet& out);
// Detects the format, then parses.
[[nodiscard]] IoResult parse_contact_set(std::string_view text, std::string_view source,
                                         ContactSet& out);
// Reads the file at `path` ("-": standard input) and parses it.
[[nodiscard]] IoResult load_contact_set(const std::string& path, ContactSet& out);

// "<source>: <field>: <what>" for a failed check_problem() of `set` (e.g. after overriding
// friction_sides), naming the contact by index and name.
[[nodiscard]] std::string describe_problem_error(const ProblemCheck& check, const ContactSet& set,
                                                 std::string_view source);

// Shortest decimal text that reads back as exactly `value` ("50", "0.1", "1e-05", "inf").
[[nodiscard]] std::string format_number(double value);

}  // namespace balance::io
