// libFuzzer target: the record parser (io/record_reader.hpp) on arbitrary bytes. Every input is
// read as a PEER AT2 file, as a two-column or one-column CSV in g, and as a one-column CSV in
// m/s^2 with a given dt of 0.01 s and of 1e308 s (the service takes any positive ?dt=), so the
// seed files can be plain record files. The parser's contract:
// either a RecordParseError naming a line, or a record whose times are finite and strictly
// increasing and whose accelerations are finite (what core::Accelerogram assumes). A CSV that
// parses must read back the same when written out again.

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "slosh/core/accelerogram.hpp"
#include "slosh/io/record_reader.hpp"

namespace {

using slosh::core::Accelerogram;
namespace io = slosh::io;

void check_record(const Accelerogram& rec) {
  const auto& t = rec.time();
  const auto& a = rec.accel();
  SLOSH_FUZZ_CHECK(!a.empty() && t.size() == a.size(), "one time per sample");
  for (std::size_t k = 0; k < t.size(); ++k) {
    SLOSH_FUZZ_CHECK(std::isfinite(t[k]), "finite time");
    SLOSH_FUZZ_CHECK(std::isfinite(a[k]), "finite acceleration");
    SLOSH_FUZZ_CHECK(k == 0 || t[k] > t[k - 1], "strictly increasing time");
  }
  const slosh::core::RecordInfo info = rec.info();
  SLOSH_FUZZ_CHECK(info.npts == a.size(), "info.npts");
  SLOSH_FUZZ_CHECK(std::isfinite(info.dt) && std::isfinite(info.duration), "finite info");
  SLOSH_FUZZ_CHECK(std::isfinite(info.pga) && info.pga >= 0.0, "finite PGA");
}

void check_error(const io::RecordParseError& e) {
  SLOSH_FUZZ_CHECK(e.line() >= 0, "line number");
  SLOSH_FUZZ_CHECK(!e.reason().empty(), "a reason");
}

void append_number(std::string& out, double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), res.ptr);
}

// Writes a parsed record as two-column CSV in m/s^2 and parses it again: same samples.
void check_csv_round_trip(const Accelerogram& rec) {
  std::string text = "time,accel\n";
  for (std::size_t k = 0; k < rec.accel().size(); ++k) {
    append_number(text, rec.time()[k]);
    text += ',';
    append_number(text, rec.accel()[k]);
    text += '\n';
  }
  try {
    const Accelerogram again = io::parse_csv(text, std::nullopt, 1.0);
    SLOSH_FUZZ_CHECK(again.accel() == rec.accel(), "CSV round trip: accelerations");
    SLOSH_FUZZ_CHECK(again.time().size() == rec.time().size(), "CSV round trip: samples");
  } catch (const io::RecordParseError& e) {
    SLOSH_FUZZ_CHECK(false, e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const io::RecordFormat guessed = io::detect_record_format(text);
  SLOSH_FUZZ_CHECK(guessed == io::RecordFormat::kAt2 || guessed == io::RecordFormat::kCsv,
                   "a known format");

  try {
    check_record(io::parse_at2(text, "fuzz"));
  } catch (const io::RecordParseError& e) {
    check_error(e);
  }
  try {
    const Accelerogram rec = io::parse_csv(text, std::nullopt, slosh::core::kGravity, "fuzz");
    check_record(rec);
    check_csv_round_trip(rec);
  } catch (const io::RecordParseError& e) {
    check_error(e);
  }
  for (const double dt : {0.01, 1e308}) {
    try {
      check_record(io::parse_csv(text, dt, 1.0, "fuzz"));
    } catch (const io::RecordParseError& e) {
      check_error(e);
    }
  }
  return 0;
}
