#pragma once
// A dense image, row 0 at the top, column 0 at the left (CONVENTIONS.md).
#include <cassert>
#include <vector>

namespace ceilsim {

template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> data;  // row-major, row 0 first

  Image() = default;
  Image(int w, int h, T fill = T{}) : width(w), height(h), data(size_t(w) * size_t(h), fill) {}

  T& at(int u, int row) {
    assert(u >= 0 && u < width && row >= 0 && row < height);
    return data[size_t(row) * size_t(width) + size_t(u)];
  }
  const T& at(int u, int row) const {
    assert(u >= 0 && u < width && row >= 0 && row < height);
    return data[size_t(row) * size_t(width) + size_t(u)];
  }
  bool empty() const { return data.empty(); }
};

using ImageF = Image<float>;

}  // namespace ceilsim
