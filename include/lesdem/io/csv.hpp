// SPDX-License-Identifier: MIT
// CSV tables built in memory and written atomically: profiles, time series, sweeps.
#pragma once
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/atomic_file.hpp"

namespace lesdem::io {

/// A table of doubles with named columns, written as CSV (header line, `%.10g` values).
class CsvTable {
 public:
  /// A table with these column names and no rows.
  explicit CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  /// Appends a row; its length must match the header.
  void add_row(const std::vector<double>& row) {
    if (row.size() != columns_.size())
      throw Error("csv row length", std::to_string(row.size()),
                  "== number of columns (" + std::to_string(columns_.size()) + ")");
    rows_.push_back(row);
  }
  /// Number of rows added.
  std::size_t rows() const { return rows_.size(); }
  /// The rows, in order.
  const std::vector<std::vector<double>>& data() const { return rows_; }
  /// Writes the table to `path` atomically; throws lesdem::Error on I/O failure.
  void write(const std::filesystem::path& path) const {
    write_atomically(path, [&](std::ostream& os) {
      for (std::size_t c = 0; c < columns_.size(); ++c) os << (c ? "," : "") << columns_[c];
      os << '\n';
      char buf[32];
      for (const auto& r : rows_) {
        for (std::size_t c = 0; c < r.size(); ++c) {
          std::snprintf(buf, sizeof buf, "%.10g", r[c]);
          os << (c ? "," : "") << buf;
        }
        os << '\n';
      }
    });
  }

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace lesdem::io
