#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "db/rigLogCsv.h"

#include "dbTestSupport.h"

namespace rigbench::db {
namespace {

const std::string kData = RIGBENCH_TEST_DATA_DIR "/db/";

RigLog parse(const std::string& text) {
  std::istringstream in(text);
  return parseRigLog(in, "mem.csv");
}

/// Parses text that must be refused; returns the error.
RigLogError refused(const std::string& text) {
  try {
    parse(text);
  } catch (const RigLogError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return RigLogError("", 0, 0, "", RigLogRule::EmptyFile, "");
}

RigLogError refusedFile(const std::string& name) {
  try {
    readRigLogFile(kData + name);
  } catch (const RigLogError& e) {
    return e;
  }
  ADD_FAILURE() << name << " accepted";
  return RigLogError("", 0, 0, "", RigLogRule::EmptyFile, "");
}

const std::string kHead = "# format: rig-log-csv/1\n# sample_rate_hz: 1000\n";
const std::string kHeader = "t,f1_cmd,f2_cmd,lvdt1,lvdt2,fs1,fs2\n";

TEST(RigLogCsv, TheExampleFileGivesItsMetadataAsJsonOrTextAndItsColumnsAsNumbers) {
  const RigLog log = readRigLogFile(kData + "goodPd.csv");
  EXPECT_EQ(log.metadata.at("format"), "rig-log-csv/1");
  EXPECT_EQ(log.metadata.at("sample_rate_hz"), 1000);
  EXPECT_DOUBLE_EQ(log.sampleRateHz(), 1000.0);
  EXPECT_EQ(log.metadata.at("rig"), "joint prototype, actuators S/N 11 and 12");
  EXPECT_EQ(log.metadata.at("gains"), nlohmann::json::parse(R"({"kp": 632, "kd": 35.7})"));
  EXPECT_EQ(log.metadata.at("kinematics").at("psi"), 1.2);
  EXPECT_EQ(log.metadata.at("preload_n"), 200);
  EXPECT_EQ(log.metadata.at("feedforward"), "true");  // starts with a letter: a string
  EXPECT_EQ(log.metadata.at("started_at"), "2026-11-02T10:15:00Z");  // digit, but not JSON
  EXPECT_EQ(log.metadata.at("notes"), "step of 0.1 rad, operator \"J.B.\"");
  EXPECT_EQ(log.metadata.at("lab_humidity"), 41);  // unknown keys are kept
  ASSERT_EQ(log.columnNames.size(), 11u);
  EXPECT_EQ(log.columnNames.back(), "extra_probe");  // unknown columns are kept
  EXPECT_EQ(log.rowCount(), 5u);
  EXPECT_EQ(log.column("fs1")->at(2), 20.0);   // "+2.0e1"
  EXPECT_EQ(log.column("fs2")->at(2), -0.15);  // "-1.5E-1"
  EXPECT_EQ(log.column("lvdt1")->at(4), 0.00322);
  EXPECT_TRUE(std::isnan(log.column("extra_probe")->at(1)));  // empty field: not recorded
  EXPECT_EQ(log.timing.intervals, 4u);
  EXPECT_EQ(log.timing.offNominal, 0u);
}

TEST(RigLogCsv, IntervalsMoreThanOnePercentOffTheNominalRateAreReportedNotRefused) {
  const RigLog log = readRigLogFile(kData + "offNominalCrlf.csv");  // also \r\n line ends
  EXPECT_EQ(log.column("t")->at(2), 0.0205);
  EXPECT_EQ(log.timing.intervals, 4u);
  EXPECT_EQ(log.timing.offNominal, 2u);  // 10.5 ms and 9.5 ms against 10 ms
  EXPECT_NEAR(log.timing.worstRelativeError, 0.05, 1e-9);
  EXPECT_TRUE(log.timing.worstLine == 6 || log.timing.worstLine == 7);
}

TEST(RigLogCsv, AnEmptyFileIsRefused) {
  const RigLogError e = refusedFile("empty.csv");
  EXPECT_EQ(e.rule(), RigLogRule::EmptyFile);
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(refused("\n  \n").rule(), RigLogRule::EmptyFile);
}

TEST(RigLogCsv, AFileWithoutTheFormatLineFirstIsRefused) {
  const RigLogError e = refusedFile("missingFormat.csv");
  EXPECT_EQ(e.rule(), RigLogRule::MissingFormatLine);
  EXPECT_EQ(e.line(), 1u);
  EXPECT_NE(std::string(e.what()).find("missingFormat.csv:1: missing format line"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(refused(kHeader + "0,0,0,0,0,0,0\n").rule(), RigLogRule::MissingFormatLine);
  EXPECT_EQ(refused("# format: rig-log-csv/2\n# sample_rate_hz: 1000\n" + kHeader).rule(),
            RigLogRule::UnsupportedFormat);
}

TEST(RigLogCsv, AMissingRequiredColumnIsRefusedAtTheHeaderLineNamingTheColumn) {
  const RigLogError e = refusedFile("missingColumn.csv");
  EXPECT_EQ(e.rule(), RigLogRule::MissingRequiredColumn);
  EXPECT_EQ(e.line(), 3u);
  EXPECT_NE(std::string(e.what()).find("'lvdt2'"), std::string::npos) << e.what();
}

TEST(RigLogCsv, ANonNumericFieldIsRefusedNamingLineColumnAndText) {
  const RigLogError e = refusedFile("nonNumeric.csv");
  EXPECT_EQ(e.rule(), RigLogRule::NonNumericField);
  EXPECT_EQ(e.line(), 5u);
  EXPECT_EQ(e.column(), 5u);
  EXPECT_EQ(e.columnName(), "lvdt2");
  EXPECT_NE(std::string(e.what()).find(":5: column 5 (lvdt2): non-numeric field: '0.0031x'"),
            std::string::npos)
      << e.what();
  for (const char* bad : {"nan", "inf", "1,5", "0x10", "1e", "--1", "1 2"}) {
    const std::string text = kHead + kHeader + "0,0,0,0,0,0," + bad + "\n";
    const RigLogError f = refused(text);
    EXPECT_TRUE(f.rule() == RigLogRule::NonNumericField || f.rule() == RigLogRule::WrongFieldCount)
        << bad << ": " << f.what();
  }
}

TEST(RigLogCsv, TimeThatIsNotStrictlyIncreasingIsRefused) {
  const RigLogError e = refusedFile("timeNotIncreasing.csv");
  EXPECT_EQ(e.rule(), RigLogRule::TimeNotIncreasing);
  EXPECT_EQ(e.line(), 6u);
  EXPECT_EQ(e.columnName(), "t");
  const RigLogError empty = refused(kHead + kHeader + ",0,0,0,0,0,0\n");
  EXPECT_EQ(empty.rule(), RigLogRule::EmptyTime);
}

TEST(RigLogCsv, ATruncatedLastLineIsRefusedButAMissingFinalLineEndIsNot) {
  const RigLogError e = refusedFile("truncatedLastLine.csv");
  EXPECT_EQ(e.rule(), RigLogRule::TruncatedLastLine);
  EXPECT_EQ(e.line(), 6u);
  EXPECT_EQ(refused(kHead + kHeader + "0,0,0\n0.001,0,0,0,0,0,0\n").rule(),
            RigLogRule::WrongFieldCount);
  EXPECT_EQ(parse(kHead + kHeader + "0,0,0,0,0,0,0").rowCount(), 1u);
}

TEST(RigLogCsv, BadMetadataAndHeadersAreRefusedWithTheirRule) {
  EXPECT_EQ(refused("# format: rig-log-csv/1\n" + kHeader).rule(), RigLogRule::MissingSampleRate);
  EXPECT_EQ(refused("# format: rig-log-csv/1\n# sample_rate_hz: -5\n" + kHeader).rule(),
            RigLogRule::MissingSampleRate);
  EXPECT_EQ(refused(kHead + "# gains: {\"kp\": \n" + kHeader).rule(), RigLogRule::BadMetadata);
  EXPECT_EQ(refused(kHead + "# no colon here\n" + kHeader).rule(), RigLogRule::BadMetadata);
  EXPECT_EQ(refused(kHead + "# rig: a\n# rig: b\n" + kHeader).rule(), RigLogRule::BadMetadata);
  EXPECT_EQ(refused(kHead).rule(), RigLogRule::MissingHeader);
  const RigLogError dup = refused(kHead + "t,f1_cmd,f2_cmd,lvdt1,lvdt2,fs1,fs2,fs1\n");
  EXPECT_EQ(dup.rule(), RigLogRule::BadHeader);
  EXPECT_EQ(dup.column(), 8u);
  EXPECT_EQ(refused(kHead + kHeader + "0,0,0,0,0,0,0\n# late: 1\n").rule(),
            RigLogRule::BadMetadata);
}

TEST(RigLogCsv, WritingThenParsingGivesBackEveryValueBitForBitAndTheMetadata) {
  RigLog log;
  log.metadata = {{"format", "rig-log-csv/1"},
                  {"sample_rate_hz", 1000},
                  {"rig", "bench rig"},
                  {"gains", {{"kp", 632}, {"kd", 35.7}}},
                  {"started_at", "2026-12-13T21:00:00.000Z"},
                  {"preload_n", 199.99999999999997}};
  log.columnNames = {"t", "f1_cmd", "f2_cmd", "lvdt1", "lvdt2", "fs1", "fs2", "probe"};
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  log.columns.assign(log.columnNames.size(), {});
  for (std::size_t r = 0; r < 500; ++r) {
    log.columns[0].push_back(0.001 * static_cast<double>(r));
    for (std::size_t c = 1; c < log.columnNames.size(); ++c) {
      double v = u(random) * std::pow(10.0, static_cast<double>(r % 40) - 20.0);
      if (r % 50 == c) v = std::numeric_limits<double>::quiet_NaN();
      if (r == 7) v = std::numeric_limits<double>::denorm_min();
      log.columns[c].push_back(v);
    }
  }
  std::stringstream text;
  writeRigLog(log, text);
  const RigLog back = parseRigLog(text, "written");
  EXPECT_EQ(back.metadata, log.metadata);
  EXPECT_EQ(back.columnNames, log.columnNames);
  for (std::size_t c = 0; c < log.columns.size(); ++c) {
    for (std::size_t r = 0; r < log.rowCount(); ++r) {
      const double a = log.columns[c][r], b = back.columns[c][r];
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << c << "," << r;
    }
  }
}

TEST(RigLogCsv, TheWriterRefusesWhatCouldNotBeReadBack) {
  RigLog log;
  log.metadata = {{"sample_rate_hz", 1000}};
  log.columnNames = {"t", "a,b"};
  log.columns = {{0.0}, {1.0}};
  std::ostringstream out;
  EXPECT_THROW(writeRigLog(log, out), std::invalid_argument);
  log.columnNames = {"t", "b"};
  log.columns = {{0.0}, {1.0, 2.0}};
  EXPECT_THROW(writeRigLog(log, out), std::invalid_argument);
  log.columns = {{0.0}, {1.0}};
  log.metadata["rig"] = "42";  // a string that would read back as the number 42
  EXPECT_THROW(writeRigLog(log, out), std::invalid_argument);
}

// Issue 12: inputs found by fuzzing that were accepted or crashed the reader. Each file of
// tests/data/db/bad/ is refused with its rule, its line and, where it is one field, its column.
TEST(RigLogCsv, EveryFileOfTheBadCorpusIsRefusedNamingItsRuleLineAndColumn) {
  struct Case {
    const char* file;
    RigLogRule rule;
    std::size_t line;
    std::size_t column;
  };
  const Case cases[] = {
      {"plusMinusNumber.csv", RigLogRule::NonNumericField, 5, 2},
      {"leadingSpaceNumber.csv", RigLogRule::NonNumericField, 5, 3},
      {"leadingTabNumber.csv", RigLogRule::NonNumericField, 5, 4},
      {"invalidUtf8.csv", RigLogRule::InvalidUtf8, 3, 0},
      {"startedAtYesterday.csv", RigLogRule::BadMetadata, 3, 0},
      {"deeplyNestedJson.csv", RigLogRule::TooLarge, 3, 0},
      {"hugeMetadataValue.csv", RigLogRule::TooLarge, 3, 0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const RigLogError e = refusedFile(std::string("bad/") + c.file);
    EXPECT_EQ(e.rule(), c.rule) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.column(), c.column) << e.what();
  }
}

TEST(RigLogCsv, ANumberWithSpacesOrTwoSignsIsNotANumberOfTheFormat) {
  for (const char* field : {"+-1", "-+1", " 1", "1 ", "\t1", "1\t", " ", "++1", "--1"}) {
    SCOPED_TRACE(field);
    const RigLogError e = refused(kHead + kHeader + "0," + field + ",0,0,0,0,0\n");
    EXPECT_EQ(e.rule(), RigLogRule::NonNumericField);
    EXPECT_EQ(e.column(), 2u);
  }
  // What the format allows stays allowed: one sign, exponents, an empty field.
  const RigLog log = parse(kHead + kHeader + "0,+1.5e1,-2E-1,.5,,0,0\n");
  EXPECT_EQ(log.column("f1_cmd")->at(0), 15.0);
  EXPECT_EQ(log.column("f2_cmd")->at(0), -0.2);
  EXPECT_EQ(log.column("lvdt1")->at(0), 0.5);
  EXPECT_TRUE(std::isnan(log.column("lvdt2")->at(0)));
}

TEST(RigLogCsv, InvalidUtf8IsRefusedWithTheLineAndTheByte) {
  const RigLogError e = refused(kHead + "# notes: ok\n# rig: a\xC3(b\n" + kHeader);
  EXPECT_EQ(e.rule(), RigLogRule::InvalidUtf8);
  EXPECT_EQ(e.line(), 4u);
  EXPECT_NE(std::string(e.what()).find("byte 9"), std::string::npos) << e.what();
  // Overlong '/' (C0 AF), a UTF-16 surrogate (ED A0 80) and a code point above U+10FFFF.
  for (const char* bad : {"\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80"}) {
    EXPECT_EQ(refused(kHead + "# rig: " + bad + "\n" + kHeader).rule(), RigLogRule::InvalidUtf8);
  }
  // Valid multi-byte text is kept as written.
  const RigLog log = parse(kHead + "# rig: caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x94\xA7\n" + kHeader);
  EXPECT_EQ(log.metadata.at("rig"), "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x94\xA7");
}

TEST(RigLogCsv, StartedAtMustBeAnIso8601Time) {
  for (const char* good : {"2026-11-02", "2026-11-02T10:15", "2026-11-02T10:15:00Z",
                           "2026-11-02 10:15:00.250+01:00", "2026-11-02T10:15:59-05:30"}) {
    SCOPED_TRACE(good);
    EXPECT_EQ(parse(kHead + "# started_at: " + good + "\n" + kHeader).metadata.at("started_at"),
              good);
  }
  for (const char* bad : {"yesterday", "2026-13-02", "2026-11-02T25:00", "2026-11-02T10:15Z+",
                          "2026/11/02", "20261102", "2026-11-02T10:15:00.Z"}) {
    SCOPED_TRACE(bad);
    const RigLogError e = refused(kHead + "# started_at: " + bad + "\n" + kHeader);
    EXPECT_EQ(e.rule(), RigLogRule::BadMetadata);
    EXPECT_EQ(e.line(), 3u);
  }
}

TEST(RigLogCsv, JsonNestedBeyondTheLimitIsRefusedWithoutExhaustingTheStack) {
  // 80,000 levels crashed the reader (stack overflow) before the limit.
  const std::string deep = std::string(80000, '[') + std::string(80000, ']');
  const RigLogError e = refused(kHead + "# gains: " + deep + "\n" + kHeader);
  EXPECT_EQ(e.rule(), RigLogRule::TooLarge);
  EXPECT_EQ(e.line(), 3u);
  // At the limit the value is read; brackets inside strings do not count.
  const std::string atLimit =
      std::string(kRigLogMaxJsonDepth, '[') + std::string(kRigLogMaxJsonDepth, ']');
  EXPECT_TRUE(
      parse(kHead + "# gains: " + atLimit + "\n" + kHeader).metadata.at("gains").is_array());
  const std::string quoted = "{\"a\": \"" + std::string(100, '[') + "\\\"\"}";
  EXPECT_TRUE(
      parse(kHead + "# gains: " + quoted + "\n" + kHeader).metadata.at("gains").is_object());
}

TEST(RigLogCsv, ALastLineWithoutItsLineEndIsTakenWithAWarningNamingItsLastField) {
  const RigLog log = readRigLogFile(kData + "lastLineWithoutLineEnd.csv");
  EXPECT_EQ(log.rowCount(), 2u);
  EXPECT_EQ(log.column("fs2")->at(1), 26.0);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_NE(log.warnings[0].find("line 5"), std::string::npos) << log.warnings[0];
  EXPECT_NE(log.warnings[0].find("'26'"), std::string::npos) << log.warnings[0];
  EXPECT_TRUE(parse(kHead + kHeader + "0,0,0,0,0,0,0\n").warnings.empty());
}

std::uint64_t bitsOf(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

// The reader's own decimal path (plain decimals up to 15 significant digits) and std::from_chars
// (everything else) must both give the correctly rounded double: strtod is the oracle.
TEST(RigLogCsv, DecimalFieldsReadBitForBitAsStrtodReadsThem) {
  std::mt19937_64 random(20261217);
  std::vector<std::string> texts = {"0",
                                    "-0",
                                    "0.0",
                                    "-0.000",
                                    ".5",
                                    "-.25",
                                    "5.",
                                    "007.5",
                                    "1e3",
                                    "-2.5E-7",
                                    "0.1",
                                    "0.3",
                                    "9007199254740993",
                                    "123456789012345",
                                    "1234567890123456",
                                    "0.0000000000000000000001",
                                    "0.00000000000000000000001",
                                    "+12.5"};
  for (int i = 0; i < 20000; ++i) {
    const int digits = 1 + static_cast<int>(random() % 18);
    std::string d;
    for (int k = 0; k < digits; ++k) d += static_cast<char>('0' + random() % 10);
    const std::size_t point = random() % (d.size() + 1);
    std::string text = (random() % 2 ? "-" : "") + d.substr(0, point) + "." + d.substr(point);
    if (point == d.size() && random() % 2) text.pop_back();  // no point at all
    if (random() % 8 == 0) text = "0.000" + d;               // leading zeros
    if (random() % 16 == 0) text += "e" + std::to_string(static_cast<int>(random() % 40) - 20);
    texts.push_back(text);
  }
  std::string csv = kHead + kHeader;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    csv += std::to_string(i) + "," + texts[i] + ",0,0,0,0,0\n";
  }
  const RigLog log = parse(csv);
  ASSERT_EQ(log.rowCount(), texts.size());
  const std::vector<double>& f1 = *log.column("f1_cmd");
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const double expected = std::strtod(texts[i].c_str(), nullptr);
    EXPECT_EQ(bitsOf(f1[i]), bitsOf(expected)) << "'" << texts[i] << "': " << f1[i];
  }
}

// readRigLogFile maps a regular file instead of reading it as a stream: the same file must
// give the same log either way, also with CRLF line ends, blank lines, a byte order mark and
// a missing last line end; and a refused file the same error.
TEST(RigLogCsv, AMappedFileGivesWhatItsTextParsedAsAStreamGives) {
  test::TempDir dir;
  const std::string texts[] = {
      "\xEF\xBB\xBF" + kHead + "# rig: b\xC3\xBChne\r\n" + kHeader + "0,1.5,-2,3,4,5,6\r\n\r\n" +
          "  \t\n0.001,,7e-3,0.25,0,0,0\n0.003,1,2,3,4,5,26.27",
      kHead + kHeader + "0,1,2,3,4,5,6\n0.001,1,2,x,4,5,6\n",
      kHead + kHeader,
  };
  for (const std::string& text : texts) {
    const std::string path = dir.file("mapped.csv");
    {
      std::ofstream out(path, std::ios::binary);
      out << text;
    }
    std::string streamError, fileError;
    RigLog fromStream, fromFile;
    try {
      fromStream = parse(text);
    } catch (const RigLogError& e) {
      streamError = std::string(e.what()).substr(std::string("mem.csv").size());
    }
    try {
      fromFile = readRigLogFile(path);
    } catch (const RigLogError& e) {
      fileError = std::string(e.what()).substr(path.size());
    }
    EXPECT_EQ(fileError, streamError);
    EXPECT_EQ(fromFile.metadata, fromStream.metadata);
    EXPECT_EQ(fromFile.columnNames, fromStream.columnNames);
    ASSERT_EQ(fromFile.columns.size(), fromStream.columns.size());
    for (std::size_t c = 0; c < fromFile.columns.size(); ++c) {
      ASSERT_EQ(fromFile.columns[c].size(), fromStream.columns[c].size());
      for (std::size_t r = 0; r < fromFile.columns[c].size(); ++r) {
        EXPECT_EQ(bitsOf(fromFile.columns[c][r]), bitsOf(fromStream.columns[c][r]));
      }
    }
    EXPECT_EQ(fromFile.warnings, fromStream.warnings);
    EXPECT_EQ(fromFile.timing.worstLine, fromStream.timing.worstLine);
  }
  // The first text, checked by value: 3 rows (blank lines skipped), the empty field NaN.
  const RigLog first = parse(texts[0]);
  ASSERT_EQ(first.rowCount(), 3u);
  EXPECT_TRUE(std::isnan(first.column("f1_cmd")->at(1)));
  EXPECT_EQ(first.column("f2_cmd")->at(1), 0.007);
  EXPECT_EQ(first.column("fs2")->at(2), 26.27);
  EXPECT_EQ(first.metadata.at("rig"), "b\xC3\xBChne");
}

}  // namespace
}  // namespace rigbench::db
