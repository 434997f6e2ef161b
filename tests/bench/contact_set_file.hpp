#pragma once
// A compact binary file of balance problems (the contact sets a run submitted to the region
// computation), written by record_contact_sets and read by paper_table1 / paper_linearization.
// Tool code (allocates; failures are return values).
//
// Layout, little-endian, every number a double unless said otherwise:
//   "BALCS001" (8 bytes), u32 set count, then per set:
//     u32 tick (the control tick it was built at), u8 flags
//     flags & 1: header as the previous set, else: mass, gravity[3], i32 friction sides,
//                u8 acceleration count, accelerations[3 each], u8 bound count, (normal[3],
//                offset) each
//     u8 contact count, then per contact: u8 same (1: contact i of the previous set, nothing
//     follows), else position[3], normal[3], tangent1[3], friction, fmin, fmax
// Values are stored exactly (a read gives back the problem bit for bit).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "balance/problem.hpp"

namespace bench {

struct RecordedSet {
  std::uint32_t tick = 0;
  balance::BalanceProblem problem;
};

namespace detail {

inline bool same_contact(const balance::ContactPoint& a, const balance::ContactPoint& b) {
  return a.position_m == b.position_m && a.normal == b.normal && a.tangent1 == b.tangent1 &&
         a.friction == b.friction && a.fmin_N == b.fmin_N && a.fmax_N == b.fmax_N;
}

inline bool same_header(const balance::BalanceProblem& a, const balance::BalanceProblem& b) {
  if (a.mass_kg != b.mass_kg || a.gravity_mps2 != b.gravity_mps2 ||
      a.friction_sides != b.friction_sides ||
      a.com_accelerations_mps2.size() != b.com_accelerations_mps2.size() ||
      a.com_bounds.size() != b.com_bounds.size())
    return false;
  for (int k = 0; k < a.com_accelerations_mps2.size(); ++k)
    if (a.com_accelerations_mps2[k] != b.com_accelerations_mps2[k]) return false;
  for (int k = 0; k < a.com_bounds.size(); ++k)
    if (a.com_bounds[k].normal != b.com_bounds[k].normal ||
        a.com_bounds[k].offset != b.com_bounds[k].offset)
      return false;
  return true;
}

struct Writer {
  std::vector<unsigned char> bytes;
  template <class T>
  void put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bytes.insert(bytes.end(), b, b + sizeof(T));
  }
  void put3(const Eigen::Vector3d& v) {
    for (int a = 0; a < 3; ++a) put(v[a]);
  }
};

struct Reader {
  const std::vector<unsigned char>& bytes;
  std::size_t at = 0;
  bool ok = true;
  template <class T>
  T get() {
    T v{};
    if (at + sizeof(T) > bytes.size()) {
      ok = false;
      return v;
    }
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  Eigen::Vector3d get3() {
    Eigen::Vector3d v;
    for (int a = 0; a < 3; ++a) v[a] = get<double>();
    return v;
  }
};

}  // namespace detail

inline constexpr char kContactSetMagic[9] = "BALCS001";

// True on success; the message says what failed otherwise.
inline bool write_contact_sets(const std::string& path, const std::vector<RecordedSet>& sets,
                               std::string* message) {
  detail::Writer w;
  w.bytes.assign(kContactSetMagic, kContactSetMagic + 8);
  w.put(static_cast<std::uint32_t>(sets.size()));
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const balance::BalanceProblem& p = sets[s].problem;
    const balance::BalanceProblem* prev = s > 0 ? &sets[s - 1].problem : nullptr;
    w.put(sets[s].tick);
    const bool same = prev != nullptr && detail::same_header(p, *prev);
    w.put(static_cast<std::uint8_t>(same ? 1 : 0));
    if (!same) {
      w.put(p.mass_kg);
      w.put3(p.gravity_mps2);
      w.put(static_cast<std::int32_t>(p.friction_sides));
      w.put(static_cast<std::uint8_t>(p.com_accelerations_mps2.size()));
      for (const Eigen::Vector3d& a : p.com_accelerations_mps2) w.put3(a);
      w.put(static_cast<std::uint8_t>(p.com_bounds.size()));
      for (const balance::Halfspace3& h : p.com_bounds) {
        w.put3(h.normal);
        w.put(h.offset);
      }
    }
    w.put(static_cast<std::uint8_t>(p.contacts.size()));
    for (int c = 0; c < p.contacts.size(); ++c) {
      const balance::ContactPoint& k = p.contacts[c];
      const bool same_k = prev != nullptr && c < prev->contacts.size() &&
                          detail::same_contact(k, prev->contacts[c]);
      w.put(static_cast<std::uint8_t>(same_k ? 1 : 0));
      if (same_k) continue;
      w.put3(k.position_m);
      w.put3(k.normal);
      w.put3(k.tangent1);
      w.put(k.friction);
      w.put(k.fmin_N);
      w.put(k.fmax_N);
    }
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    *message = path + ": cannot open for writing";
    return false;
  }
  const bool ok = std::fwrite(w.bytes.data(), 1, w.bytes.size(), f) == w.bytes.size();
  if (std::fclose(f) != 0 || !ok) {
    *message = path + ": write failed";
    return false;
  }
  return true;
}

inline bool read_contact_sets(const std::string& path, std::vector<RecordedSet>* sets,
                              std::string* message) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    *message = path + ": cannot open";
    return false;
  }
  std::vector<unsigned char> bytes;
  unsigned char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;)
    bytes.insert(bytes.end(), buf, buf + n);
  std::fclose(f);
  if (bytes.size() < 12 || std::memcmp(bytes.data(), kContactSetMagic, 8) != 0) {
    *message = path + ": not a contact-set file (magic " + kContactSetMagic + ")";
    return false;
  }
  detail::Reader r{bytes, 8};
  const auto count = r.get<std::uint32_t>();
  sets->clear();
  for (std::uint32_t s = 0; s < count && r.ok; ++s) {
    RecordedSet rs;
    if (s > 0) rs.problem = (*sets)[s - 1].problem;
    balance::BalanceProblem& p = rs.problem;
    rs.tick = r.get<std::uint32_t>();
    const auto flags = r.get<std::uint8_t>();
    if ((flags & 1) == 0 || s == 0) {
      p.mass_kg = r.get<double>();
      p.gravity_mps2 = r.get3();
      p.friction_sides = r.get<std::int32_t>();
      const int na = r.get<std::uint8_t>();
      p.com_accelerations_mps2.clear();
      for (int k = 0; k < na && r.ok; ++k)
        r.ok = r.ok && p.com_accelerations_mps2.push_back(r.get3());
      const int nb = r.get<std::uint8_t>();
      p.com_bounds.clear();
      for (int k = 0; k < nb && r.ok; ++k) {
        balance::Halfspace3 h;
        h.normal = r.get3();
        h.offset = r.get<double>();
        r.ok = r.ok && p.com_bounds.push_back(h);
      }
    }
    const int nc = r.get<std::uint8_t>();
    const balance::BalanceProblem previous = p;
    p.contacts.clear();
    for (int c = 0; c < nc && r.ok; ++c) {
      balance::ContactPoint k;
      if (r.get<std::uint8_t>() == 1) {
        if (s == 0 || c >= previous.contacts.size()) {
          r.ok = false;
          break;
        }
        k = previous.contacts[c];
      } else {
        k.position_m = r.get3();
        k.normal = r.get3();
        k.tangent1 = r.get3();
        k.friction = r.get<double>();
        k.fmin_N = r.get<double>();
        k.fmax_N = r.get<double>();
      }
      r.ok = r.ok && p.contacts.push_back(k);
    }
    sets->push_back(rs);
  }
  if (!r.ok || r.at != bytes.size()) {
    *message = path + ": truncated or corrupt at byte " + std::to_string(r.at);
    return false;
  }
  return true;
}

}  // namespace bench
