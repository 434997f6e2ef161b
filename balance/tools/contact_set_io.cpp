// Contact sets -> balance::BalanceProblem: format detection, file reading and the final check
// shared by both readers (contact_set_json.cpp, contact_set_xml.cpp; formats in
// contact_set_io.hpp). Nothing here throws out of the API.
#include "contact_set_io.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <system_error>
#include <utility>

#include "contact_set_common.hpp"

namespace balance::io {
namespace detail {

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

}  // namespace detail

using detail::capacity_text;
using detail::failure;
using detail::sides_range_text;
using detail::squote;
using detail::trim;
using detail::vec_text;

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
