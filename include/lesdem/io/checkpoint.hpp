// SPDX-License-Identifier: MIT
// Binary checkpoint archive for restart: named, typed records (arrays of double / int64 /
// uint64 / int32 / uint8, scalars, strings) with a format version and a trailing FNV-1a 64
// checksum, written atomically. A restart must be bit-identical, so values are stored raw.
#pragma once
#include <bit>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/atomic_file.hpp"

namespace lesdem::io {

// File layout (version 2; all integers little-endian, the only byte order supported):
//   header : "LESDEMCK" (8 bytes) | u32 format version | u32 0x01020304 (byte-order tag)
//            | u64 number of records
//   record : u32 name length | name bytes (UTF-8, no terminator) | u8 element type
//            | 7 zero bytes | u64 element count | u64 payload bytes | payload (raw values)
//   trailer: "LESDEMCE" (8 bytes) | u64 FNV-1a 64 of every byte before the trailer
// Scalars are records of count 1 flagged as scalars (type codes 0x80 | element type), so a
// scalar and a one-element array are distinct and a mismatch is reported.
// Versions: 1 held a fluid's, a DEM's and a coupler's records in separate files stitched
// together by each example; 2 holds whole scenes (CoupledStepper::save: the scene's type
// name, its clock and every part). The byte layout is the same, the record sets are not:
// files of another version are refused by name, never half-restored.

/// Element type of a checkpoint record.
enum class CheckpointType : std::uint8_t {
  float64 = 1,
  int64 = 2,
  uint64 = 3,
  int32 = 4,
  uint8 = 5,
  string = 6,
  float32 = 7,  ///< compact fields (a flow seed), never a restart state
  scalar_float64 = 0x80 | 1,
  scalar_int64 = 0x80 | 2,
  scalar_uint64 = 0x80 | 3,
};

/// Human-readable name of a record type ("double[]", "int64 scalar", "string", ...).
inline std::string_view checkpoint_type_name(CheckpointType t) {
  switch (t) {
    case CheckpointType::float64: return "double[]";
    case CheckpointType::int64: return "int64[]";
    case CheckpointType::uint64: return "uint64[]";
    case CheckpointType::int32: return "int32[]";
    case CheckpointType::uint8: return "uint8[]";
    case CheckpointType::string: return "string";
    case CheckpointType::float32: return "float[]";
    case CheckpointType::scalar_float64: return "double scalar";
    case CheckpointType::scalar_int64: return "int64 scalar";
    case CheckpointType::scalar_uint64: return "uint64 scalar";
  }
  return "unknown";
}

namespace detail {

inline constexpr char checkpoint_magic[8] = {'L', 'E', 'S', 'D', 'E', 'M', 'C', 'K'};
inline constexpr char checkpoint_end_magic[8] = {'L', 'E', 'S', 'D', 'E', 'M', 'C', 'E'};
inline constexpr std::uint32_t checkpoint_version = 2;
inline constexpr std::uint32_t checkpoint_byte_order_tag = 0x01020304u;
inline constexpr std::size_t checkpoint_header_bytes = 8 + 4 + 4 + 8;
inline constexpr std::size_t checkpoint_trailer_bytes = 8 + 8;

static_assert(std::endian::native == std::endian::little,
              "lesdem checkpoints are little-endian; a big-endian port needs byte swapping here");

/// FNV-1a 64-bit hash, continued from `h` (start with fnv1a64_offset).
inline constexpr std::uint64_t fnv1a64_offset = 14695981039346656037ull;
inline std::uint64_t fnv1a64(const unsigned char* p, std::size_t n,
                             std::uint64_t h = fnv1a64_offset) {
  constexpr std::uint64_t prime = 1099511628211ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= prime;
  }
  return h;
}

template <class T>
constexpr CheckpointType checkpoint_array_type() {
  if constexpr (std::is_same_v<T, double>) return CheckpointType::float64;
  else if constexpr (std::is_same_v<T, float>) return CheckpointType::float32;
  else if constexpr (std::is_same_v<T, std::int64_t>) return CheckpointType::int64;
  else if constexpr (std::is_same_v<T, std::uint64_t>) return CheckpointType::uint64;
  else if constexpr (std::is_same_v<T, std::int32_t>) return CheckpointType::int32;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return CheckpointType::uint8;
  else static_assert(sizeof(T) == 0, "checkpoint arrays hold double, float, int64, uint64, int32 or uint8");
}

template <class T>
constexpr CheckpointType checkpoint_scalar_type() {
  if constexpr (std::is_same_v<T, double>) return CheckpointType::scalar_float64;
  else if constexpr (std::is_same_v<T, std::int64_t>) return CheckpointType::scalar_int64;
  else if constexpr (std::is_same_v<T, std::uint64_t>) return CheckpointType::scalar_uint64;
  else static_assert(sizeof(T) == 0, "checkpoint scalars are double, int64 or uint64");
}

}  // namespace detail

/// Builds a checkpoint in memory, then writes it atomically with write().
///
///     lesdem::io::CheckpointWriter w;
///     w.put("time", t);                        // double scalar
///     w.put("step", std::int64_t{n});          // int64 scalar
///     w.put("fluid/u", std::span<const double>(u));
///     w.put("grains/id", ids);                 // std::vector<std::uint64_t>
///     w.put("preset", std::string("reduced"));
///     w.write(dir / "checkpoint.bin");
///
/// Record names are unique within a file (a repeated name throws lesdem::Error).
class CheckpointWriter {
 public:
  /// Array record of double, int64, uint64, int32 or uint8 values (copied now).
  template <class T, std::size_t E>
  void put(std::string_view name, std::span<T, E> values) {
    append_record(name, detail::checkpoint_array_type<std::remove_const_t<T>>(), values.size(),
                  values.data(), values.size_bytes());
  }
  /// Array record from a vector (same element types as the span overload).
  template <class T>
  void put(std::string_view name, const std::vector<T>& values) {
    put(name, std::span<const T>(values));
  }
  /// Scalar records: double, or any integer (signed -> int64, unsigned -> uint64).
  void put(std::string_view name, double v) { put_scalar(name, v); }
  /// Integer scalar record: signed -> int64, unsigned -> uint64 (bool is rejected).
  template <std::integral I>
    requires(!std::is_same_v<I, bool>)
  void put(std::string_view name, I v) {
    if constexpr (std::is_signed_v<I>) put_scalar(name, static_cast<std::int64_t>(v));
    else put_scalar(name, static_cast<std::uint64_t>(v));
  }
  /// String record (any bytes).
  void put(std::string_view name, std::string_view s) {
    append_record(name, CheckpointType::string, s.size(), s.data(), s.size());
  }
  /// String record from a std::string.
  void put(std::string_view name, const std::string& s) { put(name, std::string_view(s)); }
  /// String record from a NUL-terminated string.
  void put(std::string_view name, const char* s) { put(name, std::string_view(s)); }

  /// Number of records put so far.
  std::size_t records() const { return records_; }
  /// Size of the file write() produces, bytes.
  std::size_t bytes() const {
    return detail::checkpoint_header_bytes + body_.size() + detail::checkpoint_trailer_bytes;
  }

  /// Writes the archive atomically (temporary + rename). Throws lesdem::Error on I/O failure.
  void write(const std::filesystem::path& path) const {
    std::vector<unsigned char> head(detail::checkpoint_header_bytes);
    std::memcpy(head.data(), detail::checkpoint_magic, 8);
    std::memcpy(head.data() + 8, &detail::checkpoint_version, 4);
    std::memcpy(head.data() + 12, &detail::checkpoint_byte_order_tag, 4);
    const std::uint64_t nrec = records_;
    std::memcpy(head.data() + 16, &nrec, 8);
    std::uint64_t h = detail::fnv1a64(head.data(), head.size());
    h = detail::fnv1a64(body_.data(), body_.size(), h);
    write_atomically(path, [&](std::ostream& os) {
      os.write(reinterpret_cast<const char*>(head.data()), static_cast<std::streamsize>(head.size()));
      os.write(reinterpret_cast<const char*>(body_.data()), static_cast<std::streamsize>(body_.size()));
      os.write(detail::checkpoint_end_magic, 8);
      os.write(reinterpret_cast<const char*>(&h), 8);
    }, std::ios::out | std::ios::binary);
  }

 private:
  template <class T>
  void put_scalar(std::string_view name, T v) {
    append_record(name, detail::checkpoint_scalar_type<T>(), 1, &v, sizeof(T));
  }
  void append_record(std::string_view name, CheckpointType type, std::uint64_t count,
                     const void* data, std::uint64_t nbytes) {
    if (name.empty() || name.size() > 4096)
      throw Error("checkpoint record name", std::string(name), "1 to 4096 characters");
    for (const auto& n : names_)
      if (n == name) throw Error("checkpoint record name", std::string(name), "a name not used before in this file");
    names_.emplace_back(name);
    const std::uint32_t len = static_cast<std::uint32_t>(name.size());
    const std::size_t at = body_.size();
    body_.resize(at + 4 + name.size() + 8 + 8 + 8 + nbytes);
    unsigned char* p = body_.data() + at;
    std::memcpy(p, &len, 4);
    p += 4;
    std::memcpy(p, name.data(), name.size());
    p += name.size();
    const unsigned char pad[8] = {static_cast<unsigned char>(type), 0, 0, 0, 0, 0, 0, 0};
    std::memcpy(p, pad, 8);
    p += 8;
    std::memcpy(p, &count, 8);
    p += 8;
    std::memcpy(p, &nbytes, 8);
    p += 8;
    if (nbytes) std::memcpy(p, data, nbytes);
    ++records_;
  }

  std::vector<unsigned char> body_;
  std::vector<std::string> names_;
  std::size_t records_ = 0;
};

/// Reads and verifies a checkpoint (magic, version, byte order, checksum, record bounds)
/// on construction; then typed lookups by name. Every failure throws lesdem::Error naming
/// the file, the record and what was expected.
class CheckpointReader {
 public:
  /// One record's directory entry.
  struct Entry {
    std::string name;       ///< record name
    CheckpointType type;    ///< element type of the payload
    std::uint64_t count;    ///< number of elements (1 for a scalar, bytes for a string)
    std::size_t offset;  ///< payload offset in the file, bytes
    std::uint64_t bytes;    ///< payload size, bytes
  };

  /// Reads and verifies the file at `path`; throws lesdem::Error if it is missing or corrupt.
  explicit CheckpointReader(const std::filesystem::path& path) : path_(path.string()) {
    std::ifstream is(path, std::ios::binary);
    if (!is) fail("cannot be opened", "an existing, readable checkpoint file");
    is.seekg(0, std::ios::end);
    const std::streamoff size = is.tellg();
    is.seekg(0, std::ios::beg);
    if (size < 0) fail("cannot be read", "a readable checkpoint file");
    data_.resize(static_cast<std::size_t>(size));
    if (size > 0 && !is.read(reinterpret_cast<char*>(data_.data()), size))
      fail("could not be read completely", "a readable checkpoint file");
    parse();
  }

  /// Path of the file read.
  const std::string& path() const { return path_; }
  /// Format version stored in the file header.
  std::uint32_t version() const { return version_; }
  /// Every record, in file order.
  const std::vector<Entry>& entries() const { return entries_; }
  /// True when a record `name` exists.
  bool contains(std::string_view name) const { return find(name) != nullptr; }

  /// Entry of a record; throws lesdem::Error (listing the records present) when missing.
  const Entry& entry(std::string_view name) const {
    if (const Entry* e = find(name)) return *e;
    std::string have;
    for (const auto& e : entries_) {
      if (have.size() > 400) { have += ", ..."; break; }
      have += (have.empty() ? "" : ", ") + e.name;
    }
    throw Error("checkpoint record '" + std::string(name) + "' in " + path_, "(missing)",
                "a record of that name; the file holds: " + (have.empty() ? "(none)" : have));
  }

  /// Array record as a vector (T: double, int64, uint64, int32, uint8).
  template <class T>
  std::vector<T> get_vector(std::string_view name) const {
    const Entry& e = typed(name, detail::checkpoint_array_type<T>());
    std::vector<T> v(static_cast<std::size_t>(e.count));
    if (e.bytes) std::memcpy(v.data(), data_.data() + e.offset, e.bytes);
    return v;
  }
  /// Array record into caller storage whose size must equal the stored count exactly.
  template <class T>
  void read_into(std::string_view name, std::span<T> out) const {
    const Entry& e = typed(name, detail::checkpoint_array_type<std::remove_const_t<T>>());
    if (e.count != out.size())
      throw Error("checkpoint record '" + std::string(name) + "' in " + path_,
                  std::to_string(e.count) + " elements",
                  std::to_string(out.size()) + " elements (the size of the state being restored)");
    if (e.bytes) std::memcpy(out.data(), data_.data() + e.offset, e.bytes);
  }
  /// Double scalar record; throws lesdem::Error when missing or of another type.
  double get_double(std::string_view name) const { return scalar<double>(name); }
  /// int64 scalar record; throws lesdem::Error when missing or of another type.
  std::int64_t get_int64(std::string_view name) const { return scalar<std::int64_t>(name); }
  /// uint64 scalar record; throws lesdem::Error when missing or of another type.
  std::uint64_t get_uint64(std::string_view name) const { return scalar<std::uint64_t>(name); }
  /// String record; throws lesdem::Error when missing or of another type.
  std::string get_string(std::string_view name) const {
    const Entry& e = typed(name, CheckpointType::string);
    return std::string(reinterpret_cast<const char*>(data_.data() + e.offset), e.bytes);
  }
  /// Throws unless the string record `name` equals `expected` (e.g. a scene signature).
  void expect_string(std::string_view name, std::string_view expected) const {
    const std::string got = get_string(name);
    if (got != expected)
      throw Error("checkpoint record '" + std::string(name) + "' in " + path_, got,
                  std::string(expected) + " (this checkpoint was written by another configuration)");
  }

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& accepted) const {
    throw Error("checkpoint file " + path_, what, accepted);
  }

  const Entry* find(std::string_view name) const {
    for (const auto& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }
  const Entry& typed(std::string_view name, CheckpointType want) const {
    const Entry& e = entry(name);
    if (e.type != want)
      throw Error("checkpoint record '" + std::string(name) + "' in " + path_,
                  "type " + std::string(checkpoint_type_name(e.type)),
                  "type " + std::string(checkpoint_type_name(want)));
    return e;
  }
  template <class T>
  T scalar(std::string_view name) const {
    const Entry& e = typed(name, detail::checkpoint_scalar_type<T>());
    T v;
    std::memcpy(&v, data_.data() + e.offset, sizeof(T));
    return v;
  }

  template <class T>
  T load(std::size_t at) const {
    T v;
    std::memcpy(&v, data_.data() + at, sizeof(T));
    return v;
  }

  static std::size_t element_size(CheckpointType t) {
    switch (t) {
      case CheckpointType::float64:
      case CheckpointType::int64:
      case CheckpointType::uint64:
      case CheckpointType::scalar_float64:
      case CheckpointType::scalar_int64:
      case CheckpointType::scalar_uint64: return 8;
      case CheckpointType::int32:
      case CheckpointType::float32: return 4;
      case CheckpointType::uint8:
      case CheckpointType::string: return 1;
    }
    return 0;
  }

  void parse() {
    const std::size_t n = data_.size();
    constexpr std::size_t hb = detail::checkpoint_header_bytes, tb = detail::checkpoint_trailer_bytes;
    if (n < 8 || std::memcmp(data_.data(), detail::checkpoint_magic, 8) != 0)
      fail(n < 8 ? "is empty or shorter than its magic number" : "does not start with LESDEMCK",
           "a lesdem checkpoint (magic LESDEMCK)");
    if (n < hb + tb) fail("is truncated (" + std::to_string(n) + " bytes)", "a complete checkpoint");
    version_ = load<std::uint32_t>(8);
    if (load<std::uint32_t>(12) != detail::checkpoint_byte_order_tag)
      fail("has a foreign byte order or a corrupt header", "a little-endian lesdem checkpoint");
    if (version_ != detail::checkpoint_version)
      fail("has format version " + std::to_string(version_) +
               (version_ < detail::checkpoint_version ? " (written by an older lesdem: its state cannot be restored, rerun)" : ""),
           "format version " + std::to_string(detail::checkpoint_version));
    if (std::memcmp(data_.data() + n - tb, detail::checkpoint_end_magic, 8) != 0)
      fail("is truncated or corrupt (no end marker LESDEMCE)", "a complete checkpoint");
    const std::uint64_t stored = load<std::uint64_t>(n - 8);
    const std::uint64_t computed = detail::fnv1a64(data_.data(), n - tb);
    if (stored != computed)
      fail("is corrupt (FNV-1a checksum mismatch)", "a checkpoint whose checksum matches its content");
    // The checksum matched; the bounds checks below guard against a writer bug or a
    // deliberately forged file, never against ordinary corruption.
    const std::uint64_t nrec = load<std::uint64_t>(16);
    std::size_t at = hb;
    const std::size_t end = n - tb;
    auto need = [&](std::size_t bytes, const std::string& what) {
      if (bytes > end - at) fail("is malformed (" + what + " runs past the end)", "a well-formed checkpoint");
    };
    for (std::uint64_t r = 0; r < nrec; ++r) {
      need(4, "record " + std::to_string(r) + " name length");
      const std::uint32_t len = load<std::uint32_t>(at);
      at += 4;
      need(len, "record " + std::to_string(r) + " name");
      Entry e;
      e.name.assign(reinterpret_cast<const char*>(data_.data() + at), len);
      at += len;
      need(24, "record '" + e.name + "' header");
      e.type = static_cast<CheckpointType>(data_[at]);
      at += 8;
      e.count = load<std::uint64_t>(at);
      at += 8;
      e.bytes = load<std::uint64_t>(at);
      at += 8;
      const std::size_t es = element_size(e.type);
      // bytes / es, not count * es: a forged count of 2^61 + 1 doubles wraps to 8 bytes.
      if (es == 0 || e.bytes % es != 0 || e.bytes / es != e.count || (e.type >= CheckpointType::scalar_float64 && e.count != 1))
        fail("is malformed (record '" + e.name + "' has an unknown type or inconsistent size)",
             "a well-formed checkpoint");
      need(static_cast<std::size_t>(e.bytes), "record '" + e.name + "' payload");
      e.offset = at;
      at += static_cast<std::size_t>(e.bytes);
      entries_.push_back(std::move(e));
    }
    if (at != end) fail("is malformed (bytes after the last record)", "a well-formed checkpoint");
  }

  std::string path_;
  std::vector<unsigned char> data_;
  std::vector<Entry> entries_;
  std::uint32_t version_ = 0;
};

/// Writes `part` (anything with save(Writer&): a fluid, a DEM system, a whole
/// CoupledStepper) to a checkpoint file of its own, atomically.
template <class Part>
void save_checkpoint(const std::filesystem::path& path, const Part& part) {
  CheckpointWriter w;
  part.save(w);
  w.write(path);
}
/// Restores `part` from a file written by save_checkpoint (throws lesdem::Error naming the
/// file for a missing, damaged or foreign one).
template <class Part>
void load_checkpoint(const std::filesystem::path& path, Part& part) {
  const CheckpointReader r(path);
  part.load(r);
}

}  // namespace lesdem::io
