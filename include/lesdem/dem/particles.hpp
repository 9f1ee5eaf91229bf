// SPDX-License-Identifier: MIT
// Particles<Fields...>: structure-of-arrays grain storage. One contiguous column per field
// tag (3-vectors as xyzxyz..., scalars plain), access by tag only, growable, and one
// reordering primitive (permute) that serves both removal and space-filling-curve sorting
// while global ids travel with their grains.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <tuple>
#include <type_traits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lesdem/core/error.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/field.hpp"

namespace lesdem::dem {

namespace detail {
template <class F>
struct Column {
  using value_type = typename F::value_type;
  std::vector<value_type> data;   // components * n values
  std::vector<value_type> spare;  // permute()'s target, swapped with data: a re-sort allocates nothing once grown
};
template <class T, class... Ts>
inline constexpr bool one_of = (std::is_same_v<T, Ts> || ...);
}  // namespace detail

/// Structure-of-arrays store of grains with the given field tags.
/// \tparam Fields field tags (dem::field::...); GlobalId must be among them.
/// Indices are storage indices in [0, size()); they change on permute(). Global ids
/// (field::GlobalId) are assigned by add() from a counter and never change or repeat.
template <class... Fields>
class Particles {
  static_assert((field::FieldTag<Fields> && ...), "lesdem::dem::Particles<Fields...>: every field must be a dem::field tag");
  static_assert(detail::one_of<field::GlobalId, Fields...>, "lesdem::dem::Particles<Fields...>: field::GlobalId is required");

 public:
  using fields = field::list<Fields...>;  ///< the field tags stored
  /// True when the store has field F (usable in if constexpr / requires).
  template <class F>
  static constexpr bool has = fields::template contains<F>;

  std::size_t size() const { return n_; }  ///< grains stored
  bool empty() const { return n_ == 0; }   ///< no grain stored

  /// Reserves room for n grains in every column.
  void reserve(std::size_t n) {
    (std::get<detail::Column<Fields>>(cols_).data.reserve(n * Fields::components), ...);
  }

  /// Appends one grain with every field zero and a fresh global id; returns its index.
  std::size_t add() {
    (std::get<detail::Column<Fields>>(cols_).data.resize((n_ + 1) * Fields::components), ...);
    std::get<detail::Column<field::GlobalId>>(cols_).data[n_] = next_id_++;
    return n_++;
  }

  /// Appends one grain with every field zero, its global id included, without taking an id
  /// from the counter: a copy of a grain numbered elsewhere (another rank's), whose caller
  /// sets its GlobalId.
  std::size_t add_copy() {
    (std::get<detail::Column<Fields>>(cols_).data.resize((n_ + 1) * Fields::components), ...);
    return n_++;
  }
  /// Takes the next global id without storing a grain: a grain that another rank of a
  /// decomposition stores, so that every rank numbers the grains of a scene alike.
  std::uint64_t skip_global_id() { return next_id_++; }

  /// The global id that the next add() will assign.
  std::uint64_t next_global_id() const { return next_id_; }

  /// Appends copies of every grain of `other` (global ids kept, this store's id counter
  /// untouched): another rank's grains stored here as ghosts.
  void append(const Particles& other) {
    (append_column<Fields>(other), ...);
    n_ += other.n_;
  }

  /// Keeps the first n grains (n <= size()), in their order: drops the rest.
  void truncate(std::size_t n) {
    if (n > n_) throw Error("dem::Particles::truncate n", std::to_string(n), "<= size() (" + std::to_string(n_) + ")");
    (std::get<detail::Column<Fields>>(cols_).data.resize(n * Fields::components), ...);
    n_ = n;
  }

  /// Element access: an Eigen::Map<Vec3> for vector fields, a reference for scalars.
  template <class F>
    requires(has<F>)
  decltype(auto) get(std::size_t i) {
    if constexpr (F::components == 3)
      return Eigen::Map<Vec3>(column_data<F>() + 3 * i);
    else
      return (column_data<F>()[i]);
  }
  /// Read-only element access (Eigen::Map<const Vec3> or a value).
  template <class F>
    requires(has<F>)
  decltype(auto) get(std::size_t i) const {
    if constexpr (F::components == 3)
      return Eigen::Map<const Vec3>(column_data<F>() + 3 * i);
    else
      return (column_data<F>()[i]);
  }

  /// Raw contiguous column (components * size() values), for kernels.
  template <class F>
    requires(has<F>)
  typename F::value_type* data() { return column_data<F>(); }
  /// Raw contiguous column, read-only.
  template <class F>
    requires(has<F>)
  const typename F::value_type* data() const { return column_data<F>(); }
  /// The whole column as a span.
  template <class F>
    requires(has<F>)
  std::span<typename F::value_type> column() { return {column_data<F>(), n_ * F::components}; }
  /// The whole column as a read-only span.
  template <class F>
    requires(has<F>)
  std::span<const typename F::value_type> column() const { return {column_data<F>(), n_ * F::components}; }

  /// Reorders and/or drops grains: after the call, grain k is the grain that was at
  /// new_to_old[k]. Entries must be distinct and < size(); grains not listed are removed.
  void permute(std::span<const std::size_t> new_to_old) {
    const std::size_t m = new_to_old.size();
    for (std::size_t k = 0; k < m; ++k)
      if (new_to_old[k] >= n_) throw Error("dem::Particles::permute index", std::to_string(new_to_old[k]), "< size()");
    (permute_column<Fields>(new_to_old), ...);
    n_ = m;
  }

  /// Index of the grain with global id gid, or size() if it is not (or no longer) stored. O(n).
  std::size_t find(std::uint64_t gid) const {
    const auto* id = column_data<field::GlobalId>();
    for (std::size_t i = 0; i < n_; ++i)
      if (id[i] == gid) return i;
    return n_;
  }

  /// Saves / restores every column bit for bit, the count and the id counter.
  template <class Writer>
  void save(Writer& w, const std::string& prefix) const {
    w.put(prefix + "size", static_cast<std::int64_t>(n_));
    w.put(prefix + "next_id", static_cast<std::uint64_t>(next_id_));
    (save_column<Fields>(w, prefix), ...);
  }
  /// Restores what save() wrote under `prefix`.
  template <class Reader>
  void load(const Reader& r, const std::string& prefix) {
    n_ = static_cast<std::size_t>(r.get_int64(prefix + "size"));
    next_id_ = r.get_uint64(prefix + "next_id");
    (load_column<Fields>(r, prefix), ...);
  }

 private:
  // Column types the archive stores natively go as they are; others (uint16 material) widen.
  template <class F, class Writer>
  void save_column(Writer& w, const std::string& prefix) const {
    const auto& v = std::get<detail::Column<F>>(cols_).data;
    using T = typename F::value_type;
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::int64_t>)
      w.put(prefix + std::string(F::label), v);
    else
      w.put(prefix + std::string(F::label), std::vector<std::int64_t>(v.begin(), v.end()));
  }
  template <class F, class Reader>
  void load_column(const Reader& r, const std::string& prefix) {
    auto& v = std::get<detail::Column<F>>(cols_).data;
    using T = typename F::value_type;
    const std::string name = prefix + std::string(F::label);
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::int64_t>) {
      v = r.template get_vector<T>(name);
    } else {
      const auto w = r.template get_vector<std::int64_t>(name);
      v.assign(w.begin(), w.end());
    }
    if (v.size() != n_ * F::components)
      throw Error("checkpoint record " + name + " length", std::to_string(v.size()), std::to_string(n_ * F::components));
  }

  template <class F>
  typename F::value_type* column_data() { return std::get<detail::Column<F>>(cols_).data.data(); }
  template <class F>
  const typename F::value_type* column_data() const { return std::get<detail::Column<F>>(cols_).data.data(); }

  template <class F>
  void append_column(const Particles& other) {
    auto& v = std::get<detail::Column<F>>(cols_).data;
    const auto& o = std::get<detail::Column<F>>(other.cols_).data;
    v.insert(v.end(), o.begin(), o.end());
  }

  template <class F>
  void permute_column(std::span<const std::size_t> new_to_old) {
    auto& col = std::get<detail::Column<F>>(cols_);
    constexpr std::size_t c = F::components;
    col.spare.resize(new_to_old.size() * c);
    const auto* v = col.data.data();
    auto* out = col.spare.data();
    for (std::size_t k = 0; k < new_to_old.size(); ++k)
      for (std::size_t d = 0; d < c; ++d) out[k * c + d] = v[new_to_old[k] * c + d];
    col.data.swap(col.spare);
  }

  std::tuple<detail::Column<Fields>...> cols_;
  std::size_t n_ = 0;
  std::uint64_t next_id_ = 0;
};

}  // namespace lesdem::dem
