// Structure-of-arrays fields on the staggered grid: one contiguous double array per quantity,
// with the grid's ghost layers. The location (cell centre or a face family) is a tag the
// field carries so boundary and output code know where the values live.
#pragma once
#include "solver/grid.hpp"
#include "solver/huge_pages.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sl {

enum class Where : std::uint8_t { Cell, FaceX, FaceY, FaceZ };

template <class T>
class BasicField {
 public:
  BasicField() = default;
  BasicField(const Grid& g, Where w, std::string name, T init = T{})
      : g_(&g), where_(w), name_(std::move(name)), a_(g.size(), init) {}
  T& operator()(int i, int j, int k) { return a_[g_->idx(i, j, k)]; }
  const T& operator()(int i, int j, int k) const { return a_[g_->idx(i, j, k)]; }
  T& operator[](std::size_t n) { return a_[n]; }
  const T& operator[](std::size_t n) const { return a_[n]; }
  T* data() { return a_.data(); }
  const T* data() const { return a_.data(); }
  std::size_t size() const { return a_.size(); }
  const Grid& grid() const { return *g_; }
  Where where() const { return where_; }
  const std::string& name() const { return name_; }
  // Copy of another field's values (same grid and location), by all threads for big arrays.
  void copy_values(const BasicField& o) {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(a_.size());
    T* p = a_.data();
    const T* q = o.a_.data();
#pragma omp parallel for schedule(static) if (n > 32768)
    for (std::ptrdiff_t c = 0; c < n; ++c) p[c] = q[c];
  }
  // Big arrays are filled by all threads (the per-step resets of labels and scratch).
  void fill(T v) {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(a_.size());
    T* p = a_.data();
#pragma omp parallel for schedule(static) if (n > 32768)
    for (std::ptrdiff_t c = 0; c < n; ++c) p[c] = v;
  }

 private:
  const Grid* g_ = nullptr;
  Where where_ = Where::Cell;
  std::string name_;
  BigVector<T> a_;
};

using Field = BasicField<double>;
using LabelField = BasicField<std::uint8_t>;

}  // namespace sl
