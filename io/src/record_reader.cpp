// Reading earthquake records: PEER AT2 and CSV. Every number goes through std::from_chars and
// is checked for syntax and finiteness; every error names its 1-based line.
#include "slosh/io/record_reader.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace slosh::io {
namespace {

constexpr std::size_t kMaxHeaderLine = 4096;     // characters in one AT2 header line
constexpr std::size_t kMaxSamples = 10'000'000;  // samples in one record
constexpr int kAt2HeaderScan = 5;                // lines searched for the NPTS/DT header
constexpr int kAt2HeaderLines = 4;               // header lines of the PEER layout
constexpr std::size_t kDefaultFieldWidth = 10;   // characters per value of 8F10.5
constexpr std::string_view kSpacingPhrase = "points at equal spacing of";

// Splits a text into lines, one at a time, without copying. A trailing '\r' is dropped, as is
// a UTF-8 byte-order mark at the start; a final '\n' does not open an empty last line.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
  }

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (number_ < INT_MAX) ++number_;
    return true;
  }

  int number() const { return number_; }  // 1-based number of the last line returned

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alnum(char c) { return is_digit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
char to_lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (to_lower(a[i]) != to_lower(b[i])) return false;
  }
  return true;
}

// Position of needle in haystack ignoring ASCII case; npos when absent.
std::size_t ifind(std::string_view haystack, std::string_view needle, std::size_t from = 0) {
  if (needle.size() > haystack.size()) return std::string_view::npos;
  for (std::size_t i = from; i + needle.size() <= haystack.size(); ++i) {
    if (iequals(haystack.substr(i, needle.size()), needle)) return i;
  }
  return std::string_view::npos;
}

// Position of key as a whole word (not inside a longer name such as "WIDTH"), ignoring case.
std::size_t find_word(std::string_view line, std::string_view key) {
  for (std::size_t p = ifind(line, key); p != std::string_view::npos; p = ifind(line, key, p + 1)) {
    const bool left_ok = p == 0 || !(is_alnum(line[p - 1]) || line[p - 1] == '_');
    const std::size_t e = p + key.size();
    const bool right_ok = e == line.size() || !(is_alnum(line[e]) || line[e] == '_');
    if (left_ok && right_ok) return p;
  }
  return std::string_view::npos;
}

// A token for an error message: at most 40 characters, control characters replaced.
std::string quote(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (token.size() > kMax) out += "...";
  out += "'";
  return out;
}

std::string format_number(double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

enum class NumberStatus { kOk, kNotNumber, kNotFinite, kOutOfRange };

// Parses a whole token as a decimal number: an optional sign, digits with an optional point,
// an optional exponent (E, e, or Fortran's D, d). Nothing may follow. "nan" and "inf" parse
// but are reported as kNotFinite.
NumberStatus parse_number(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') {
    token.remove_prefix(1);
    if (!token.empty() && (token.front() == '+' || token.front() == '-')) {
      return NumberStatus::kNotNumber;
    }
  }
  if (token.empty()) return NumberStatus::kNotNumber;
  std::string fortran;  // copy only when a D exponent must become E
  if (token.find_first_of("dD") != std::string_view::npos) {
    fortran.assign(token);
    for (char& c : fortran) {
      if (c == 'd' || c == 'D') c = 'e';
    }
    token = fortran;
  }
  const char* end = token.data() + token.size();
  const auto res = std::from_chars(token.data(), end, out, std::chars_format::general);
  if (res.ec == std::errc::invalid_argument || res.ptr != end) return NumberStatus::kNotNumber;
  if (res.ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (!std::isfinite(out)) return NumberStatus::kNotFinite;
  return NumberStatus::kOk;
}

// Parses a value token or throws the matching error for the given line.
double parse_value(std::string_view token, int line) {
  double v = 0.0;
  switch (parse_number(token, v)) {
    case NumberStatus::kOk:
      return v;
    case NumberStatus::kNotNumber:
      throw RecordParseError(line, "value " + quote(token) + " is not a number");
    case NumberStatus::kNotFinite:
      throw RecordParseError(line, "value " + quote(token) + " is not finite (nan or inf)");
    case NumberStatus::kOutOfRange:
      throw RecordParseError(line, "value " + quote(token) + " is out of the range of a double");
  }
  return v;
}

// A value converted to m/s^2; a finite value can overflow there (1e308 g), which is an error.
double to_mps2_checked(double value, double to_mps2, int line) {
  const double a = value * to_mps2;
  if (!std::isfinite(a)) {
    throw RecordParseError(line, "value " + format_number(value) +
                                     " is out of range once converted to m/s^2");
  }
  return a;
}

// The times k dt of npts uniform samples must stay finite (a DT of 1e308 would not).
void check_span(double dt, std::size_t npts, int line) {
  if (!std::isfinite(dt * static_cast<double>(npts - 1))) {
    throw RecordParseError(line, "NPTS x DT (" + std::to_string(npts) + " x " + format_number(dt) +
                                     " s) exceeds the range of a double");
  }
}

// Splits on runs of whitespace.
void split_whitespace(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

// Text after a header key: blanks, an optional '=' or ':', blanks.
std::string_view value_after(std::string_view line, std::size_t key_end) {
  std::string_view rest = line.substr(key_end);
  while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
  if (!rest.empty() && (rest.front() == '=' || rest.front() == ':')) rest.remove_prefix(1);
  while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
  return rest;
}

bool starts_like_number(std::string_view s) {
  return !s.empty() &&
         (is_digit(s.front()) || s.front() == '+' || s.front() == '-' || s.front() == '.' ||
          to_lower(s.front()) == 'n' || to_lower(s.front()) == 'i');
}

// NPTS at the start of s (what follows, such as ", DT=", is ignored).
std::size_t read_npts(std::string_view s, int line) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long n = 0;
  const char* end = s.data() + s.size();
  const auto res = std::from_chars(s.data(), end, n);
  if (res.ec == std::errc::invalid_argument) throw RecordParseError(line, "NPTS has no value");
  if (res.ec == std::errc::result_out_of_range) {
    throw RecordParseError(line, "NPTS is out of range");
  }
  if (res.ptr != end && (*res.ptr == '.' || *res.ptr == 'e' || *res.ptr == 'E')) {
    throw RecordParseError(line, "NPTS must be a whole number");
  }
  if (n <= 0) throw RecordParseError(line, "NPTS must be positive (got " + std::to_string(n) + ")");
  if (static_cast<unsigned long long>(n) > kMaxSamples) {
    throw RecordParseError(line, "too many samples (NPTS = " + std::to_string(n) + " exceeds " +
                                     std::to_string(kMaxSamples) + ")");
  }
  return static_cast<std::size_t>(n);
}

// DT (s) at the start of s (a unit such as "SEC" may follow).
double read_dt(std::string_view s, int line) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double dt = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), dt, std::chars_format::general);
  if (res.ec == std::errc::invalid_argument) throw RecordParseError(line, "DT has no value");
  if (res.ec == std::errc::result_out_of_range) throw RecordParseError(line, "DT is out of range");
  if (!std::isfinite(dt)) throw RecordParseError(line, "DT is not finite");
  if (dt <= 0.0) {
    throw RecordParseError(line, "DT must be positive (got " + format_number(dt) + ")");
  }
  return dt;
}

struct At2Header {
  std::size_t npts = 0;
  double dt = 0.0;  // s
};

// The "NPTS=  4000, DT= .01000 SEC" line, in any case and spacing, or the older
// "4000  .01000  NPTS, DT" order with the numbers first.
At2Header read_npts_dt_line(std::string_view line, std::size_t npts_pos, int number) {
  const std::size_t dt_pos = find_word(line, "DT");
  if (dt_pos == std::string_view::npos) throw RecordParseError(number, "missing DT");
  const std::string_view npts_text = value_after(line, npts_pos + 4);
  if (starts_like_number(npts_text)) {
    return {read_npts(npts_text, number), read_dt(value_after(line, dt_pos + 2), number)};
  }
  // numbers first: exactly two tokens before the keys
  std::vector<std::string_view> tokens;
  std::string lead(line.substr(0, std::min(npts_pos, dt_pos)));
  for (char& c : lead) {
    if (c == ',') c = ' ';
  }
  split_whitespace(lead, tokens);
  if (tokens.size() != 2) throw RecordParseError(number, "NPTS has no value");
  const std::string_view digits = tokens[0].substr(tokens[0].front() == '+' ? 1 : 0);
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), is_digit)) {
    throw RecordParseError(number, "NPTS must be a whole number");
  }
  At2Header h{read_npts(tokens[0], number), read_dt(tokens[1], number)};
  double check = 0.0;
  if (parse_number(tokens[1], check) != NumberStatus::kOk) {
    throw RecordParseError(number, "DT " + quote(tokens[1]) + " is not a number");
  }
  return h;
}

// The "1559 points at equal spacing of 0.02 sec" wording.
At2Header read_spacing_line(std::string_view line, std::size_t phrase_pos, int number) {
  std::vector<std::string_view> tokens;
  split_whitespace(line.substr(0, phrase_pos), tokens);
  if (tokens.empty()) throw RecordParseError(number, "NPTS has no value");
  return {read_npts(tokens.back(), number),
          read_dt(trim(line.substr(phrase_pos + kSpacingPhrase.size())), number)};
}

// Field width of a Fortran edit descriptor such as "8F10.5" or "5E15.7" named in a header
// line; kDefaultFieldWidth when there is none.
std::size_t field_width_from(std::string_view line) {
  for (std::size_t i = 1; i + 3 < line.size(); ++i) {
    const char c = to_lower(line[i]);
    if ((c != 'f' && c != 'e' && c != 'g') || !is_digit(line[i - 1]) || !is_digit(line[i + 1])) {
      continue;
    }
    std::size_t j = i + 1, w = 0;
    while (j < line.size() && is_digit(line[j]) && w < 1000) w = w * 10 + (line[j++] - '0');
    if (j + 1 < line.size() && line[j] == '.' && is_digit(line[j + 1]) && w >= 4 && w <= 40) {
      return w;
    }
  }
  return kDefaultFieldWidth;
}

// Reads a line as fixed-width fields (Fortran nFw.d), where neighbouring values may touch as
// in "   0.00630-0.00364". Returns false when a field is blank or not a number.
bool split_fixed_width(std::string_view line, std::size_t width, std::vector<double>& out) {
  out.clear();
  while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
  for (std::size_t p = 0; p < line.size(); p += width) {
    const std::string_view field = trim(line.substr(p, width));
    double v = 0.0;
    if (field.empty() || parse_number(field, v) != NumberStatus::kOk) return false;
    out.push_back(v);
  }
  return !out.empty();
}

// CSV fields: separated by ',' or ';' (blanks around them ignored) or by runs of blanks.
// Empty fields, as in "1,,2" or a trailing ',', are kept so the caller can reject them.
void split_csv(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  const auto hard = [](char c) { return c == ',' || c == ';'; };
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (true) {
    const std::size_t start = i;
    while (i < n && !is_space(line[i]) && !hard(line[i])) ++i;
    out.push_back(line.substr(start, i - start));
    while (i < n && is_space(line[i])) ++i;
    if (i == n) break;
    if (hard(line[i])) {
      ++i;
      while (i < n && is_space(line[i])) ++i;
      if (i == n) {
        out.emplace_back();
        break;
      }
    }
  }
}

}  // namespace

RecordParseError::RecordParseError(int line, const std::string& reason)
    : std::runtime_error(line > 0 ? "line " + std::to_string(line) + ": " + reason : reason),
      line_(line),
      reason_(reason) {}

std::optional<RecordFormat> parse_record_format(std::string_view name) {
  if (iequals(name, "at2")) return RecordFormat::kAt2;
  if (iequals(name, "csv")) return RecordFormat::kCsv;
  return std::nullopt;
}

const char* to_string(RecordFormat format) {
  switch (format) {
    case RecordFormat::kAt2:
      return "at2";
    case RecordFormat::kCsv:
      return "csv";
  }
  return "unknown";
}

RecordFormat detect_record_format(std::string_view text) {
  LineReader lines(text);
  std::string_view line;
  while (lines.number() < kAt2HeaderScan && lines.next(line)) {
    line = line.substr(0, kMaxHeaderLine);
    const bool keys = find_word(line, "NPTS") != std::string_view::npos &&
                      find_word(line, "DT") != std::string_view::npos;
    if (keys || ifind(line, kSpacingPhrase) != std::string_view::npos) return RecordFormat::kAt2;
  }
  return RecordFormat::kCsv;
}

// The header is searched in the first kAt2HeaderScan lines: the NPTS/DT line wins, the
// "points at equal spacing" wording is the fallback. Values start on the line after it; lines
// before line kAt2HeaderLines that do not start with a number are still header text (the PEER
// layout has four header lines).
core::Accelerogram parse_at2(std::string_view text, const std::string& name) {
  // header
  LineReader lines(text);
  std::string_view line;
  int npts_line = 0, spacing_line = 0, dt_only_line = 0;
  At2Header header;
  std::size_t width = kDefaultFieldWidth;
  while (lines.number() < kAt2HeaderScan && lines.next(line)) {
    const int n = lines.number();
    if (line.size() > kMaxHeaderLine) {
      throw RecordParseError(
          n, "header line longer than " + std::to_string(kMaxHeaderLine) + " characters");
    }
    if (width == kDefaultFieldWidth) width = field_width_from(line);
    if (const std::size_t p = find_word(line, "NPTS"); p != std::string_view::npos) {
      header = read_npts_dt_line(line, p, n);
      npts_line = n;
      break;
    }
    if (const std::size_t p = ifind(line, kSpacingPhrase);
        p != std::string_view::npos && spacing_line == 0) {
      header = read_spacing_line(line, p, n);
      spacing_line = n;
    } else if (dt_only_line == 0 && find_word(line, "DT") != std::string_view::npos) {
      dt_only_line = n;
    }
  }
  if (npts_line == 0 && spacing_line == 0) {
    if (lines.number() == 0) throw RecordParseError(0, "empty record");
    if (dt_only_line != 0) throw RecordParseError(dt_only_line, "missing NPTS");
    throw RecordParseError(0,
                           "missing NPTS and DT: no line like 'NPTS=  4000, DT= .01000 SEC' "
                           "in the first " +
                               std::to_string(kAt2HeaderScan) + " lines");
  }
  const int header_line = npts_line != 0 ? npts_line : spacing_line;
  check_span(header.dt, header.npts, header_line);

  // values
  std::vector<double> accel;  // m/s^2
  accel.reserve(header.npts);
  std::vector<std::string_view> tokens;
  std::vector<double> row;
  int last_data_line = header_line;
  LineReader data(text);
  while (data.next(line)) {
    const int n = data.number();
    if (n <= header_line) continue;
    split_whitespace(line, tokens);
    if (tokens.empty()) continue;
    double first = 0.0;
    if (n <= kAt2HeaderLines && parse_number(tokens.front(), first) == NumberStatus::kNotNumber) {
      if (line.size() > kMaxHeaderLine) {
        throw RecordParseError(
            n, "header line longer than " + std::to_string(kMaxHeaderLine) + " characters");
      }
      continue;  // header text below an early NPTS line
    }
    row.clear();
    for (const std::string_view token : tokens) {
      double v = 0.0;
      const NumberStatus status = parse_number(token, v);
      if (status == NumberStatus::kNotNumber) {
        // values that touch in fixed width, such as "   0.00630-0.00364"
        if (!split_fixed_width(line, width, row)) parse_value(token, n);
        break;
      }
      if (status != NumberStatus::kOk) parse_value(token, n);
      row.push_back(v);
    }
    if (accel.size() + row.size() > header.npts) {
      throw RecordParseError(n, "more values than NPTS = " + std::to_string(header.npts) +
                                    " (at least " + std::to_string(accel.size() + row.size()) +
                                    ")");
    }
    for (const double v : row) accel.push_back(to_mps2_checked(v, core::kGravity, n));
    last_data_line = n;
  }
  if (accel.size() < header.npts) {
    throw RecordParseError(last_data_line,
                           "record ends after " + std::to_string(accel.size()) +
                               " values, fewer than NPTS = " + std::to_string(header.npts));
  }
  return core::Accelerogram::uniform(header.dt, std::move(accel), 0.0, name);
}

// Two columns: the time column wins over a given dt (dt is then only checked for validity).
// The header is the first non-comment line when none of its fields is a number; a line mixing
// names and numbers is an error rather than a silently skipped header.
core::Accelerogram parse_csv(std::string_view text, std::optional<double> dt, double to_mps2,
                             const std::string& name) {
  if (!std::isfinite(to_mps2) || to_mps2 <= 0.0) {
    throw RecordParseError(
        0, "to_mps2 must be positive and finite (got " + format_number(to_mps2) + ")");
  }
  if (dt && (!std::isfinite(*dt) || *dt <= 0.0)) {
    throw RecordParseError(0, "dt must be positive and finite (got " + format_number(*dt) + ")");
  }
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::vector<double> time, accel;  // s, m/s^2
  std::size_t columns = 0;          // 0 until the first data line
  bool seen_content = false;
  while (lines.next(line)) {
    const int n = lines.number();
    // comments and blank lines
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    line = trim(line);
    if (line.empty()) continue;
    split_csv(line, fields);

    // optional header of names
    if (!seen_content) {
      seen_content = true;
      bool any_number = false;
      for (const std::string_view f : fields) {
        double v = 0.0;
        any_number = any_number || (!f.empty() && parse_number(f, v) != NumberStatus::kNotNumber);
      }
      if (!any_number) continue;
    }

    // column count
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (fields[k].empty()) {
        throw RecordParseError(n, "empty field in column " + std::to_string(k + 1));
      }
    }
    if (columns == 0) {
      if (fields.size() != 1 && fields.size() != 2) {
        throw RecordParseError(n, "expected 1 or 2 columns (time, acceleration), found " +
                                      std::to_string(fields.size()));
      }
      columns = fields.size();
      if (columns == 1 && !dt) throw RecordParseError(n, "one column needs dt");
    } else if (fields.size() != columns) {
      throw RecordParseError(n, "expected " + std::to_string(columns) + " columns, found " +
                                    std::to_string(fields.size()));
    }
    if (accel.size() == kMaxSamples) {
      throw RecordParseError(n, "too many samples (more than " + std::to_string(kMaxSamples) + ")");
    }

    // values
    if (columns == 2) {
      const double t = parse_value(fields[0], n);
      if (!time.empty() && !(t > time.back())) {
        throw RecordParseError(n, "time " + format_number(t) + " s does not increase (previous " +
                                      format_number(time.back()) + " s)");
      }
      time.push_back(t);
    }
    accel.push_back(to_mps2_checked(parse_value(fields.back(), n), to_mps2, n));
  }
  if (accel.size() < 2) {
    throw RecordParseError(0, "fewer than 2 samples (found " + std::to_string(accel.size()) + ")");
  }
  if (columns == 1) {
    check_span(*dt, accel.size(), 0);
    return core::Accelerogram::uniform(*dt, std::move(accel), 0.0, name);
  }
  if (!std::isfinite(time.back() - time.front())) {
    throw RecordParseError(0, "the time span " + format_number(time.front()) + " to " +
                                  format_number(time.back()) + " s exceeds the range of a double");
  }

  // uniform times keep the fast lookup
  const double t0 = time.front();
  const double mean_dt = (time.back() - t0) / static_cast<double>(time.size() - 1);
  bool uniform = true;
  for (std::size_t k = 0; k < time.size() && uniform; ++k) {
    const double expected = t0 + mean_dt * static_cast<double>(k);
    uniform = std::abs(time[k] - expected) <= 1e-9 * mean_dt;
  }
  if (uniform) return core::Accelerogram::uniform(mean_dt, std::move(accel), t0, name);
  return core::Accelerogram::sampled(std::move(time), std::move(accel), name);
}

std::string read_text_file(const std::string& path) {
  const auto fail = [&path](int err) {
    return std::runtime_error("cannot read " + path + ": " + std::strerror(err));
  };
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  errno = 0;
  const std::unique_ptr<std::FILE, Closer> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw fail(errno != 0 ? errno : EIO);
  std::string text;
  std::array<char, 1 << 16> buf{};
  while (true) {
    const std::size_t got = std::fread(buf.data(), 1, buf.size(), file.get());
    text.append(buf.data(), got);
    if (got < buf.size()) break;
  }
  if (std::ferror(file.get())) throw fail(errno != 0 ? errno : EIO);
  return text;
}

}  // namespace slosh::io
