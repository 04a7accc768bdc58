#pragma once
// Reading earthquake records: PEER AT2 (the classic four-line header and the NGA-West2 form),
// CSV (time and acceleration, or one column with a given dt). Errors name the line.

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "slosh/core/accelerogram.hpp"

namespace slosh::io {

/// A record that could not be read. line is 1-based, 0 when the error is not tied to a line;
/// what() reads "line N: reason" in the first case.
class RecordParseError : public std::runtime_error {
 public:
  RecordParseError(int line, const std::string& reason);
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  int line_;
  std::string reason_;
};

enum class RecordFormat { kAt2, kCsv };

/// Parses "at2" or "csv" (case-insensitive); nullopt otherwise.
std::optional<RecordFormat> parse_record_format(std::string_view name);
const char* to_string(RecordFormat format);

/// Guesses the format of a record text: AT2 when a header line carries NPTS and DT, CSV
/// otherwise.
RecordFormat detect_record_format(std::string_view text);

/// Parses a PEER AT2 text. Accelerations are in g and are converted to m/s^2 with
/// core::kGravity. Accepts the header variants "NPTS=  4000, DT= .01000 SEC", the NGA-West2
/// "NPTS=   2688, DT=   .0100 SEC," and the "1559 points at equal spacing of 0.02 sec" wording
/// of older files; the values may be fixed-width (8F10.5) or free-format, several per line.
/// Throws RecordParseError when the header is missing, NPTS or DT are absent, not positive or
/// not finite, a value is not a number or not finite (also once converted to m/s^2), the
/// sample times (NPTS - 1) DT overflow, or the count differs from NPTS.
core::Accelerogram parse_at2(std::string_view text, const std::string& name = {});

/// Parses a CSV record: either two columns (time in s, acceleration) with strictly increasing
/// times, or one column of accelerations when dt (s) is given. An optional header line of
/// non-numeric names is skipped; '#' starts a comment. to_mps2 converts the acceleration values
/// to m/s^2 (core::kGravity for g). Separators: comma, semicolon, tab or spaces. Throws
/// RecordParseError naming the line for text, NaN or infinite values (also once converted with
/// to_mps2), a time column that does not increase, a time span or (n - 1) dt that overflows, a
/// wrong number of columns, fewer than two samples, or dt missing for one column.
core::Accelerogram parse_csv(std::string_view text, std::optional<double> dt, double to_mps2,
                             const std::string& name = {});

/// Reads a whole file into a string. Throws std::runtime_error naming the path on failure.
std::string read_text_file(const std::string& path);

}  // namespace slosh::io
