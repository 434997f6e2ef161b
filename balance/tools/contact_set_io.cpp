// JSON and stabiliplus-XML contact sets -> balance::BalanceProblem. See contact_set_io.hpp for
// both formats. Nothing here throws out of the API: nlohmann::json is used without exceptions
// (parse(..., nullptr, false), types checked before get) and tinyxml2 never throws.
#include "contact_set_io.hpp"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>
#include <utility>

namespace balance::io {
namespace {

using Eigen::Vector3d;
using nlohmann::json;

constexpr double kDefaultGravityZ = -9.81;
const Vector3d kDefaultComMin(-1.0, -1.0, 0.0);
const Vector3d kDefaultComMax(1.0, 1.0, 2.0);

std::string squote(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string vec_text(const Vector3d& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

std::string capacity_text(std::size_t n, int capacity) {
  return "(" + std::to_string(n) + " > compiled capacity " + std::to_string(capacity) + ")";
}

std::string sides_range_text() {
  return "[" + std::to_string(kMinFrictionSides) + ", " + std::to_string(kMaxFrictionSides) + "]";
}

// ------------------------------------------------------------------------------------------
// JSON

// Records where and why nlohmann's parser stopped (it is only run on text that failed).
struct JsonErrorSax : nlohmann::json_sax<json> {
  std::size_t position = 0;
  std::string what;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t pos, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    position = pos;
    what = ex.what();
    // "[json.exception.parse_error.101] parse error at line 1, ..." -> "parse error at line 1, ..."
    const std::size_t close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos) {
      what.erase(0, close + 2);
    }
    return false;
  }
};

// The last object key that starts before byte `end` ("" if none): names the field near a
// syntax error such as `"friction": NaN`.
std::string last_key_before(std::string_view text, std::size_t end) {
  end = std::min(end, text.size());
  std::string last;
  std::size_t i = 0;
  while (i < end) {
    if (text[i] != '"') {
      ++i;
      continue;
    }
    std::string s;
    std::size_t j = i + 1;
    for (; j < text.size(); ++j) {
      if (text[j] == '\\' && j + 1 < text.size()) {
        s.push_back(text[++j]);
      } else if (text[j] == '"') {
        break;
      } else {
        s.push_back(text[j]);
      }
    }
    std::size_t k = j + 1;
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k])) != 0) ++k;
    if (k < text.size() && text[k] == ':' && i < end) last = s;
    i = j + 1;
  }
  return last;
}

class JsonReader {
 public:
  explicit JsonReader(std::string_view source) : source_(source) {}

  bool fail(const std::string& what) {
    message_ = source_ + ": " + what;
    return false;
  }
  [[nodiscard]] const std::string& message() const { return message_; }

  static const json* find(const json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  static std::string type_of(const json& j) {
    if (j.is_number_integer() || j.is_number_float()) return "number";
    return j.type_name();
  }

  bool number(const json& j, const std::string& field, double* out) {
    if (!j.is_number()) return fail(field + ": expected a number, got " + type_of(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) return fail(field + ": not a finite number");
    *out = v;
    return true;
  }

  bool vec3(const json& j, const std::string& field, Vector3d* out) {
    if (!j.is_array()) return fail(field + ": expected an array of 3 numbers, got " + type_of(j));
    if (j.size() != 3) {
      return fail(field + ": expected an array of 3 numbers, got " + std::to_string(j.size()) +
                  (j.size() == 1 ? " element" : " elements"));
    }
    for (int k = 0; k < 3; ++k) {
      if (!number(j[static_cast<std::size_t>(k)], field + "[" + std::to_string(k) + "]",
                  &(*out)[k])) {
        return false;
      }
    }
    return true;
  }

  bool nonzero_vec3(const json& j, const std::string& field, Vector3d* out) {
    if (!vec3(j, field, out)) return false;
    if (!(out->cwiseAbs().maxCoeff() > 0.0)) return fail(field + ": zero vector");
    return true;
  }

  // `prefix` is "" at the top level, else "contacts[2]" etc.
  bool only_keys(const json& object, const std::string& prefix,
                 std::initializer_list<const char*> allowed) {
    for (auto it = object.begin(); it != object.end(); ++it) {
      const bool known =
          std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return it.key() == a; });
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        return fail((prefix.empty() ? "" : prefix + ": ") + "unknown field " + squote(it.key()) +
                    " (expected one of: " + list + ")");
      }
    }
    return true;
  }

  bool missing(const std::string& prefix, const char* key) {
    return fail((prefix.empty() ? "" : prefix + ": ") + "missing field " + squote(key));
  }

  bool parse(const json& root, ContactSet& set) {
    if (!root.is_object())
      return fail("expected a JSON object at the top level, got " + type_of(root));
    if (!only_keys(root, "",
                   {"mass", "gravity", "friction_sides", "com_bounds", "accelerations", "contacts",
                    "name", "comment", "description"})) {
      return false;
    }
    BalanceProblem& p = set.problem;

    if (const json* name = find(root, "name")) {
      if (!name->is_string()) return fail("name: expected a string, got " + type_of(*name));
      set.name = name->get<std::string>();
    }

    const json* mass = find(root, "mass");
    if (mass == nullptr) return missing("", "mass");
    if (!number(*mass, "mass", &p.mass_kg)) return false;
    if (!(p.mass_kg > 0.0)) return fail("mass: must be > 0 (got " + format_number(p.mass_kg) + ")");

    p.gravity_mps2 = Vector3d(0.0, 0.0, kDefaultGravityZ);
    if (const json* g = find(root, "gravity")) {
      if (!nonzero_vec3(*g, "gravity", &p.gravity_mps2)) return false;
    }

    p.friction_sides = kDefaultFrictionSides;
    if (const json* s = find(root, "friction_sides")) {
      if (!friction_sides(*s, &p.friction_sides)) return false;
    }

    Vector3d lo = kDefaultComMin, hi = kDefaultComMax;
    if (const json* b = find(root, "com_bounds")) {
      if (!com_bounds(*b, &lo, &hi)) return false;
    }
    set_com_box(p, lo, hi);

    p.com_accelerations_mps2.clear();
    if (const json* a = find(root, "accelerations")) {
      if (!accelerations(*a, p)) return false;
    } else if (!p.com_accelerations_mps2.push_back(Vector3d::Zero())) {
      return fail("internal error: acceleration capacity");
    }

    const json* contacts = find(root, "contacts");
    if (contacts == nullptr) return missing("", "contacts");
    return parse_contacts(*contacts, set);
  }

 private:
  bool friction_sides(const json& j, int* out) {
    const std::string field = "friction_sides";
    long long v = 0;
    if (j.is_number_unsigned()) {
      v = static_cast<long long>(std::min<std::uint64_t>(j.get<std::uint64_t>(), 1u << 30));
    } else if (j.is_number_integer()) {
      v = std::max<long long>(j.get<std::int64_t>(), -(1LL << 30));
    } else if (j.is_number_float()) {
      const double d = j.get<double>();
      if (!std::isfinite(d) || d != std::floor(d) || std::abs(d) > 1e9) {
        return fail(field + ": expected an integer, got " + format_number(d));
      }
      v = static_cast<long long>(d);
    } else {
      return fail(field + ": expected an integer, got " + type_of(j));
    }
    if (v < kMinFrictionSides || v > kMaxFrictionSides) {
      return fail(field + ": " + std::to_string(v) + " outside " + sides_range_text());
    }
    *out = static_cast<int>(v);
    return true;
  }

  bool com_bounds(const json& j, Vector3d* lo, Vector3d* hi) {
    const std::string field = "com_bounds";
    if (!j.is_object()) {
      return fail(field + ": expected an object {\"min\": [x, y, z], \"max\": [x, y, z]}, got " +
                  type_of(j));
    }
    if (!only_keys(j, field, {"min", "max"})) return false;
    const json* mn = find(j, "min");
    const json* mx = find(j, "max");
    if (mn == nullptr) return missing(field, "min");
    if (mx == nullptr) return missing(field, "max");
    if (!vec3(*mn, field + ".min", lo) || !vec3(*mx, field + ".max", hi)) return false;
    for (int k = 0; k < 3; ++k) {
      if (!((*lo)[k] < (*hi)[k])) {
        const std::string ks = "[" + std::to_string(k) + "]";
        return fail(field + ": min" + ks + " (" + format_number((*lo)[k]) + ") must be < max" + ks +
                    " (" + format_number((*hi)[k]) + ")");
      }
    }
    return true;
  }

  bool accelerations(const json& j, BalanceProblem& p) {
    const std::string field = "accelerations";
    if (!j.is_array()) {
      return fail(field + ": expected an array of [ax, ay, az] arrays, got " + type_of(j));
    }
    if (j.empty()) {
      return fail(field + ": empty (need at least 1; omit the field for [[0, 0, 0]])");
    }
    if (j.size() > static_cast<std::size_t>(kMaxAccelerations)) {
      return fail(field + ": too many accelerations " + capacity_text(j.size(), kMaxAccelerations));
    }
    for (std::size_t k = 0; k < j.size(); ++k) {
      Vector3d a;
      if (!vec3(j[k], field + "[" + std::to_string(k) + "]", &a)) return false;
      if (!p.com_accelerations_mps2.push_back(a))
        return fail("internal error: acceleration capacity");
    }
    return true;
  }

  bool parse_contacts(const json& contacts, ContactSet& set) {
    if (!contacts.is_array()) {
      return fail("contacts: expected an array of contacts, got " + type_of(contacts));
    }
    if (contacts.empty()) return fail("contacts: empty (need at least 1 contact)");
    // Count the points first (a surface counts one point per vertex).
    std::size_t points = 0;
    bool any_surface = false;
    for (const json& c : contacts) {
      const json* surface = c.is_object() ? find(c, "surface") : nullptr;
      if (surface != nullptr && surface->is_array()) {
        points += surface->size();
        any_surface = true;
      } else {
        points += 1;
      }
    }
    if (points > static_cast<std::size_t>(kMaxContactPoints)) {
      return fail("contacts: too many contacts " + capacity_text(points, kMaxContactPoints) +
                  (any_surface ? "; a surface counts one contact per vertex" : ""));
    }
    set.problem.contacts.clear();
    set.contact_names.clear();
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      if (!contact(contacts[i], i, set)) return false;
    }
    return true;
  }

  bool contact(const json& c, std::size_t i, ContactSet& set) {
    const std::string field = "contacts[" + std::to_string(i) + "]";
    if (!c.is_object()) return fail(field + ": expected an object, got " + type_of(c));
    if (!only_keys(
            c, field,
            {"name", "position", "surface", "normal", "friction", "fmin", "fmax", "comment"})) {
      return false;
    }
    std::string name;
    if (const json* n = find(c, "name")) {
      if (!n->is_string()) return fail(field + ".name: expected a string, got " + type_of(*n));
      name = n->get<std::string>();
    }
    const json* position = find(c, "position");
    const json* surface = find(c, "surface");
    if (position != nullptr && surface != nullptr) {
      return fail(field + ": has both 'position' and 'surface' (give one)");
    }
    if (position == nullptr && surface == nullptr) {
      return fail(field + ": missing field 'position' (or 'surface' for a contact polygon)");
    }

    const json* normal_j = find(c, "normal");
    if (normal_j == nullptr) return missing(field, "normal");
    Vector3d normal;
    if (!nonzero_vec3(*normal_j, field + ".normal", &normal)) return false;

    const json* friction_j = find(c, "friction");
    if (friction_j == nullptr) return missing(field, "friction");
    double friction = 0.0;
    if (!number(*friction_j, field + ".friction", &friction)) return false;
    if (friction < 0.0) {
      return fail(field + ".friction: negative (" + format_number(friction) + "); must be >= 0");
    }

    double fmin = 0.0;
    if (const json* f = find(c, "fmin")) {
      if (!number(*f, field + ".fmin", &fmin)) return false;
      if (fmin < 0.0)
        return fail(field + ".fmin: negative (" + format_number(fmin) + "); must be >= 0");
    }
    double fmax = kInfinity;
    if (const json* f = find(c, "fmax")) {
      if (!f->is_null() && !number(*f, field + ".fmax", &fmax)) return false;
    }
    if (fmin > fmax) {
      return fail(field + ".fmin (" + format_number(fmin) + ") > fmax (" + format_number(fmax) +
                  ")");
    }

    BalanceProblem& p = set.problem;
    if (position != nullptr) {
      Vector3d pos;
      if (!vec3(*position, field + ".position", &pos)) return false;
      ContactPoint cp;
      if (!make_contact(pos, normal, friction, fmin, fmax, &cp)) {
        return fail(field + ".normal: cannot be normalised");
      }
      if (!p.contacts.push_back(cp)) {
        return fail("contacts: too many contacts (> compiled capacity " +
                    std::to_string(kMaxContactPoints) + ")");
      }
      set.contact_names.push_back(name.empty() ? "contact_" + std::to_string(i) : name);
      return true;
    }

    const std::string sfield = field + ".surface";
    if (!surface->is_array()) {
      return fail(sfield + ": expected an array of [x, y, z] vertices, got " + type_of(*surface));
    }
    if (surface->empty()) return fail(sfield + ": empty (need at least 1 vertex)");
    std::vector<Vector3d> vertices(surface->size());
    for (std::size_t k = 0; k < surface->size(); ++k) {
      if (!vec3((*surface)[k], sfield + "[" + std::to_string(k) + "]", &vertices[k])) return false;
    }
    if (!add_surface_contact(p, vertices.data(), static_cast<int>(vertices.size()), normal,
                             friction, fmin, fmax)) {
      return fail("contacts: too many contacts (> compiled capacity " +
                  std::to_string(kMaxContactPoints) + ")");
    }
    const std::string base = name.empty() ? "contact_" + std::to_string(i) : name;
    for (std::size_t k = 0; k < vertices.size(); ++k) {
      set.contact_names.push_back(base + "_" + std::to_string(k));
    }
    return true;
  }

  std::string source_;
  std::string message_;
};

// ------------------------------------------------------------------------------------------
// XML

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())) != 0) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())) != 0) s.remove_suffix(1);
  return s;
}

enum class NumberParse { kOk, kNotANumber, kOutOfRange, kNotFinite };

NumberParse parse_double(std::string_view text, double* out) {
  std::string_view s = trim(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return NumberParse::kNotANumber;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) return NumberParse::kOutOfRange;
  if (ec != std::errc() || ptr != s.data() + s.size()) return NumberParse::kNotANumber;
  if (!std::isfinite(v)) return NumberParse::kNotFinite;
  *out = v;
  return NumberParse::kOk;
}

bool parse_int(std::string_view text, long long* out) {
  std::string_view s = trim(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return false;
  *out = v;
  return true;
}

std::string element_name(const tinyxml2::XMLElement* e) { return e->Name(); }

class XmlReader {
 public:
  explicit XmlReader(std::string_view source) : source_(source) {}
  [[nodiscard]] const std::string& message() const { return message_; }

  bool fail(const tinyxml2::XMLElement* at, const std::string& what) {
    message_ =
        source_ + (at != nullptr ? ":" + std::to_string(at->GetLineNum()) : "") + ": " + what;
    return false;
  }

  bool parse(std::string_view text, ContactSet& set) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      message_ = source_ + ":" + std::to_string(doc.ErrorLineNum()) +
                 ": malformed XML: " + (doc.ErrorStr() != nullptr ? doc.ErrorStr() : "parse error");
      return false;
    }
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (root == nullptr) return fail(nullptr, "no root element (expected <data>)");
    if (element_name(root) != "data") {
      return fail(root, "root element is <" + element_name(root) + ">, expected <data>");
    }
    BalanceProblem& p = set.problem;
    p.mass_kg = 1.0;
    p.gravity_mps2 = Vector3d(0.0, 0.0, kDefaultGravityZ);
    p.friction_sides = kDefaultFrictionSides;
    set_com_box(p, kDefaultComMin, kDefaultComMax);
    p.contacts.clear();
    p.com_accelerations_mps2.clear();
    set.contact_names.clear();

    const tinyxml2::XMLElement* robot = nullptr;
    for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string n = element_name(e);
      if (n == "robot") {
        if (robot != nullptr) {
          return fail(e, "second <robot> element (the first is at line " +
                             std::to_string(robot->GetLineNum()) + ")");
        }
        robot = e;
        if (!parse_robot(e, set)) return false;
      } else if (n == "accelerations") {
        if (!parse_accelerations(e, p)) return false;
      } else {
        return fail(e, "unknown element <" + n + "> in <data> (expected <robot>, <accelerations>)");
      }
    }
    if (robot == nullptr) return fail(root, "missing element <robot> in <data>");
    if (p.com_accelerations_mps2.empty() && !p.com_accelerations_mps2.push_back(Vector3d::Zero())) {
      return fail(root, "internal error: acceleration capacity");
    }
    return true;
  }

 private:
  // Strict number in attribute `attr` of e. Returns false (with a message) on a missing
  // attribute when required, or on a bad value; `*present` tells whether it was there.
  bool attr_number(const tinyxml2::XMLElement* e, const char* attr, const std::string& where,
                   bool required, double* out, bool* present = nullptr) {
    const char* text = e->Attribute(attr);
    if (present != nullptr) *present = text != nullptr;
    if (text == nullptr) {
      if (required) return fail(e, where + ": missing attribute " + squote(attr));
      return true;
    }
    return number_text(e, text, where + " " + attr, out);
  }

  bool number_text(const tinyxml2::XMLElement* e, const char* text, const std::string& where,
                   double* out) {
    switch (parse_double(text != nullptr ? text : "", out)) {
      case NumberParse::kOk:
        return true;
      case NumberParse::kNotANumber:
        return fail(e, where + ": " + squote(text != nullptr ? text : "") + " is not a number");
      case NumberParse::kOutOfRange:
        return fail(e, where + ": " + squote(text) + " is out of range");
      case NumberParse::kNotFinite:
        return fail(e, where + ": " + squote(text) + " is not a finite number");
    }
    return fail(e, where + ": bad number");
  }

  // A <matrix row=.. column=..> of <line><v>..</v>...</line> elements, row by row.
  bool matrix(const tinyxml2::XMLElement* m, int rows, int cols, const std::string& where,
              double* values) {
    const char* r = m->Attribute("row");
    const char* c = m->Attribute("column");
    long long n = 0;
    if (r != nullptr && (!parse_int(r, &n) || n != rows)) {
      return fail(m, where + ": row=" + squote(r) + ", expected " + std::to_string(rows));
    }
    if (c != nullptr && (!parse_int(c, &n) || n != cols)) {
      return fail(m, where + ": column=" + squote(c) + ", expected " + std::to_string(cols));
    }
    int row = 0;
    for (const tinyxml2::XMLElement* line = m->FirstChildElement(); line != nullptr;
         line = line->NextSiblingElement()) {
      if (element_name(line) != "line") {
        return fail(line, where + ": unexpected <" + element_name(line) + "> (expected <line>)");
      }
      if (row >= rows) {
        return fail(line, where + ": more than " + std::to_string(rows) + " <line> elements");
      }
      int col = 0;
      for (const tinyxml2::XMLElement* v = line->FirstChildElement(); v != nullptr;
           v = v->NextSiblingElement()) {
        const std::string at = where + " line " + std::to_string(row + 1);
        if (element_name(v) != "v") {
          return fail(v, at + ": unexpected <" + element_name(v) + "> (expected <v>)");
        }
        if (col >= cols) {
          return fail(v, at + ": more than " + std::to_string(cols) + " <v> elements");
        }
        if (!number_text(v, v->GetText(), at + " <v>", &values[row * cols + col])) return false;
        ++col;
      }
      if (col != cols) {
        return fail(line, where + " line " + std::to_string(row + 1) + ": expected " +
                              std::to_string(cols) + " <v>, got " + std::to_string(col));
      }
      ++row;
    }
    if (row != rows) {
      return fail(
          m, where + ": expected " + std::to_string(rows) + " <line>, got " + std::to_string(row));
    }
    return true;
  }

  bool parse_robot(const tinyxml2::XMLElement* robot, ContactSet& set) {
    BalanceProblem& p = set.problem;
    if (const char* n = robot->Attribute("name")) set.name = n;
    int count = 0;
    for (const tinyxml2::XMLElement* e = robot->FirstChildElement("ContactPoint"); e != nullptr;
         e = e->NextSiblingElement("ContactPoint")) {
      ++count;
    }
    if (count == 0) return fail(robot, "robot: no <ContactPoint> (need at least 1 contact)");
    if (count > kMaxContactPoints) {
      return fail(robot, "robot: too many contacts " +
                             capacity_text(static_cast<std::size_t>(count), kMaxContactPoints));
    }
    const tinyxml2::XMLElement* mass = nullptr;
    const tinyxml2::XMLElement* num_feet = nullptr;
    long long n_feet = 0;
    int index = 0;
    for (const tinyxml2::XMLElement* e = robot->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string n = element_name(e);
      if (n == "Mass") {
        if (mass != nullptr) return fail(e, "robot: duplicate <Mass>");
        mass = e;
        if (!attr_number(e, "mass", "Mass", true, &p.mass_kg)) return false;
        if (!(p.mass_kg > 0.0)) {
          return fail(e, "Mass mass: must be > 0 (got " + format_number(p.mass_kg) + ")");
        }
      } else if (n == "NumFeet") {
        if (num_feet != nullptr) return fail(e, "robot: duplicate <NumFeet>");
        num_feet = e;
        const char* t = e->Attribute("n_feet");
        if (t == nullptr) return fail(e, "NumFeet: missing attribute 'n_feet'");
        if (!parse_int(t, &n_feet))
          return fail(e, "NumFeet n_feet: " + squote(t) + " is not an integer");
      } else if (n == "ContactPoint") {
        if (!parse_contact(e, index, set)) return false;
        ++index;
      } else {
        return fail(e, "unknown element <" + n +
                           "> in <robot> (expected <Mass>, <NumFeet>, <ContactPoint>)");
      }
    }
    if (num_feet != nullptr && n_feet != count) {
      return fail(num_feet, "NumFeet n_feet: " + std::to_string(n_feet) + " but there are " +
                                std::to_string(count) + " <ContactPoint> elements");
    }
    return true;
  }

  bool parse_contact(const tinyxml2::XMLElement* cp, int index, ContactSet& set) {
    const char* name_attr = cp->Attribute("name");
    const std::string name = name_attr != nullptr ? name_attr : "contact_" + std::to_string(index);
    const std::string where = "ContactPoint[" + std::to_string(index) + "] " + squote(name);

    const tinyxml2::XMLElement* friction_e = nullptr;
    const tinyxml2::XMLElement* flim_e = nullptr;
    const tinyxml2::XMLElement* position_e = nullptr;
    const tinyxml2::XMLElement* euler_e = nullptr;
    const tinyxml2::XMLElement* rotmat_e = nullptr;
    const tinyxml2::XMLElement* type_e = nullptr;
    double mu = 0.0, fmax = 1000.0, fmin = 0.0;
    double pos[3] = {0, 0, 0};
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();

    auto duplicate = [&](const tinyxml2::XMLElement* e, const tinyxml2::XMLElement* first) {
      return fail(e, where + ": duplicate <" + element_name(e) + "> (first at line " +
                         std::to_string(first->GetLineNum()) + ")");
    };

    for (const tinyxml2::XMLElement* e = cp->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string n = element_name(e);
      if (n == "friction") {
        if (friction_e != nullptr) return duplicate(e, friction_e);
        friction_e = e;
        if (!attr_number(e, "mu", where + ": friction", true, &mu)) return false;
        if (mu < 0.0) {
          return fail(e,
                      where + ": friction mu: negative (" + format_number(mu) + "); must be >= 0");
        }
      } else if (n == "flim") {
        if (flim_e != nullptr) return duplicate(e, flim_e);
        flim_e = e;
        if (!attr_number(e, "fmax", where + ": flim", false, &fmax) ||
            !attr_number(e, "fmin", where + ": flim", false, &fmin)) {
          return false;
        }
      } else if (n == "matrix") {
        const char* mname = e->Attribute("name");
        const std::string m = mname != nullptr ? mname : "";
        if (m == "position") {
          if (position_e != nullptr) return duplicate(e, position_e);
          position_e = e;
          if (!matrix(e, 3, 1, where + ": matrix 'position'", pos)) return false;
        } else if (m == "rotation") {
          if (rotmat_e != nullptr) return duplicate(e, rotmat_e);
          rotmat_e = e;
          double r[9];
          if (!matrix(e, 3, 3, where + ": matrix 'rotation'", r)) return false;
          for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) R(i, j) = r[i * 3 + j];
          }
        } else {
          return fail(
              e, where + ": matrix name=" + squote(m) + " (expected 'position' or 'rotation')");
        }
      } else if (n == "rotation") {
        if (euler_e != nullptr) return duplicate(e, euler_e);
        euler_e = e;
        double phi = 0, theta = 0, psi = 0;
        if (!attr_number(e, "phi", where + ": rotation", true, &phi) ||
            !attr_number(e, "theta", where + ": rotation", true, &theta) ||
            !attr_number(e, "psi", where + ": rotation", true, &psi)) {
          return false;
        }
        // Proper Euler angles X-Z-X: R = Rx(phi) Rz(theta) Rx(psi).
        R = (Eigen::AngleAxisd(phi, Vector3d::UnitX()) *
             Eigen::AngleAxisd(theta, Vector3d::UnitZ()) *
             Eigen::AngleAxisd(psi, Vector3d::UnitX()))
                .toRotationMatrix();
      } else if (n == "contactType") {
        if (type_e != nullptr) return duplicate(e, type_e);
        type_e = e;
        const char* t = e->Attribute("type");
        const std::string type = t != nullptr ? t : "";
        if (type == "constrained") {
          return fail(e, where + ": contactType 'constrained' is not supported (only 'support')");
        }
        if (type != "support") {
          return fail(e, where + ": contactType type=" + squote(type) + " (expected 'support')");
        }
      } else {
        return fail(e, where + ": unknown element <" + n +
                           "> (expected <friction>, <flim>, <matrix>, <rotation>, <contactType>)");
      }
    }
    if (friction_e == nullptr) return fail(cp, where + ": missing element <friction mu=..>");
    if (position_e == nullptr)
      return fail(cp, where + ": missing element <matrix name='position'>");
    if (euler_e == nullptr && rotmat_e == nullptr) {
      return fail(cp, where +
                          ": missing orientation (<rotation phi theta psi> or "
                          "<matrix name='rotation'>)");
    }
    if (euler_e != nullptr && rotmat_e != nullptr) {
      return fail(rotmat_e, where + ": both <rotation> and <matrix name='rotation'> (give one)");
    }
    if (fmin < 0.0) {
      return fail(flim_e,
                  where + ": flim fmin: negative (" + format_number(fmin) + "); must be >= 0");
    }
    if (fmin > fmax) {
      return fail(flim_e, where + ": flim fmin (" + format_number(fmin) + ") > fmax (" +
                              format_number(fmax) + ")");
    }
    if (rotmat_e != nullptr) {
      const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (err > 1e-3) {
        return fail(rotmat_e, where + ": matrix 'rotation' is not a rotation (max |R^T R - I| = " +
                                  format_number(err) + ")");
      }
      if (R.determinant() < 0.0) {
        return fail(rotmat_e,
                    where + ": matrix 'rotation' has a negative determinant (a reflection)");
      }
    }
    // normal = R[:,2], tangent1 = R[:,0], re-orthonormalised (file values are rounded).
    const Vector3d n = R.col(2).normalized();
    Vector3d t = R.col(0) - n * n.dot(R.col(0));
    t.normalize();
    ContactPoint c;
    c.position_m = Vector3d(pos[0], pos[1], pos[2]);
    c.normal = n;
    c.tangent1 = t;
    c.friction = mu;
    c.fmin_N = fmin;
    c.fmax_N = fmax;
    if (!set.problem.contacts.push_back(c)) {
      return fail(cp, "robot: too many contacts (> compiled capacity " +
                          std::to_string(kMaxContactPoints) + ")");
    }
    set.contact_names.push_back(name);
    return true;
  }

  bool parse_accelerations(const tinyxml2::XMLElement* acc, BalanceProblem& p) {
    int count = 0;
    for (const tinyxml2::XMLElement* e = acc->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      ++count;
    }
    if (count == 0) return fail(acc, "accelerations: empty (need at least one <matrix>)");
    const std::size_t total = static_cast<std::size_t>(p.com_accelerations_mps2.size() + count);
    if (total > static_cast<std::size_t>(kMaxAccelerations)) {
      return fail(
          acc, "accelerations: too many accelerations " + capacity_text(total, kMaxAccelerations));
    }
    int k = 0;
    for (const tinyxml2::XMLElement* e = acc->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement(), ++k) {
      const std::string where =
          "accelerations: matrix[" + std::to_string(k) + "]" +
          (e->Attribute("name") != nullptr ? " " + squote(e->Attribute("name")) : "");
      if (element_name(e) != "matrix") {
        return fail(e, "accelerations: unexpected <" + element_name(e) + "> (expected <matrix>)");
      }
      double v[3];
      if (!matrix(e, 3, 1, where, v)) return false;
      // v is the gravito-inertial vector gravity - a: a = gravity - v.
      const Vector3d a = p.gravity_mps2 - Vector3d(v[0], v[1], v[2]);
      if (!p.com_accelerations_mps2.push_back(a)) {
        return fail(e, "accelerations: too many accelerations");
      }
    }
    return true;
  }

  std::string source_;
  std::string message_;
};

IoResult failure(std::string message) { return IoResult{false, std::move(message)}; }

// Final guard: the parsers check each field, check_problem() checks the whole problem.
IoResult finish(ContactSet& parsed, std::string_view source, ContactSet& out) {
  const ProblemCheck check = check_problem(parsed.problem);
  if (!check.ok()) return failure(describe_problem_error(check, parsed, source));
  if (parsed.contact_names.size() != static_cast<std::size_t>(parsed.problem.contacts.size())) {
    return failure(std::string(source) + ": internal error: contact names out of step");
  }
  out = std::move(parsed);
  return IoResult{true, ""};
}

}  // namespace

std::string format_number(double value) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  if (ec != std::errc()) return "?";
  return std::string(buf, ptr);
}

InputFormat detect_format(std::string_view text) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    text.remove_prefix(3);
  }
  text = trim(text);
  if (text.empty()) return InputFormat::kUnknown;
  if (text.front() == '{') return InputFormat::kJson;
  if (text.front() == '<') return InputFormat::kXml;
  return InputFormat::kUnknown;
}

IoResult parse_json_contact_set(std::string_view text, std::string_view source, ContactSet& out) {
  const json root = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) {
    JsonErrorSax sax;
    (void)json::sax_parse(text.begin(), text.end(), &sax);
    // Name the field near the error, unless the text just ended (then "near" means nothing).
    const std::size_t content_end = text.find_last_not_of(" \t\r\n") + 1;
    const std::string key =
        sax.position < content_end ? last_key_before(text, sax.position) : std::string();
    return failure(std::string(source) + ": malformed JSON" +
                   (key.empty() ? "" : " (near field " + squote(key) + ")") + ": " +
                   (sax.what.empty() ? "syntax error" : sax.what));
  }
  JsonReader reader(source);
  ContactSet parsed;
  if (!reader.parse(root, parsed)) return failure(reader.message());
  return finish(parsed, source, out);
}

IoResult parse_xml_contact_set(std::string_view text, std::string_view source, ContactSet& out) {
  XmlReader reader(source);
  ContactSet parsed;
  if (!reader.parse(text, parsed)) return failure(reader.message());
  return finish(parsed, source, out);
}

IoResult parse_contact_set(std::string_view text, std::string_view source, ContactSet& out) {
  switch (detect_format(text)) {
    case InputFormat::kJson:
      return parse_json_contact_set(text, source, out);
    case InputFormat::kXml:
      return parse_xml_contact_set(text, source, out);
    case InputFormat::kUnknown:
      break;
  }
  if (trim(text).empty()) return failure(std::string(source) + ": empty input");
  return failure(std::string(source) +
                 ": unrecognised format: the first non-space character must be '{' (JSON) or "
                 "'<' (stabiliplus XML)");
}

IoResult load_contact_set(const std::string& path, ContactSet& out) {
  std::string text;
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    text = ss.str();
    return parse_contact_set(text, "<stdin>", out);
  }
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) {
    return failure(path + ": cannot open file: " +
                   (ec ? ec.message() : std::string("No such file or directory")));
  }
  if (std::filesystem::is_directory(st))
    return failure(path + ": cannot open file: is a directory");
  errno = 0;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    return failure(path +
                   ": cannot open file: " + (errno != 0 ? std::strerror(errno) : "unknown error"));
  }
  text.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  if (file.bad()) return failure(path + ": read error");
  return parse_contact_set(text, path, out);
}

std::string describe_problem_error(const ProblemCheck& check, const ContactSet& set,
                                   std::string_view source) {
  const BalanceProblem& p = set.problem;
  const std::string src = std::string(source) + ": ";
  const int i = check.index;
  auto contact_field = [&](int k) {
    std::string s = "contacts[" + std::to_string(k) + "]";
    if (k >= 0 && static_cast<std::size_t>(k) < set.contact_names.size()) {
      s += " " + squote(set.contact_names[static_cast<std::size_t>(k)]);
    }
    return s;
  };
  switch (check.error) {
    case ProblemError::kNone:
      return src + "no error";
    case ProblemError::kBadFrictionSides:
      return src + "friction_sides: " + std::to_string(p.friction_sides) + " outside " +
             sides_range_text();
    case ProblemError::kNonPositiveMass:
      return src + "mass: must be > 0 (got " + format_number(p.mass_kg) + ")";
    case ProblemError::kZeroGravity:
      return src + "gravity: zero vector";
    case ProblemError::kNoContacts:
      return src + "contacts: empty (need at least 1 contact)";
    case ProblemError::kTooManyContacts:
      return src + "contacts: too many contacts " +
             capacity_text(static_cast<std::size_t>(p.contacts.size()), kMaxContactPoints);
    case ProblemError::kNoAccelerations:
      return src + "accelerations: empty";
    case ProblemError::kTooManyAccelerations:
      return src + "accelerations: too many accelerations " +
             capacity_text(static_cast<std::size_t>(p.com_accelerations_mps2.size()),
                           kMaxAccelerations);
    case ProblemError::kNoComBounds:
      return src + "com_bounds: empty";
    case ProblemError::kZeroBoundNormal:
      return src + "com_bounds[" + std::to_string(i) + "]: zero normal";
    case ProblemError::kGravityNotVertical:
      return src + "gravity: " + vec_text(p.gravity_mps2) +
             " is not along -z (needed by the static polygon)";
    case ProblemError::kNonFiniteValue: {
      if (i < 0) {
        if (!std::isfinite(p.mass_kg)) return src + "mass: not a finite number";
        return src + "gravity: not finite";
      }
      if (i < p.contacts.size()) {
        const ContactPoint& c = p.contacts[i];
        const bool contact_bad = !c.position_m.allFinite() || !c.normal.allFinite() ||
                                 !c.tangent1.allFinite() || !std::isfinite(c.friction) ||
                                 !std::isfinite(c.fmin_N) || std::isnan(c.fmax_N);
        if (contact_bad) return src + contact_field(i) + ": non-finite value";
      }
      if (i < p.com_accelerations_mps2.size() && !p.com_accelerations_mps2[i].allFinite()) {
        return src + "accelerations[" + std::to_string(i) + "]: not finite";
      }
      return src + "com_bounds[" + std::to_string(i) + "]: not finite";
    }
    case ProblemError::kZeroNormal:
    case ProblemError::kBadTangent:
    case ProblemError::kNegativeFriction:
    case ProblemError::kNegativeFmin:
    case ProblemError::kFminAboveFmax:
      return src + contact_field(i) + ": " + to_string(check.error);
  }
  return src + to_string(check.error);
}

}  // namespace balance::io
