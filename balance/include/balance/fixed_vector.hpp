#pragma once
// A vector with compile-time capacity: storage is inline, push_back never allocates.
// Overflow is reported by the return value, never by an exception.
#include <array>
#include <cstddef>

namespace balance {

template <typename T, int Capacity>
class FixedVector {
 public:
  static constexpr int kCapacity = Capacity;

  [[nodiscard]] bool push_back(const T& value) {
    if (size_ >= Capacity) return false;
    items_[static_cast<std::size_t>(size_++)] = value;
    return true;
  }
  void pop_back() {
    if (size_ > 0) --size_;
  }
  void clear() { size_ = 0; }
  // Removes the item at i, keeping the order of the others (they move down one place);
  // returns false (nothing changed) when i is not an index of an item.
  [[nodiscard]] bool erase(int i) {
    if (i < 0 || i >= size_) return false;
    for (int k = i; k + 1 < size_; ++k)
      items_[static_cast<std::size_t>(k)] = items_[static_cast<std::size_t>(k + 1)];
    --size_;
    return true;
  }
  // Grows or shrinks to n; returns false (size unchanged) when n < 0 or n > capacity.
  [[nodiscard]] bool resize(int n) {
    if (n < 0 || n > Capacity) return false;
    size_ = n;
    return true;
  }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == Capacity; }
  T& operator[](int i) { return items_[static_cast<std::size_t>(i)]; }
  const T& operator[](int i) const { return items_[static_cast<std::size_t>(i)]; }
  T& back() { return items_[static_cast<std::size_t>(size_ - 1)]; }
  const T& back() const { return items_[static_cast<std::size_t>(size_ - 1)]; }
  T* begin() { return items_.data(); }
  T* end() { return items_.data() + size_; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }
  T* data() { return items_.data(); }
  const T* data() const { return items_.data(); }

 private:
  std::array<T, static_cast<std::size_t>(Capacity)> items_{};
  int size_ = 0;
};

}  // namespace balance
