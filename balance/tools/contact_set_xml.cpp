// stabiliplus-XML contact sets -> balance::BalanceProblem (format in contact_set_io.hpp).
// tinyxml2 never throws.
#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <utility>

#include "contact_set_common.hpp"

namespace balance::io {
namespace {

using namespace detail;  // NOLINT(google-build-using-namespace)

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

  // The children of one <ContactPoint>, as read.
  struct XmlContact {
    const tinyxml2::XMLElement* friction_e = nullptr;
    const tinyxml2::XMLElement* flim_e = nullptr;
    const tinyxml2::XMLElement* position_e = nullptr;
    const tinyxml2::XMLElement* euler_e = nullptr;
    const tinyxml2::XMLElement* rotmat_e = nullptr;
    const tinyxml2::XMLElement* type_e = nullptr;
    double mu = 0.0, fmax = 1000.0, fmin = 0.0;
    double pos[3] = {0, 0, 0};
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  };

  // Reads each child element of cp into c (duplicates and unknown elements are errors).
  bool read_contact_children(const tinyxml2::XMLElement* cp, const std::string& where,
                             XmlContact& c) {
    auto duplicate = [&](const tinyxml2::XMLElement* e, const tinyxml2::XMLElement* first) {
      return fail(e, where + ": duplicate <" + element_name(e) + "> (first at line " +
                         std::to_string(first->GetLineNum()) + ")");
    };

    for (const tinyxml2::XMLElement* e = cp->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string n = element_name(e);
      if (n == "friction") {
        if (c.friction_e != nullptr) return duplicate(e, c.friction_e);
        c.friction_e = e;
        if (!attr_number(e, "mu", where + ": friction", true, &c.mu)) return false;
        if (c.mu < 0.0) {
          return fail(
              e, where + ": friction mu: negative (" + format_number(c.mu) + "); must be >= 0");
        }
      } else if (n == "flim") {
        if (c.flim_e != nullptr) return duplicate(e, c.flim_e);
        c.flim_e = e;
        if (!attr_number(e, "fmax", where + ": flim", false, &c.fmax) ||
            !attr_number(e, "fmin", where + ": flim", false, &c.fmin)) {
          return false;
        }
      } else if (n == "matrix") {
        const char* mname = e->Attribute("name");
        const std::string m = mname != nullptr ? mname : "";
        if (m == "position") {
          if (c.position_e != nullptr) return duplicate(e, c.position_e);
          c.position_e = e;
          if (!matrix(e, 3, 1, where + ": matrix 'position'", c.pos)) return false;
        } else if (m == "rotation") {
          if (c.rotmat_e != nullptr) return duplicate(e, c.rotmat_e);
          c.rotmat_e = e;
          double r[9];
          if (!matrix(e, 3, 3, where + ": matrix 'rotation'", r)) return false;
          for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) c.R(i, j) = r[i * 3 + j];
          }
        } else {
          return fail(
              e, where + ": matrix name=" + squote(m) + " (expected 'position' or 'rotation')");
        }
      } else if (n == "rotation") {
        if (c.euler_e != nullptr) return duplicate(e, c.euler_e);
        c.euler_e = e;
        double phi = 0, theta = 0, psi = 0;
        if (!attr_number(e, "phi", where + ": rotation", true, &phi) ||
            !attr_number(e, "theta", where + ": rotation", true, &theta) ||
            !attr_number(e, "psi", where + ": rotation", true, &psi)) {
          return false;
        }
        // Proper Euler angles X-Z-X: R = Rx(phi) Rz(theta) Rx(psi).
        c.R = (Eigen::AngleAxisd(phi, Vector3d::UnitX()) *
               Eigen::AngleAxisd(theta, Vector3d::UnitZ()) *
               Eigen::AngleAxisd(psi, Vector3d::UnitX()))
                  .toRotationMatrix();
      } else if (n == "contactType") {
        if (c.type_e != nullptr) return duplicate(e, c.type_e);
        c.type_e = e;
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
    return true;
  }

  // The whole contact: required elements present, one orientation, force limits ordered, a
  // rotation matrix that is one.
  bool check_contact(const tinyxml2::XMLElement* cp, const std::string& where,
                     const XmlContact& c) {
    if (c.friction_e == nullptr) return fail(cp, where + ": missing element <friction mu=..>");
    if (c.position_e == nullptr)
      return fail(cp, where + ": missing element <matrix name='position'>");
    if (c.euler_e == nullptr && c.rotmat_e == nullptr) {
      return fail(cp, where +
                          ": missing orientation (<rotation phi theta psi> or "
                          "<matrix name='rotation'>)");
    }
    if (c.euler_e != nullptr && c.rotmat_e != nullptr) {
      return fail(c.rotmat_e, where + ": both <rotation> and <matrix name='rotation'> (give one)");
    }
    if (c.fmin < 0.0) {
      return fail(c.flim_e,
                  where + ": flim fmin: negative (" + format_number(c.fmin) + "); must be >= 0");
    }
    if (c.fmin > c.fmax) {
      return fail(c.flim_e, where + ": flim fmin (" + format_number(c.fmin) + ") > fmax (" +
                                format_number(c.fmax) + ")");
    }
    if (c.rotmat_e != nullptr) {
      const double err =
          (c.R.transpose() * c.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (err > 1e-3) {
        return fail(c.rotmat_e, where +
                                    ": matrix 'rotation' is not a rotation (max |R^T R - I| = " +
                                    format_number(err) + ")");
      }
      if (c.R.determinant() < 0.0) {
        return fail(c.rotmat_e,
                    where + ": matrix 'rotation' has a negative determinant (a reflection)");
      }
    }
    return true;
  }

  bool parse_contact(const tinyxml2::XMLElement* cp, int index, ContactSet& set) {
    const char* name_attr = cp->Attribute("name");
    const std::string name = name_attr != nullptr ? name_attr : "contact_" + std::to_string(index);
    const std::string where = "ContactPoint[" + std::to_string(index) + "] " + squote(name);
    XmlContact c;
    if (!read_contact_children(cp, where, c) || !check_contact(cp, where, c)) return false;
    // normal = R[:,2], tangent1 = R[:,0], re-orthonormalised (file values are rounded).
    const Vector3d n = c.R.col(2).normalized();
    Vector3d t = c.R.col(0) - n * n.dot(c.R.col(0));
    t.normalize();
    ContactPoint point;
    point.position_m = Vector3d(c.pos[0], c.pos[1], c.pos[2]);
    point.normal = n;
    point.tangent1 = t;
    point.friction = c.mu;
    point.fmin_N = c.fmin;
    point.fmax_N = c.fmax;
    if (!set.problem.contacts.push_back(point)) {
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

}  // namespace

IoResult parse_xml_contact_set(std::string_view text, std::string_view source, ContactSet& out) {
  XmlReader reader(source);
  ContactSet parsed;
  if (!reader.parse(text, parsed)) return failure(reader.message());
  return finish(parsed, source, out);
}

}  // namespace balance::io
