// SPDX-License-Identifier: MIT
// PairRows: the pairs one contact pass evaluates, as a view of rows of a half neighbour list:
// the whole list, or a compacted subset of it (the rows and entries sleeping grains leave,
// sleeping.hpp) whose entries keep their list index for the contact histories.
#pragma once
#include <cstddef>
#include <cstdint>

#include "lesdem/dem/neighbor_list.hpp"

namespace lesdem::dem {

/// The pairs a force pass evaluates, as rows of a half list: row r is grain rows[r] (row r
/// is grain r when rows is null), its entries [off[r], off[r + 1]) name neighbour nb[e],
/// periodic image img[e] and list entry entry[e] (its history; e itself when entry is null).
struct PairRows {
  const std::uint32_t* rows = nullptr;   ///< grain of each row (null: identity)
  const std::uint32_t* off = nullptr;    ///< row starts, count + 1 values
  const std::uint32_t* nb = nullptr;     ///< neighbour of each entry
  const std::uint8_t* img = nullptr;     ///< image code of each entry (NeighborList::shifts())
  const std::uint32_t* entry = nullptr;  ///< list entry of each entry (null: identity)
  std::size_t count = 0;                 ///< rows
  std::size_t grain(std::size_t r) const { return rows ? rows[r] : r; }  ///< grain of row r
  /// Every pair of a neighbour list.
  static PairRows all(const NeighborList& list) { return {nullptr, list.offsets(), list.neighbors(), list.images(), nullptr, list.size()}; }
};

}  // namespace lesdem::dem
