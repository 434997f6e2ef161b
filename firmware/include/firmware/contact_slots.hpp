#pragma once
// The four contact slots of the scenarios, the log and the input monitor: the two soles and the
// two palms, in the order of hal::ForceSensor. Feet and hands are numbered 0 right, 1 left (as
// the estimator's kFootCount / kHandCount arrays).
#include <array>
#include <cstddef>
#include <cstdint>

namespace firmware {

inline constexpr int kFootCount = 2;  // 0 right, 1 left (the order of hal::ForceSensor)
inline constexpr int kHandCount = 2;  // 0 right, 1 left
inline constexpr int kContactSlotCount = kFootCount + kHandCount;
enum class ContactSlot : uint8_t { kRightFoot, kLeftFoot, kRightHand, kLeftHand };

// The slot of foot / hand `side` (0 right, 1 left).
[[nodiscard]] constexpr std::size_t foot_slot(int side) { return static_cast<std::size_t>(side); }
[[nodiscard]] constexpr std::size_t hand_slot(int side) {
  return static_cast<std::size_t>(ContactSlot::kRightHand) + static_cast<std::size_t>(side);
}
[[nodiscard]] constexpr bool is_hand_slot(std::size_t slot) {
  return slot >= static_cast<std::size_t>(ContactSlot::kRightHand);
}
// The hand (0 right, 1 left) of a hand slot.
[[nodiscard]] constexpr std::size_t hand_of_slot(std::size_t slot) {
  return slot - static_cast<std::size_t>(ContactSlot::kRightHand);
}

// The slot whose surface frame is `frame` (`surface_frames` in slot order); -1 when none is.
[[nodiscard]] constexpr int slot_of_frame(const std::array<int, kContactSlotCount>& surface_frames,
                                          int frame) {
  for (std::size_t s = 0; s < surface_frames.size(); ++s)
    if (surface_frames[s] == frame) return static_cast<int>(s);
  return -1;
}

}  // namespace firmware
