#pragma once
// Helpers shared by the contact-set readers (contact_set_io.cpp, contact_set_json.cpp,
// contact_set_xml.cpp): defaults, message fragments and the final check. Not a public header.
#include <Eigen/Core>
#include <cctype>
#include <cstddef>
#include <string>
#include <string_view>

#include "contact_set_io.hpp"

namespace balance::io::detail {

using Eigen::Vector3d;

constexpr double kDefaultGravityZ = -9.81;
inline const Vector3d kDefaultComMin(-1.0, -1.0, 0.0);
inline const Vector3d kDefaultComMax(1.0, 1.0, 2.0);

// s in single quotes.
std::string squote(std::string_view s);
// "[x, y, z]" with format_number.
std::string vec_text(const Vector3d& v);
// "(n > compiled capacity c)".
std::string capacity_text(std::size_t n, int capacity);
// "[kMinFrictionSides, kMaxFrictionSides]".
std::string sides_range_text();

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())) != 0) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())) != 0) s.remove_suffix(1);
  return s;
}

inline IoResult failure(std::string message) { return IoResult{false, std::move(message)}; }

// Final guard: the parsers check each field, check_problem() checks the whole problem.
IoResult finish(ContactSet& parsed, std::string_view source, ContactSet& out);

}  // namespace balance::io::detail
