// SPDX-License-Identifier: MIT
// libFuzzer harness: CheckpointReader on arbitrary bytes. Half of the inputs get a valid
// end marker and FNV-1a checksum appended, so the parser's record bounds and the typed
// getters are reached, not only the checksum refusal. Every malformed file must end in a
// lesdem::Error; a crash, a sanitizer report or another exception is a bug.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/checkpoint.hpp"

namespace ck = lesdem::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<unsigned char> bytes(data, data + size);
  if (size > 0 && (data[0] & 1)) {  // seal it: end marker + checksum of everything before
    const char end[] = "LESDEMCE";
    bytes.insert(bytes.end(), end, end + 8);
    const std::uint64_t sum = ck::detail::fnv1a64(bytes.data(), bytes.size() - 8);
    unsigned char le[8];
    std::memcpy(le, &sum, 8);
    bytes.insert(bytes.end(), le, le + 8);
  }
  static const std::string path = "/tmp/lesdem_fuzz_checkpoint_" + std::to_string(getpid()) + ".bin";
  {
    std::ofstream os(path, std::ios::binary | std::ios::trunc);
    os.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  try {
    const ck::CheckpointReader r(path);
    for (const auto& e : r.entries()) {
      try {
        switch (e.type) {
          case ck::CheckpointType::float64: (void)r.get_vector<double>(e.name); break;
          case ck::CheckpointType::int64: (void)r.get_vector<std::int64_t>(e.name); break;
          case ck::CheckpointType::uint64: (void)r.get_vector<std::uint64_t>(e.name); break;
          case ck::CheckpointType::int32: (void)r.get_vector<std::int32_t>(e.name); break;
          case ck::CheckpointType::uint8: (void)r.get_vector<std::uint8_t>(e.name); break;
          case ck::CheckpointType::string: (void)r.get_string(e.name); break;
          case ck::CheckpointType::float32: (void)r.get_vector<float>(e.name); break;
          case ck::CheckpointType::scalar_float64: (void)r.get_double(e.name); break;
          case ck::CheckpointType::scalar_int64: (void)r.get_int64(e.name); break;
          case ck::CheckpointType::scalar_uint64: (void)r.get_uint64(e.name); break;
          default: break;
        }
        (void)r.get_double(e.name);  // a type mismatch is refused, not misread
      } catch (const lesdem::Error&) {
      }
    }
  } catch (const lesdem::Error&) {
  }
  return 0;
}
