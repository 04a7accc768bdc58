// Record reader tests: the shared PEER files, the AT2 header variants and fixed-width values,
// CSV layouts, and every rejected input with the line its error must name.
#include <gtest/gtest.h>

#include <ostream>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/io/record_reader.hpp"

namespace slosh::io {
namespace {

using core::kGravity;

// Runs parse and returns the RecordParseError it throws; fails the test when it throws none.
RecordParseError parse_error(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const RecordParseError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a RecordParseError";
  return RecordParseError(-1, "no error");
}

bool mentions(const RecordParseError& e, const std::string& word) {
  return e.reason().find(word) != std::string::npos;
}

// An AT2 text with three title lines, the given fourth header line and the given value lines.
std::string at2(const std::string& header, const std::string& values) {
  return "PEER STRONG MOTION DATABASE RECORD\nTEST EVENT, TEST STATION\n"
         "ACCELERATION TIME HISTORY IN UNITS OF G\n" +
         header + "\n" + values;
}

// ---------------------------------------------------------------- shared files

struct SharedRecord {
  const char* file;
  std::size_t npts;
  double dt;        // s
  double pga_g;     // g
  double pga_time;  // s
};
// Test names in ctest read the file name, not the bytes of the case.
void PrintTo(const SharedRecord& c, std::ostream* os) { *os << c.file; }

constexpr double kPgaTolerance = 5e-4;  // g, the table's rounding

class RecordReaderFiles : public ::testing::TestWithParam<SharedRecord> {};

std::filesystem::path ground_motion_dir() {
  return std::filesystem::path(SLOSH_SHARED_DIR) / "data" / "ground_motions";
}

TEST_P(RecordReaderFiles, ParsesWithTabulatedNptsDtAndPga) {
  const std::filesystem::path dir = ground_motion_dir();
  if (!std::filesystem::is_directory(dir)) {
    GTEST_SKIP() << "shared ground motions not found at " << dir.string();
  }
  const SharedRecord& rec = GetParam();
  const std::string text = read_text_file((dir / rec.file).string());
  EXPECT_EQ(detect_record_format(text), RecordFormat::kAt2);

  const core::Accelerogram a = parse_at2(text, rec.file);
  const core::RecordInfo info = a.info();
  EXPECT_EQ(a.name(), rec.file);
  EXPECT_EQ(info.npts, rec.npts);
  EXPECT_DOUBLE_EQ(info.dt, rec.dt);
  EXPECT_NEAR(info.duration, rec.dt * double(rec.npts - 1), 1e-9);
  EXPECT_NEAR(info.pga_g, rec.pga_g, kPgaTolerance);
  EXPECT_NEAR(info.pga, info.pga_g * kGravity, 1e-12);
  const double nearest_sample = std::round(rec.pga_time / rec.dt) * rec.dt;
  EXPECT_NEAR(info.pga_time, nearest_sample, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(SharedGroundMotions, RecordReaderFiles,
                         ::testing::Values(SharedRecord{"I-ELC180.AT2", 4000, 0.01, 0.3129, 2.15},
                                           SharedRecord{"I-ELC270.AT2", 4000, 0.01, 0.2148, 11.48},
                                           SharedRecord{"elCentro.AT2", 1559, 0.02, 0.3188, 2.02}),
                         [](const ::testing::TestParamInfo<SharedRecord>& info) {
                           std::string name;
                           for (const char c : std::string(info.param.file)) {
                             if (std::isalnum(static_cast<unsigned char>(c))) name += c;
                           }
                           return name;
                         });

TEST(RecordReaderFilesAll, EveryFileInTheFolderParsesAsAt2) {
  const std::filesystem::path dir = ground_motion_dir();
  if (!std::filesystem::is_directory(dir)) {
    GTEST_SKIP() << "shared ground motions not found at " << dir.string();
  }
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    SCOPED_TRACE(entry.path().string());
    const std::string text = read_text_file(entry.path().string());
    ASSERT_EQ(detect_record_format(text), RecordFormat::kAt2);
    const core::Accelerogram a = parse_at2(text);
    EXPECT_GT(a.info().npts, 1000u);
    EXPECT_GT(a.info().pga_g, 0.05);
    ++files;
  }
  EXPECT_GE(files, 3);
}

TEST(RecordReaderFilesAll, FirstValueOfElCentro180IsConvertedToMps2) {
  const std::filesystem::path path = ground_motion_dir() / "I-ELC180.AT2";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing " << path.string();
  const core::Accelerogram a = parse_at2(read_text_file(path.string()));
  ASSERT_FALSE(a.empty());
  EXPECT_DOUBLE_EQ(a.accel()[0], -.6403182E-02 * kGravity);
  EXPECT_DOUBLE_EQ(a.accel()[4], .6890377E-02 * kGravity);
  EXPECT_DOUBLE_EQ(a.time()[0], 0.0);
}

// ---------------------------------------------------------------- AT2 headers and values

TEST(RecordReaderAt2, ParsesClassicHeaderAndFreeFormatValues) {
  const core::Accelerogram a = parse_at2(at2("NPTS=  6, DT= .01000 SEC",
                                             "  -.6403182E-02  -.6028715E-02   .5304162E-03\n"
                                             "   .7743260E-02   .6890377E-02   1.0\n"),
                                         "rec");
  ASSERT_EQ(a.accel().size(), 6u);
  EXPECT_DOUBLE_EQ(a.accel()[0], -.6403182E-02 * kGravity);
  EXPECT_DOUBLE_EQ(a.accel()[2], .5304162E-03 * kGravity);
  EXPECT_DOUBLE_EQ(a.accel()[5], kGravity);
  EXPECT_DOUBLE_EQ(a.info().dt, 0.01);
  EXPECT_NEAR(a.time()[5], 0.05, 1e-15);
  EXPECT_EQ(a.name(), "rec");
}

TEST(RecordReaderAt2, ParsesNgaWest2HeaderWithTrailingComma) {
  const core::Accelerogram a = parse_at2(at2("NPTS=   5, DT=   .0100 SEC,",
                                             "  .1000000E-01  .2000000E-01\n -.3000000E-01\n"
                                             "  .4000000E-01  .5000000E-01\n"));
  ASSERT_EQ(a.info().npts, 5u);
  EXPECT_DOUBLE_EQ(a.info().dt, 0.01);
  EXPECT_DOUBLE_EQ(a.accel()[2], -0.03 * kGravity);
}

TEST(RecordReaderAt2, ParsesLowerCaseAndCompactHeaders) {
  for (const char* header : {"npts= 3, dt= 0.005 sec", "Npts=3,Dt=0.005", "NPTS: 3  DT: 5e-3 s"}) {
    SCOPED_TRACE(header);
    const core::Accelerogram a = parse_at2(at2(header, "0.1 0.2 0.3\n"));
    EXPECT_EQ(a.info().npts, 3u);
    EXPECT_DOUBLE_EQ(a.info().dt, 0.005);
  }
}

TEST(RecordReaderAt2, ParsesOlderNumbersFirstHeader) {
  const core::Accelerogram a = parse_at2(at2("    3    0.0200    NPTS, DT", "0.1 0.2 0.3\n"));
  EXPECT_EQ(a.info().npts, 3u);
  EXPECT_DOUBLE_EQ(a.info().dt, 0.02);
}

TEST(RecordReaderAt2, ParsesEqualSpacingWordingWithoutNptsLine) {
  const std::string text =
      "El Centro 1940\n4 points at equal spacing of 0.02 sec, format 8F10.5\n"
      "The units are (g)\n\n   0.00630   0.00364\n   0.00099   0.00428\n";
  EXPECT_EQ(detect_record_format(text), RecordFormat::kAt2);
  const core::Accelerogram a = parse_at2(text);
  ASSERT_EQ(a.info().npts, 4u);
  EXPECT_DOUBLE_EQ(a.info().dt, 0.02);
  EXPECT_DOUBLE_EQ(a.accel()[3], 0.00428 * kGravity);
}

TEST(RecordReaderAt2, ParsesFixedWidthValuesThatTouch) {
  // 8F10.5: a negative value with three integer digits fills its field and touches the previous
  const core::Accelerogram a =
      parse_at2(at2("NPTS=  4, DT= .02000 SEC", "   0.00630-123.00364   0.00099-999.00428\n"));
  ASSERT_EQ(a.info().npts, 4u);
  EXPECT_DOUBLE_EQ(a.accel()[0], 0.00630 * kGravity);
  EXPECT_DOUBLE_EQ(a.accel()[1], -123.00364 * kGravity);
  EXPECT_DOUBLE_EQ(a.accel()[2], 0.00099 * kGravity);
  EXPECT_DOUBLE_EQ(a.accel()[3], -999.00428 * kGravity);
}

TEST(RecordReaderAt2, ParsesCrlfLineEndingsAndFortranExponent) {
  const core::Accelerogram a =
      parse_at2("A\r\nB\r\nC\r\nNPTS=  3, DT= .01 SEC\r\n  0.1D-01  +0.2  -3.0E-2\r\n\r\n");
  ASSERT_EQ(a.info().npts, 3u);
  EXPECT_DOUBLE_EQ(a.accel()[0], 0.01 * kGravity);
  EXPECT_DOUBLE_EQ(a.accel()[1], 0.2 * kGravity);
  EXPECT_DOUBLE_EQ(a.accel()[2], -0.03 * kGravity);
}

TEST(RecordReaderAt2, RejectsTextValueNamingItsLine) {
  const RecordParseError e =
      parse_error([] { parse_at2(at2("NPTS= 6, DT= .01 SEC", "0.1 0.2 0.3\n0.4 abc 0.6\n")); });
  EXPECT_EQ(e.line(), 6);
  EXPECT_TRUE(mentions(e, "'abc'")) << e.what();
  EXPECT_TRUE(mentions(e, "not a number")) << e.what();
  EXPECT_EQ(std::string(e.what()), "line 6: " + e.reason());
}

TEST(RecordReaderAt2, RejectsNanValue) {
  const RecordParseError e =
      parse_error([] { parse_at2(at2("NPTS= 3, DT= .01 SEC", "0.1 nan 0.3\n")); });
  EXPECT_EQ(e.line(), 5);
  EXPECT_TRUE(mentions(e, "not finite")) << e.what();
}

TEST(RecordReaderAt2, RejectsInfValues) {
  for (const char* bad : {"inf", "-inf", "Infinity", "1e999"}) {
    SCOPED_TRACE(bad);
    const RecordParseError e = parse_error([bad] {
      parse_at2(at2("NPTS= 3, DT= .01 SEC", std::string("0.1 0.2\n\n0.3 ") + bad + "\n"));
    });
    EXPECT_EQ(e.line(), 7);
    EXPECT_TRUE(mentions(e, bad)) << e.what();
  }
}

TEST(RecordReaderAt2, RejectsTooFewValuesAtTheEnd) {
  const RecordParseError e =
      parse_error([] { parse_at2(at2("NPTS= 5, DT= .01 SEC", "0.1 0.2\n0.3 0.4\n\n")); });
  EXPECT_EQ(e.line(), 6);
  EXPECT_TRUE(mentions(e, "NPTS = 5")) << e.what();
  EXPECT_TRUE(mentions(e, "4 values")) << e.what();
}

TEST(RecordReaderAt2, RejectsTooManyValuesOnTheLineThatOverflows) {
  const RecordParseError e =
      parse_error([] { parse_at2(at2("NPTS= 4, DT= .01 SEC", "0.1 0.2\n0.3 0.4\n0.5\n0.6\n")); });
  EXPECT_EQ(e.line(), 7);
  EXPECT_TRUE(mentions(e, "more values than NPTS = 4")) << e.what();
}

TEST(RecordReaderAt2, RejectsMissingNpts) {
  const RecordParseError e = parse_error([] { parse_at2(at2("DT= .01 SEC", "0.1 0.2\n")); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_TRUE(mentions(e, "missing NPTS")) << e.what();
}

TEST(RecordReaderAt2, RejectsMissingDt) {
  const RecordParseError e = parse_error([] { parse_at2(at2("NPTS= 2,", "0.1 0.2\n")); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_TRUE(mentions(e, "missing DT")) << e.what();
}

TEST(RecordReaderAt2, RejectsTextWithoutAnyHeader) {
  const RecordParseError e = parse_error([] { parse_at2("0.1 0.2\n0.3\n"); });
  EXPECT_EQ(e.line(), 0);
  EXPECT_TRUE(mentions(e, "missing NPTS and DT")) << e.what();
  EXPECT_EQ(std::string(e.what()), e.reason());
  EXPECT_EQ(parse_error([] { parse_at2(""); }).line(), 0);
}

TEST(RecordReaderAt2, RejectsZeroNegativeAndNonFiniteDt) {
  struct Case {
    const char* header;
    const char* reason;
  };
  for (const Case c : {Case{"NPTS= 2, DT= 0.0 SEC", "DT must be positive"},
                       Case{"NPTS= 2, DT= -.01 SEC", "DT must be positive"},
                       Case{"NPTS= 2, DT= nan SEC", "DT is not finite"},
                       Case{"NPTS= 2, DT= inf", "DT is not finite"},
                       Case{"NPTS= 2, DT= SEC", "DT has no value"}}) {
    SCOPED_TRACE(c.header);
    const RecordParseError e = parse_error([&c] { parse_at2(at2(c.header, "0.1 0.2\n")); });
    EXPECT_EQ(e.line(), 4);
    EXPECT_TRUE(mentions(e, c.reason)) << e.what();
  }
}

TEST(RecordReaderAt2, RejectsBadNpts) {
  struct Case {
    const char* header;
    const char* reason;
  };
  for (const Case c :
       {Case{"NPTS= 0, DT= .01", "NPTS must be positive"},
        Case{"NPTS= -3, DT= .01", "NPTS must be positive"},
        Case{"NPTS= 2.5, DT= .01", "whole number"}, Case{"NPTS= , DT= .01", "NPTS has no value"},
        Case{"NPTS= 99999999999999999999999, DT= .01", "out of range"},
        Case{"NPTS= 10000001, DT= .01", "too many samples"}}) {
    SCOPED_TRACE(c.header);
    const RecordParseError e = parse_error([&c] { parse_at2(at2(c.header, "0.1 0.2\n")); });
    EXPECT_EQ(e.line(), 4);
    EXPECT_TRUE(mentions(e, c.reason)) << e.what();
  }
}

TEST(RecordReaderAt2, RejectsGiganticHeaderLine) {
  const std::string text = "TITLE\n" + std::string(5000, 'X') + "\nC\nNPTS= 2, DT= .01\n1 2\n";
  const RecordParseError e = parse_error([&text] { parse_at2(text); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_TRUE(mentions(e, "longer than 4096")) << e.what();
}

TEST(RecordReaderAt2, AcceptsLongValueLines) {
  // only header lines are capped: free-format values may all sit on one line
  std::string values;
  for (int k = 0; k < 2000; ++k) values += " 0.001";
  const core::Accelerogram a = parse_at2(at2("NPTS= 2000, DT= .01", values));
  EXPECT_EQ(a.info().npts, 2000u);
}

// ---------------------------------------------------------------- format names and detection

TEST(RecordReaderFormat, ParsesAndPrintsFormatNames) {
  EXPECT_EQ(parse_record_format("at2"), RecordFormat::kAt2);
  EXPECT_EQ(parse_record_format("AT2"), RecordFormat::kAt2);
  EXPECT_EQ(parse_record_format("Csv"), RecordFormat::kCsv);
  EXPECT_EQ(parse_record_format("txt"), std::nullopt);
  EXPECT_EQ(parse_record_format(""), std::nullopt);
  EXPECT_STREQ(to_string(RecordFormat::kAt2), "at2");
  EXPECT_STREQ(to_string(RecordFormat::kCsv), "csv");
}

TEST(RecordReaderFormat, DetectsAt2ByItsHeader) {
  EXPECT_EQ(detect_record_format(at2("NPTS=  4000, DT= .01000 SEC", "")), RecordFormat::kAt2);
  EXPECT_EQ(detect_record_format(at2("npts=   2688, dt=   .0100 sec,", "")), RecordFormat::kAt2);
  EXPECT_EQ(detect_record_format("time,accel\n0,0.1\n0.01,0.2\n"), RecordFormat::kCsv);
  EXPECT_EQ(detect_record_format("0.1\n0.2\n"), RecordFormat::kCsv);
  EXPECT_EQ(detect_record_format(""), RecordFormat::kCsv);
  // the header must be within the first five lines
  EXPECT_EQ(detect_record_format("a\nb\nc\nd\ne\nNPTS= 3, DT= .01\n"), RecordFormat::kCsv);
}

// ---------------------------------------------------------------- CSV

TEST(RecordReaderCsv, ReadsTwoColumnsWithNonUniformTimes) {
  const core::Accelerogram a =
      parse_csv("0.0,0.1\n0.01,0.2\n0.03,-0.3\n", std::nullopt, kGravity, "csv");
  ASSERT_EQ(a.time().size(), 3u);
  EXPECT_DOUBLE_EQ(a.time()[2], 0.03);
  EXPECT_DOUBLE_EQ(a.accel()[2], -0.3 * kGravity);
  EXPECT_NEAR(a.at(0.02), -0.05 * kGravity, 1e-12);
  EXPECT_EQ(a.name(), "csv");
}

TEST(RecordReaderCsv, ReadsTwoColumnsWithUniformTimesAndOffset) {
  const core::Accelerogram a = parse_csv("1.00 0.5\n1.02 1.0\n1.04 1.5\n", std::nullopt, 1.0);
  EXPECT_NEAR(a.info().dt, 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(a.start_time(), 1.0);
  EXPECT_NEAR(a.end_time(), 1.04, 1e-12);
  EXPECT_DOUBLE_EQ(a.accel()[1], 1.0);
}

TEST(RecordReaderCsv, ReadsOneColumnWithDt) {
  const core::Accelerogram a = parse_csv("0.1\n0.2\n0.3\n0.4\n", 0.005, kGravity);
  EXPECT_EQ(a.info().npts, 4u);
  EXPECT_DOUBLE_EQ(a.info().dt, 0.005);
  EXPECT_DOUBLE_EQ(a.accel()[3], 0.4 * kGravity);
}

TEST(RecordReaderCsv, TimeColumnWinsOverDt) {
  const core::Accelerogram a = parse_csv("0,1\n0.1,2\n0.2,3\n", 0.005, 1.0);
  EXPECT_DOUBLE_EQ(a.info().dt, 0.1);
}

TEST(RecordReaderCsv, RejectsOneColumnWithoutDtOnTheFirstDataLine) {
  const RecordParseError e =
      parse_error([] { parse_csv("# record\naccel_g\n\n0.1\n0.2\n", std::nullopt, kGravity); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_TRUE(mentions(e, "one column needs dt")) << e.what();
}

TEST(RecordReaderCsv, RejectsNonMonotonicAndRepeatedTime) {
  const RecordParseError back =
      parse_error([] { parse_csv("0,1\n0.1,2\n0.05,3\n", std::nullopt, 1.0); });
  EXPECT_EQ(back.line(), 3);
  EXPECT_TRUE(mentions(back, "does not increase")) << back.what();
  const RecordParseError repeated =
      parse_error([] { parse_csv("t,a\n0,1\n0.1,2\n0.1,3\n", std::nullopt, 1.0); });
  EXPECT_EQ(repeated.line(), 4);
  EXPECT_TRUE(mentions(repeated, "does not increase")) << repeated.what();
}

TEST(RecordReaderCsv, SkipsHeaderCommentsAndBlankLines) {
  const std::string text =
      "# El Centro, scaled\n"
      "\n"
      "time [s], accel [g]   # names\n"
      "0.00, 0.10\n"
      "   \n"
      "0.01, 0.20  # a peak\n"
      "# end\n";
  const core::Accelerogram a = parse_csv(text, std::nullopt, kGravity);
  ASSERT_EQ(a.info().npts, 2u);
  EXPECT_DOUBLE_EQ(a.accel()[1], 0.2 * kGravity);
}

TEST(RecordReaderCsv, AcceptsSemicolonTabAndSpaceSeparators) {
  for (const char* text : {"0;0.1\n0.01;0.2\n", "0\t0.1\n0.01\t0.2\n", "0   0.1\n0.01  0.2\n",
                           "0 ; 0.1\r\n0.01 ;0.2\r\n", "\xEF\xBB\xBFt;a\n0;0.1\n0.01;0.2\n"}) {
    SCOPED_TRACE(text);
    const core::Accelerogram a = parse_csv(text, std::nullopt, 1.0);
    ASSERT_EQ(a.info().npts, 2u);
    EXPECT_DOUBLE_EQ(a.info().dt, 0.01);
    EXPECT_DOUBLE_EQ(a.accel()[1], 0.2);
  }
}

TEST(RecordReaderCsv, RejectsNanAndInfinity) {
  const RecordParseError nan =
      parse_error([] { parse_csv("t,a\n0,0.1\n0.01,NaN\n", std::nullopt, 1.0); });
  EXPECT_EQ(nan.line(), 3);
  EXPECT_TRUE(mentions(nan, "not finite")) << nan.what();
  const RecordParseError inf = parse_error([] { parse_csv("0.1\n-inf\n", 0.01, 1.0); });
  EXPECT_EQ(inf.line(), 2);
  EXPECT_TRUE(mentions(inf, "not finite")) << inf.what();
}

TEST(RecordReaderCsv, RejectsTextInDataAndMixedFirstLine) {
  const RecordParseError later =
      parse_error([] { parse_csv("t,a\n0,0.1\n0.01,abc\n", std::nullopt, 1.0); });
  EXPECT_EQ(later.line(), 3);
  EXPECT_TRUE(mentions(later, "'abc' is not a number")) << later.what();
  // a second line of names is not a header
  EXPECT_EQ(parse_error([] { parse_csv("t,a\ns,g\n0,1\n1,2\n", std::nullopt, 1.0); }).line(), 2);
  // a first line mixing names and numbers is a broken row, not a header
  EXPECT_EQ(parse_error([] { parse_csv("0,x\n1,2\n2,3\n", std::nullopt, 1.0); }).line(), 1);
}

TEST(RecordReaderCsv, RejectsWrongColumnCountsAndEmptyFields) {
  const RecordParseError three = parse_error([] { parse_csv("0,1,2\n", std::nullopt, 1.0); });
  EXPECT_EQ(three.line(), 1);
  EXPECT_TRUE(mentions(three, "1 or 2 columns")) << three.what();
  const RecordParseError changed =
      parse_error([] { parse_csv("0,1\n0.1,2\n0.3\n", std::nullopt, 1.0); });
  EXPECT_EQ(changed.line(), 3);
  EXPECT_TRUE(mentions(changed, "expected 2 columns, found 1")) << changed.what();
  const RecordParseError empty = parse_error([] { parse_csv("0,1\n0.1,,2\n", std::nullopt, 1.0); });
  EXPECT_EQ(empty.line(), 2);
  EXPECT_TRUE(mentions(empty, "empty field")) << empty.what();
}

TEST(RecordReaderCsv, RejectsFewerThanTwoSamples) {
  for (const char* text : {"", "# only a comment\n", "t,a\n", "t,a\n0,0.1\n"}) {
    SCOPED_TRACE(text);
    const RecordParseError e = parse_error([text] { parse_csv(text, std::nullopt, 1.0); });
    EXPECT_EQ(e.line(), 0);
    EXPECT_TRUE(mentions(e, "fewer than 2 samples")) << e.what();
  }
  EXPECT_TRUE(mentions(parse_error([] { parse_csv("0.5\n", 0.01, 1.0); }), "fewer than 2"));
}

TEST(RecordReaderCsv, RejectsInvalidDtAndUnitFactor) {
  for (const double dt : {0.0, -0.01, std::nan("")}) {
    const RecordParseError e = parse_error([dt] { parse_csv("0.1\n0.2\n", dt, 1.0); });
    EXPECT_EQ(e.line(), 0);
    EXPECT_TRUE(mentions(e, "dt must be positive")) << e.what();
  }
  const RecordParseError e = parse_error([] { parse_csv("0.1\n0.2\n", 0.01, 0.0); });
  EXPECT_TRUE(mentions(e, "to_mps2")) << e.what();
}

TEST(RecordReaderCsv, RejectsMoreThanTenMillionSamples) {
  const std::size_t cap = 10'000'000;
  std::string text;
  text.reserve(2 * (cap + 1));
  for (std::size_t k = 0; k <= cap; ++k) text += "0\n";
  const RecordParseError e = parse_error([&text] { parse_csv(text, 0.01, 1.0); });
  EXPECT_EQ(e.line(), static_cast<int>(cap) + 1);
  EXPECT_TRUE(mentions(e, "too many samples")) << e.what();
}

// ---------------------------------------------------------------- files

TEST(RecordReaderFile, ReadsBytesExactly) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("slosh_record_reader_" + std::to_string(::getpid()) + ".txt");
  const std::string bytes("a\r\nb\0c\n", 7);
  {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  EXPECT_EQ(read_text_file(path.string()), bytes);
  std::filesystem::remove(path);
}

TEST(RecordReaderFile, NamesThePathAndReasonOnFailure) {
  const std::string path = "/nonexistent/slosh/record.at2";
  try {
    read_text_file(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + path + ": No such file or directory");
  }
}

}  // namespace
}  // namespace slosh::io
