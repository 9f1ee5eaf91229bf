// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <sstream>

#include "lesdem/io/atomic_file.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/command_line.hpp"
#include "lesdem/io/csv.hpp"
#include "lesdem/io/json.hpp"
#include "channel_dns.hpp"

namespace fs = std::filesystem;

static std::string slurp(const fs::path& p) {
  std::ifstream is(p);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

TEST_CASE("atomic write leaves either the old file or the complete new one", "[io]") {
  const fs::path dir = fs::temp_directory_path() / "lesdem_test_io";
  fs::remove_all(dir);
  const fs::path f = dir / "sub" / "a.txt";
  lesdem::io::write_text_atomically(f, "first");
  CHECK(slurp(f) == "first");
  // A writer that throws midway must leave the previous content intact and no temp file.
  CHECK_THROWS(lesdem::io::write_atomically(f, [](std::ostream& os) {
    os << "half";
    throw std::runtime_error("disk on fire");
  }));
  CHECK(slurp(f) == "first");
  lesdem::io::write_text_atomically(f, "second");
  CHECK(slurp(f) == "second");
  std::size_t files = 0;
  for (auto& e : fs::directory_iterator(dir / "sub")) files += e.is_regular_file();
  CHECK(files == 1);  // no orphan temporary from the throwing writer
  fs::remove_all(dir);
}

TEST_CASE("JSON and CSV writers produce parseable output", "[io]") {
  lesdem::io::JsonObject j;
  j.set("preset", "smoke").set("cells", 64).set("nan", std::nan(""));
  j.set("list", std::vector<double>{1.0, 2.5}).set("ok", true);
  const std::string s = j.str();
  CHECK(s.find("\"preset\": \"smoke\"") != std::string::npos);
  CHECK(s.find("\"nan\": null") != std::string::npos);
  CHECK(s.find("[1, 2.5]") != std::string::npos);
  lesdem::io::CsvTable t({"y", "u"});
  t.add_row({0.5, 1.25});
  CHECK_THROWS_AS(t.add_row({1.0}), lesdem::Error);
}

TEST_CASE("command line parses the common options and rejects unknown keys", "[io]") {
  const char* argv[] = {"prog", "--preset", "smoke", "--threads", "2", "--set", "dt=1e-4",
                        "--set", "name=abc", "--quiet"};
  lesdem::io::CommandLine cl(10, argv, "default", "out");
  CHECK(cl.preset() == "smoke");
  CHECK(cl.threads() == 2);
  CHECK(cl.quiet());
  CHECK(cl.get("dt", 1.0) == 1e-4);
  CHECK(cl.get("other", 3.0) == 3.0);
  CHECK_THROWS_AS(cl.check_all_used(), lesdem::Error);  // "name" never read
  CHECK(cl.get_string("name", "") == "abc");
  CHECK_NOTHROW(cl.check_all_used());
  const char* bad[] = {"prog", "--threads", "zero"};
  CHECK_THROWS_WITH(lesdem::io::CommandLine(3, bad, "a", "b"), Catch::Contains("--threads"));
  const char* bad2[] = {"prog", "--frobnicate"};
  CHECK_THROWS_AS(lesdem::io::CommandLine(2, bad2, "a", "b"), lesdem::Error);
}

TEST_CASE("command line integers are parsed whole and range-checked before narrowing", "[io]") {
  const char* argv[] = {"prog", "--set", "grains=-5", "--set", "big=99999999999", "--set", "n=+12", "--set", "frac=3.5",
                        "--set", "trail=12x", "--set", "d=nan", "--set", "dt=0", "--set", "t=inf", "--set", "v=-2.5"};
  lesdem::io::CommandLine cl(19, argv, "default", "out");
  // the full value is parsed: 99999999999 does not fit an int and is refused, not narrowed
  CHECK_THROWS_WITH(cl.get_int("big", 1), Catch::Contains("invalid big = 99999999999") &&
                                              Catch::Contains("[-2147483648, 2147483647]"));
  CHECK(cl.get_int("big", 1LL) == 99999999999LL);
  CHECK_THROWS_WITH(cl.get_int("big", 1LL, 0, 1000000), Catch::Contains("[0, 1000000]"));
  // a count: the range given by the caller
  CHECK_THROWS_WITH(cl.get_int("grains", 0, 0, 1000), Catch::Contains("invalid grains = -5 (accepted: an integer in [0, 1000])"));
  CHECK(cl.get_int("grains", 0) == -5);
  CHECK_THROWS_AS(cl.get_int("grains", std::size_t{1}), lesdem::Error);  // no wrap-around to 2^64 - 5
  CHECK(cl.get_int("n", 0) == 12);
  CHECK_THROWS_AS(cl.get_int("frac", 0), lesdem::Error);
  CHECK_THROWS_AS(cl.get_int("trail", 0), lesdem::Error);
  CHECK_THROWS_WITH(cl.get_int("absent", 7, 1, 5), Catch::Contains("7 (default)"));  // the fallback is checked too
  CHECK(cl.get_int("absent", 3, 1, 5) == 3);
  // numbers: NaN is never a parameter; the ranged getters name the key, the value and the range
  CHECK_THROWS_WITH(cl.get("d", 1.0), Catch::Contains("invalid d = nan (accepted: a number)"));
  CHECK_THROWS_WITH(cl.get_positive("dt", 1.0), Catch::Contains("invalid dt = 0 (accepted: > 0, finite)"));
  CHECK(cl.get_non_negative("dt", 1.0) == 0.0);
  CHECK(cl.get("t", 1.0) == HUGE_VAL);
  CHECK_THROWS_WITH(cl.get_non_negative("t", 1.0), Catch::Contains("invalid t = inf"));
  CHECK_THROWS_WITH(cl.get_finite("t", 1.0), Catch::Contains("a finite number"));
  CHECK(cl.get_finite("v", 1.0) == -2.5);
  CHECK_THROWS_WITH(cl.get("frac", 0.5, 0.0, 1.0, {false, true}), Catch::Contains("invalid frac = 3.5 (accepted: (0, 1])"));
  CHECK(cl.get("frac", 0.5, 0.0, 4.0) == 3.5);
  CHECK_NOTHROW(cl.check_all_used());
}

TEST_CASE("the DNS profile reader refuses rows with fewer columns than it reads (a fuzzing find)", "[io][fuzz]") {
  // libFuzzer (scripts/fuzz) found a heap read past a row's end: a means file whose rows had
  // fewer than 3 numbers. Now such files give an empty profile, as missing ones do.
  const auto dir = std::filesystem::temp_directory_path() / "lesdem_test_dns_short_rows";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "chan180.means") << "# y y+ U+\n0 0\n1 1\n";
  std::ofstream(dir / "chan180.reystress") << "0 0 0 0 0 0\n1 1 1 1 1 1\n";
  CHECK(lesdem::examples::load_channel_dns(dir, 180.0).file.empty());
  std::ofstream(dir / "chan180.means") << "0 0 0\n1 1 1\n";
  std::ofstream(dir / "chan180.reystress") << "0 0 0\n1 1 1\n";
  CHECK(lesdem::examples::load_channel_dns(dir, 180.0).file.empty());
  std::ofstream(dir / "chan180.reystress") << "0 0 0 0 0 0\n1 0.5 1 2 3 4\n";
  const auto ok = lesdem::examples::load_channel_dns(dir, 180.0);
  REQUIRE(ok.uv.size() == 2);
  CHECK(ok.uv[1] == 4.0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a checkpoint whose record count overflows its byte size is refused, not allocated", "[io][fuzz]") {
  // A sealed file (valid checksum) with one double[] record of count 2^61 + 1 and 8 payload
  // bytes: count * 8 wraps to 8, so a multiply check would pass and get_vector would ask for
  // 2^61 doubles.
  std::vector<unsigned char> b;
  auto put = [&](const void* p, std::size_t n) { b.insert(b.end(), static_cast<const unsigned char*>(p), static_cast<const unsigned char*>(p) + n); };
  const std::uint32_t version = 2, order = 0x01020304, name_len = 1;
  const std::uint64_t records = 1, count = (std::uint64_t{1} << 61) + 1, bytes = 8;
  put("LESDEMCK", 8), put(&version, 4), put(&order, 4), put(&records, 8);
  put(&name_len, 4), put("x", 1);
  const unsigned char type_and_pad[8] = {1, 0, 0, 0, 0, 0, 0, 0};
  put(type_and_pad, 8), put(&count, 8), put(&bytes, 8);
  const double payload = 1.0;
  put(&payload, 8);
  const std::uint64_t sum = lesdem::io::detail::fnv1a64(b.data(), b.size());
  put("LESDEMCE", 8), put(&sum, 8);
  const auto path = std::filesystem::temp_directory_path() / "lesdem_test_forged_count.bin";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  CHECK_THROWS_WITH(lesdem::io::CheckpointReader(path), Catch::Contains("inconsistent size"));
  std::filesystem::remove(path);
}
