// SPDX-License-Identifier: MIT
// libFuzzer harness: the DNS reference readers (examples/common/channel_dns.hpp) on arbitrary
// text as both profile files: a malformed table must give an empty profile, never a read past
// a row's end.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "channel_dns.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = "/tmp/lesdem_fuzz_dns_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  // The first byte splits the input between the means file and the Reynolds-stress file.
  const std::size_t cut = size ? std::min<std::size_t>(size, 1 + data[0] * size / 256) : 0;
  auto write = [&](const char* name, std::size_t from, std::size_t to) {
    std::ofstream os(dir / name, std::ios::binary | std::ios::trunc);
    os.write(reinterpret_cast<const char*>(data + from), static_cast<std::streamsize>(to - from));
  };
  write("chan180.means", std::min<std::size_t>(1, size), cut);
  write("chan180.reystress", cut, size);
  const auto d = lesdem::examples::load_channel_dns(dir, 180.0);
  volatile double s = 0;
  for (std::size_t i = 0; i < d.yp.size(); ++i) s = s + d.yp[i] + d.up[i] + d.uu[i] + d.vv[i] + d.ww[i] + d.uv[i];
  return 0;
}
