// libFuzzer target: the contact-set readers (balance/tools/contact_set_io) on arbitrary text,
// JSON or stabiliplus XML by content (parse_contact_set). A crash, a sanitizer report, an
// exception escaping the API or a broken property (below) is a failure.
//
// Properties: a failed parse leaves the output unchanged and says why; an accepted contact set
// passes check_problem() and names every contact.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "contact_set_io.hpp"

namespace {

void require(bool condition) {
  if (!condition) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  balance::io::ContactSet set;
  set.name = "unchanged";
  const balance::io::IoResult result = balance::io::parse_contact_set(text, "fuzz", set);
  if (!result.ok) {
    require(!result.message.empty());
    require(set.name == "unchanged" && set.problem.contacts.empty());
    return 0;
  }
  require(balance::check_problem(set.problem).ok());
  require(static_cast<int>(set.contact_names.size()) == set.problem.contacts.size());
  return 0;
}
