// JSON contact sets -> balance::BalanceProblem (format in contact_set_io.hpp). nlohmann::json is
// used without exceptions (parse(..., nullptr, false), types checked before get).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "contact_set_common.hpp"

namespace balance::io {
namespace {

using namespace detail;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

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

}  // namespace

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

}  // namespace balance::io
