// Index boxes and the fields stored on them (the data layer of the MAC-grid solver).
// A Box is a range of integer indices per axis, [lo, lo + n), stored x fastest; its index()
// takes coordinates relative to lo, so a field of the whole grid (lo = 0) and a part of it (a
// process's share with halo layers, later) use the same kernels. A BoxField owns the storage
// of one value per index of its box.
#ifndef CFDDEM_FLOW_BOX_H
#define CFDDEM_FLOW_BOX_H

#include <array>
#include <cassert>
#include <cstddef>
#include <vector>

namespace cfddem {
namespace flow {

struct Box {
  std::array<int, 3> lo{0, 0, 0};    // global index of the first entry per axis
  std::array<int, 3> n{1, 1, 1};     // entries per axis
  std::size_t size() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  // Linear index of the entry (i, j, k) counted from lo.
  std::size_t index(int i, int j, int k) const
  {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n[0]) * (j + static_cast<std::size_t>(n[1]) * k);
  }
  // Index stride along axis b.
  std::size_t stride(int b) const
  {
    return b == 0 ? 1 : (b == 1 ? static_cast<std::size_t>(n[0]) : static_cast<std::size_t>(n[0]) * n[1]);
  }
};

// Calls fn(i, j, k, index) for every entry of a box (coordinates from lo), in index order.
template <class Fn> void for_each_index(const Box &b, Fn fn)
{
  std::size_t f = 0;
  for (int k = 0; k < b.n[2]; ++k)
    for (int j = 0; j < b.n[1]; ++j)
      for (int i = 0; i < b.n[0]; ++i, ++f) fn(i, j, k, f);
}

// One value per entry of a box, owned. The values are a std::vector, which the kernels and the
// public accessors of Coupler take as they are (values(), or the conversion where a
// std::vector is expected); assigning a std::vector keeps the box and must match its size.
template <class T> class BoxField {
 public:
  BoxField() = default;
  explicit BoxField(const Box &box, T value = T()) : box_(box), v_(box.size(), value) {}
  BoxField &operator=(const std::vector<T> &values)
  {
    assert(values.size() == box_.size());
    v_ = values;
    return *this;
  }
  // Re-lays the field on box, every value set to value.
  void reset(const Box &box, T value = T())
  {
    box_ = box;
    v_.assign(box.size(), value);
  }
  const Box &box() const { return box_; }
  std::size_t size() const { return v_.size(); }
  T &operator[](std::size_t i) { return v_[i]; }
  const T &operator[](std::size_t i) const { return v_[i]; }
  T *data() { return v_.data(); }
  const T *data() const { return v_.data(); }
  std::vector<T> &values() { return v_; }
  const std::vector<T> &values() const { return v_; }
  operator std::vector<T> &() { return v_; }
  operator const std::vector<T> &() const { return v_; }
  typename std::vector<T>::iterator begin() { return v_.begin(); }
  typename std::vector<T>::iterator end() { return v_.end(); }
  typename std::vector<T>::const_iterator begin() const { return v_.begin(); }
  typename std::vector<T>::const_iterator end() const { return v_.end(); }

 private:
  Box box_;
  std::vector<T> v_;
};

}    // namespace flow
}    // namespace cfddem

#endif
