#include "db/rigLogCsv.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <istream>
#include <limits>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>
#include <string_view>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/common/jsonNesting.h"
#include "db/runTypes.h"

namespace rigbench::db {

const std::vector<std::string>& rigLogRequiredColumns() {
  static const std::vector<std::string> columns = {"t",     "f1_cmd", "f2_cmd", "lvdt1",
                                                   "lvdt2", "fs1",    "fs2"};
  return columns;
}

std::string rigLogColumnUnit(const std::string& column) {
  static const std::map<std::string, std::string> units = {{"t", "s"},
                                                           {"f1_cmd", "N"},
                                                           {"f2_cmd", "N"},
                                                           {"lvdt1", "m"},
                                                           {"lvdt2", "m"},
                                                           {"fs1", "N"},
                                                           {"fs2", "N"},
                                                           {"gamma_des", "rad"},
                                                           {"gamma_des_dot", "rad/s"},
                                                           {"gamma_des_ddot", "rad/s^2"},
                                                           {"gamma", "rad"},
                                                           {"tau_cmd", "N m"},
                                                           {"i1", "A"},
                                                           {"i2", "A"},
                                                           {"i1_cmd", "A"},
                                                           {"i2_cmd", "A"},
                                                           {"contact", ""}};
  const auto it = units.find(column);
  return it == units.end() ? std::string() : it->second;
}

const std::vector<double>* RigLog::column(const std::string& name) const {
  for (std::size_t c = 0; c < columnNames.size() && c < columns.size(); ++c) {
    if (columnNames[c] == name) return &columns[c];
  }
  return nullptr;
}

double RigLog::sampleRateHz() const {
  const auto it = metadata.find("sample_rate_hz");
  if (it == metadata.end() || !it->second.is_number() || !(it->second.get<double>() > 0.0)) {
    throw std::invalid_argument(
        "RigLog.metadata.sample_rate_hz = " +
        (it == metadata.end() ? std::string("(absent)") : it->second.dump()) +
        ": must be a number > 0");
  }
  return it->second.get<double>();
}

const char* toString(RigLogRule rule) {
  switch (rule) {
    case RigLogRule::EmptyFile:
      return "empty file";
    case RigLogRule::MissingFormatLine:
      return "missing format line";
    case RigLogRule::UnsupportedFormat:
      return "unsupported format";
    case RigLogRule::BadMetadata:
      return "bad metadata line";
    case RigLogRule::MissingSampleRate:
      return "missing or invalid sample_rate_hz";
    case RigLogRule::MissingHeader:
      return "missing header line";
    case RigLogRule::BadHeader:
      return "bad column name";
    case RigLogRule::MissingRequiredColumn:
      return "missing required column";
    case RigLogRule::WrongFieldCount:
      return "wrong number of fields";
    case RigLogRule::TruncatedLastLine:
      return "truncated last line";
    case RigLogRule::NonNumericField:
      return "non-numeric field";
    case RigLogRule::EmptyTime:
      return "empty time field";
    case RigLogRule::TimeNotIncreasing:
      return "time not strictly increasing";
    case RigLogRule::InvalidUtf8:
      return "not UTF-8 text";
    case RigLogRule::TooLarge:
      return "metadata value too large";
  }
  return "unknown rule";
}

namespace {
std::string errorText(const std::string& source, std::size_t line, std::size_t column,
                      const std::string& columnName, RigLogRule rule, const std::string& detail) {
  std::ostringstream m;
  m << source << ':' << line << ": ";
  if (column > 0) m << "column " << column << " (" << columnName << "): ";
  m << toString(rule);
  if (!detail.empty()) m << ": " << detail;
  return m.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// The fields of a line as written (not trimmed: a number with spaces around it is not a number
/// of the format).
std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

/// Splits a line at its commas into `fields` (resized once by the caller to the header's width,
/// views into `line`); returns how many fields the line has, filling only the first
/// fields->size() of them. Indexing instead of push_back: the parse of a 10-minute file spent a
/// third of its time in push_back's store of each view.
std::size_t splitFieldViews(std::string_view line, std::vector<std::string_view>* fields) {
  const std::size_t capacity = fields->size();
  std::string_view* out = fields->data();
  const char* p = line.data();
  const char* const end = p + line.size();
  std::size_t n = 0;
  while (true) {
    // A field is a few characters: a plain loop beats a call of memchr per field.
    const char* stop = p;
    while (stop != end && *stop != ',') ++stop;
    if (n < capacity) out[n] = std::string_view(p, static_cast<std::size_t>(stop - p));
    ++n;
    if (stop == end) return n;
    p = stop + 1;
  }
}

/// The common case of a logged value, a plain decimal "-123.4567" of at most 15 significant
/// digits, without std::from_chars: the digits form an integer m < 2^53 and the value is
/// m / 10^k with k <= 22, two doubles held exactly, so the one division rounds correctly and
/// gives from_chars's double bit for bit (Clinger's fast path). False (nothing decided) for any
/// other text, which from_chars then reads.
bool parsePlainDecimal(const char* p, const char* end, double* value) {
  static constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                            1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                            1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  std::uint64_t mantissa = 0;
  int digits = 0;
  int fraction = -1;  // digits after the point; -1 before a point
  bool anyDigit = false;
  for (; p != end; ++p) {
    const unsigned d = static_cast<unsigned>(*p) - '0';
    if (d <= 9) {
      anyDigit = true;
      // Leading zeros carry no significant digit (0.000123 has 3).
      if (mantissa != 0 || d != 0) ++digits;
      mantissa = mantissa * 10 + d;
      if (fraction >= 0) ++fraction;
      if (digits > 15 || fraction > 22) return false;
    } else if (*p == '.' && fraction < 0) {
      fraction = 0;
    } else {
      return false;  // an exponent, a second point, anything else
    }
  }
  if (!anyDigit) return false;  // "", "-", "." and "-." are no numbers (from_chars decides)
  const double magnitude =
      static_cast<double>(mantissa) / kPowersOfTen[fraction < 0 ? 0 : fraction];
  *value = negative ? -magnitude : magnitude;
  return true;
}

/// Parses a finite decimal number (optional sign, exponent allowed); false for anything else.
bool parseNumber(std::string_view text, double* value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && *begin == '-') return false;  // "+-1" is no number
  }
  if (begin == end) return false;
  // from_chars also takes "inf" and "nan"; the format wants decimal numbers only.
  const char c = *begin == '-' && begin + 1 != end ? begin[1] : *begin;
  if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.')) return false;
  if (parsePlainDecimal(begin, end, value)) return true;
  const auto result = std::from_chars(begin, end, *value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(*value);
}

/// Length of the valid UTF-8 prefix of `text` (text.size() when all of it is valid): no
/// overlong forms, no surrogates, nothing above U+10FFFF.
std::size_t validUtf8Prefix(std::string_view text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = b[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n || b[i + 1] < lo || b[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k) {
      if (b[i + k] < 0x80 || b[i + k] > 0xBF) return i;
    }
    i += len;
  }
  return n;
}

/// The metadata value rule of the format.
bool parseMetadataValue(const std::string& text, nlohmann::json* value, std::string* problem) {
  const char first = text.empty() ? '\0' : text[0];
  if (first == '{' || first == '[') {
    *value = nlohmann::json::parse(text, nullptr, false);
    if (value->is_discarded()) {
      *problem = "value '" + text + "' starts with '" + first + "' but is not valid JSON";
      return false;
    }
    return true;
  }
  if (std::isdigit(static_cast<unsigned char>(first)) || first == '-' || first == '+') {
    // A number (JSON); text such as a date that merely starts with a digit stays a string.
    *value = nlohmann::json::parse(text, nullptr, false);
    if (!value->is_discarded()) return true;
  }
  *value = text;
  return true;
}

struct Line {
  std::size_t number;
  std::string_view text;  // into the parser's copy of the input
};
}  // namespace

RigLogError::RigLogError(const std::string& source, std::size_t line, std::size_t column,
                         std::string columnName, RigLogRule rule, const std::string& detail)
    : std::runtime_error(errorText(source, line, column, columnName, rule, detail)),
      line_(line),
      column_(column),
      columnName_(std::move(columnName)),
      rule_(rule) {}

RigLog parseRigLog(std::istream& in, const std::string& sourceName) {
  std::string content;
  {
    // A file's size is known: one allocation and one read (a pipe is read in blocks).
    const std::istream::pos_type here = in.tellg();
    if (here != std::istream::pos_type(-1) && in.seekg(0, std::ios::end)) {
      const std::istream::pos_type size = in.tellg();
      in.seekg(here);
      if (size != std::istream::pos_type(-1) && size >= here) {
        content.reserve(static_cast<std::size_t>(size - here));
      }
    }
    in.clear();
    char buffer[65536];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
      content.append(buffer, static_cast<std::size_t>(in.gcount()));
    }
  }
  return parseRigLogText(content, sourceName);
}

namespace {
/// True when no byte of `text` has its high bit set (plain ASCII, valid UTF-8 as it is); eight
/// bytes at a time, so that a file of numbers is checked at memory speed.
bool isAscii(std::string_view text) {
  const char* p = text.data();
  const char* const end = p + text.size();
  std::uint64_t any = 0;
  for (; end - p >= 8; p += 8) {
    std::uint64_t word;
    std::memcpy(&word, p, sizeof word);
    any |= word;
  }
  for (; p != end; ++p) any |= static_cast<unsigned char>(*p);
  return (any & 0x8080808080808080ULL) == 0;
}

/// Makes the pages of fresh memory present in one call instead of one page fault each (13,000
/// faults for the columns of a 10-minute file, a third of the parse on this virtual machine).
/// Only a hint: nothing happens where the kernel lacks MADV_POPULATE_WRITE (Linux < 5.14).
void prefault(void* data, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) / page * page;
  if (end > begin) {
    ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

/// The non-blank lines of a text in order, with their 1-based numbers; "\r\n" line ends and a
/// UTF-8 byte order mark at the start are taken off.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) { advance(); }
  bool done() const { return !has_; }
  const Line& current() const { return current_; }
  /// Text after the current line (for counting the lines left).
  std::string_view rest() const { return text_.substr(std::min(start_, text_.size())); }
  void advance() {
    has_ = false;
    while (start_ < text_.size()) {
      auto end = text_.find('\n', start_);
      if (end == std::string_view::npos) end = text_.size();
      ++number_;
      std::string_view line = text_.substr(start_, end - start_);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (number_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
      start_ = end + 1;
      // A line of numbers starts with a digit; only other lines need the blank test.
      const char first = line.empty() ? ' ' : line[0];
      if ((first != ' ' && first != '\t') || line.find_first_not_of(" \t") != std::string::npos) {
        current_ = {number_, line};
        has_ = true;
        return;
      }
    }
  }

 private:
  std::string_view text_;
  std::size_t start_ = 0;
  std::size_t number_ = 0;
  Line current_{0, {}};
  bool has_ = false;
};
}  // namespace

RigLog parseRigLogText(std::string_view content, const std::string& sourceName) {
  const bool endsWithNewline = !content.empty() && content.back() == '\n';
  // Every line is UTF-8, checked before anything else (so that the first problem reported is
  // the same whatever the rest of the file holds); a file of plain ASCII needs no line walk.
  const bool bom = content.substr(0, 3) == "\xEF\xBB\xBF";
  if (!isAscii(content.substr(bom ? 3 : 0))) {
    std::size_t number = 0;
    std::size_t start = 0;
    while (start < content.size()) {
      auto end = content.find('\n', start);
      if (end == std::string_view::npos) end = content.size();
      ++number;
      std::string_view text = content.substr(start, end - start);
      if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
      if (number == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM
      if (const std::size_t valid = validUtf8Prefix(text); valid != text.size()) {
        std::ostringstream d;
        d << "byte " << valid + 1 << " of the line (0x" << std::hex << std::uppercase
          << static_cast<unsigned>(static_cast<unsigned char>(text[valid]))
          << ") does not begin or continue a UTF-8 character";
        throw RigLogError(sourceName, number, 0, "", RigLogRule::InvalidUtf8, d.str());
      }
      start = end + 1;
    }
  }
  LineReader lines(content);
  auto fail = [&](std::size_t line, std::size_t column, const std::string& name, RigLogRule rule,
                  const std::string& detail) {
    throw RigLogError(sourceName, line, column, name, rule, detail);
  };
  if (lines.done()) fail(1, 0, "", RigLogRule::EmptyFile, "no lines");

  RigLog log;
  std::size_t next = 0;  // metadata lines read
  std::size_t lastNumber = 0;
  std::size_t sampleRateLine = 0;
  for (; !lines.done() && lines.current().text[0] == '#'; ++next, lines.advance()) {
    const Line& l = lines.current();
    lastNumber = l.number;
    const std::string body(l.text.substr(1));
    const auto colon = body.find(':');
    const std::string key =
        colon == std::string::npos ? std::string() : trim(body.substr(0, colon));
    if (key.empty()) {
      if (next == 0)
        fail(l.number, 0, "", RigLogRule::MissingFormatLine,
             "the first line must be '# format: rig-log-csv/1'");
      fail(l.number, 0, "", RigLogRule::BadMetadata,
           "'" + std::string(l.text) + "' is not '# key: value'");
    }
    if (next == 0 && key != "format") {
      fail(l.number, 0, "", RigLogRule::MissingFormatLine,
           "the first line must be '# format: rig-log-csv/1', found key '" + key + "'");
    }
    const std::string valueText = trim(body.substr(colon + 1));
    if (valueText.size() > kRigLogMaxMetadataBytes) {
      fail(l.number, 0, "", RigLogRule::TooLarge,
           "key '" + key + "': the value has " + std::to_string(valueText.size()) +
               " bytes, at most " + std::to_string(kRigLogMaxMetadataBytes) + " are read");
    }
    if (firstDeeperThan(valueText, kRigLogMaxJsonDepth) != std::string_view::npos) {
      fail(l.number, 0, "", RigLogRule::TooLarge,
           "key '" + key + "': JSON nested deeper than " + std::to_string(kRigLogMaxJsonDepth) +
               " levels");
    }
    nlohmann::json value;
    std::string problem;
    if (!parseMetadataValue(valueText, &value, &problem)) {
      problem.insert(0, "key '" + key + "': ");
      fail(l.number, 0, "", RigLogRule::BadMetadata, problem);
    }
    if (!log.metadata.emplace(key, value).second) {
      fail(l.number, 0, "", RigLogRule::BadMetadata, "key '" + key + "' appears twice");
    }
    if (key == "format" && !(value.is_string() && value.get<std::string>() == kRigLogFormat)) {
      fail(l.number, 0, "", RigLogRule::UnsupportedFormat,
           "format is " + value.dump() + ", this reader knows " + kRigLogFormat);
    }
    if (key == "sample_rate_hz") sampleRateLine = l.number;
    if (key == "started_at" && !(value.is_string() && isIso8601(value.get<std::string>()))) {
      fail(l.number, 0, "", RigLogRule::BadMetadata,
           "started_at = '" + valueText +
               "': must be an ISO 8601 time such as 2026-11-02T10:15:00Z");
    }
  }
  if (next == 0) {
    fail(lines.current().number, 0, "", RigLogRule::MissingFormatLine,
         "the first line must be '# format: rig-log-csv/1'");
  }
  if (lines.done()) {
    fail(lastNumber + 1, 0, "", RigLogRule::MissingHeader, "no column names after the metadata");
  }
  double rate = 0.0;
  try {
    rate = log.sampleRateHz();
  } catch (const std::invalid_argument&) {
    const auto it = log.metadata.find("sample_rate_hz");
    fail(sampleRateLine > 0 ? sampleRateLine : lines.current().number, 0, "",
         RigLogRule::MissingSampleRate,
         it == log.metadata.end()
             ? std::string("metadata key sample_rate_hz is required")
             : "sample_rate_hz = " + it->second.dump() + ": must be a number > 0");
  }

  // Header.
  const Line header = lines.current();
  lines.advance();
  log.columnNames = splitFields(std::string(header.text));
  for (std::string& name : log.columnNames) name = trim(name);  // "t, f1_cmd" names t and f1_cmd
  std::set<std::string> seen;
  for (std::size_t c = 0; c < log.columnNames.size(); ++c) {
    const std::string& name = log.columnNames[c];
    if (name.empty()) fail(header.number, c + 1, name, RigLogRule::BadHeader, "empty column name");
    if (!seen.insert(name).second) {
      fail(header.number, c + 1, name, RigLogRule::BadHeader, "column name appears twice");
    }
  }
  for (const std::string& required : rigLogRequiredColumns()) {
    if (!seen.count(required)) {
      fail(header.number, 0, "", RigLogRule::MissingRequiredColumn,
           "column '" + required + "' is required");
    }
  }
  std::size_t timeColumn = 0;
  while (log.columnNames[timeColumn] != "t") ++timeColumn;

  // Rows.
  const std::size_t width = log.columnNames.size();
  log.columns.assign(width, {});
  {
    // At most one row per line end left (blank lines are fewer rows): one allocation a column.
    const std::string_view rest = lines.done() ? std::string_view() : lines.rest();
    const std::size_t rows = (lines.done() ? 0 : 1) +
                             static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\n'));
    for (auto& column : log.columns) {
      column.reserve(rows);
      prefault(column.data(), column.capacity() * sizeof(double));
    }
  }
  const double nominal = 1.0 / rate;
  double previousT = 0.0;
  std::vector<std::string_view> fields(width);
  // Rows are parsed into a small column-major block that is appended to the columns every
  // kBlockRows rows: the columns' storage starts at the same offset in its pages, so eleven
  // columns written a value at a time compete for the same cache sets (measured: half the parse).
  constexpr std::size_t kBlockRows = 64;
  std::vector<double> block(kBlockRows * width);
  std::size_t blockRows = 0;
  const auto flush = [&] {
    for (std::size_t c = 0; c < width; ++c) {
      const double* first = block.data() + c * kBlockRows;
      log.columns[c].insert(log.columns[c].end(), first, first + blockRows);
    }
    blockRows = 0;
  };
  bool firstRow = true;
  Line l{0, {}};
  for (; !lines.done(); firstRow = false) {
    if (blockRows == kBlockRows) flush();
    l = lines.current();
    lines.advance();
    if (l.text[0] == '#') {
      fail(l.number, 0, "", RigLogRule::BadMetadata, "metadata line after the header");
    }
    const std::size_t fieldCount = splitFieldViews(l.text, &fields);
    if (fieldCount != width) {
      const bool last = lines.done();
      const bool truncated = last && !endsWithNewline && fieldCount < width;
      fail(l.number, 0, "", truncated ? RigLogRule::TruncatedLastLine : RigLogRule::WrongFieldCount,
           std::to_string(fieldCount) + " fields, the header has " + std::to_string(width) +
               (truncated ? " (and the file ends without a line end)" : ""));
    }
    for (std::size_t c = 0; c < width; ++c) {
      double value = std::numeric_limits<double>::quiet_NaN();
      if (!fields[c].empty() && !parseNumber(fields[c], &value)) {
        const bool spaced = fields[c].find_first_of(" \t") != std::string::npos;
        fail(l.number, c + 1, log.columnNames[c], RigLogRule::NonNumericField,
             "'" + std::string(fields[c]) + "' is not a finite decimal number" +
                 (spaced ? std::string(" (a number is written without spaces or tabs)")
                         : std::string(" (leave the field empty for 'not recorded')")));
      }
      block[c * kBlockRows + blockRows] = value;
    }
    const double t = block[timeColumn * kBlockRows + blockRows];
    ++blockRows;
    if (std::isnan(t)) {
      fail(l.number, timeColumn + 1, "t", RigLogRule::EmptyTime, "every row needs a time");
    }
    if (!firstRow) {
      if (!(t > previousT)) {
        std::ostringstream d;
        d.precision(17);
        d << "t = " << t << " after t = " << previousT;
        fail(l.number, timeColumn + 1, "t", RigLogRule::TimeNotIncreasing, d.str());
      }
      const double relative = std::abs((t - previousT) - nominal) / nominal;
      ++log.timing.intervals;
      if (relative > 0.01) ++log.timing.offNominal;
      if (relative > log.timing.worstRelativeError) {
        log.timing.worstRelativeError = relative;
        log.timing.worstLine = l.number;
      }
    }
    previousT = t;
  }
  flush();
  if (!endsWithNewline && !firstRow) {
    const Line& last = l;
    const auto comma = last.text.rfind(',');
    log.warnings.push_back(
        "line " + std::to_string(last.number) +
        ": the file ends without a line end, so its last field ('" +
        std::string(last.text.substr(comma == std::string::npos ? 0 : comma + 1)) +
        "') may have been cut short");
  }
  return log;
}

RigLog readRigLogFile(const std::string& path) {
  {
    // A regular file is parsed where the kernel keeps it (mapped read-only): no copy of a
    // 60 MB file into fresh memory (read() into a buffer made the parse 1.8 times as long on
    // this machine, where memory bandwidth is the limit). The price: a file that another
    // process cuts short while it is parsed kills the reader with SIGBUS (the database is then
    // unchanged, as after any killed import). Anything else (a pipe, a device) is read as a
    // stream.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat info {};
    if (fd >= 0 && ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode) && info.st_size > 0) {
      const auto size = static_cast<std::size_t>(info.st_size);
      void* mapped = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      ::close(fd);
      if (mapped != MAP_FAILED) {
        struct Unmap {
          void* address;
          std::size_t size;
          ~Unmap() { ::munmap(address, size); }
        } unmap{mapped, size};
        return parseRigLogText(std::string_view(static_cast<const char*>(mapped), size), path);
      }
    } else if (fd >= 0) {
      ::close(fd);
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("rig log " + path + ": cannot open for reading");
  return parseRigLog(in, path);
}

namespace {
void writeNumber(std::ostream& out, double value) {
  if (!std::isfinite(value)) return;  // empty field: not recorded
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);  // shortest round trip
  out.write(text, result.ptr - text);
}

void writeMetadataLine(std::ostream& out, const std::string& key, const nlohmann::json& value) {
  std::string text;
  if (value.is_string()) {
    text = value.get<std::string>();
    for (char& c : text) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    nlohmann::json reread;
    std::string problem;
    if (!parseMetadataValue(trim(text), &reread, &problem) ||
        reread != nlohmann::json(trim(text))) {
      throw std::invalid_argument("RigLog.metadata." + key + " = '" + text +
                                  "': a string that reads back as JSON cannot be written in " +
                                  kRigLogFormat);
    }
  } else {
    text = value.dump();
  }
  out << "# " << key << ": " << text << '\n';
}
}  // namespace

void writeRigLog(const RigLog& log, std::ostream& out, const Progress& progress) {
  if (log.columns.size() != log.columnNames.size()) {
    throw std::invalid_argument("RigLog: " + std::to_string(log.columnNames.size()) +
                                " column names but " + std::to_string(log.columns.size()) +
                                " columns");
  }
  std::set<std::string> seen;
  for (std::size_t c = 0; c < log.columnNames.size(); ++c) {
    const std::string& name = log.columnNames[c];
    if (name.empty() || name.find_first_of(",\r\n") != std::string::npos || trim(name) != name ||
        !seen.insert(name).second) {
      throw std::invalid_argument("RigLog.columnNames[" + std::to_string(c) + "] = '" + name +
                                  "': must be non-empty, unique, without ',' or line ends");
    }
    if (log.columns[c].size() != log.rowCount()) {
      throw std::invalid_argument("RigLog.columns[" + std::to_string(c) + "] (" + name + ") has " +
                                  std::to_string(log.columns[c].size()) + " rows, column 0 has " +
                                  std::to_string(log.rowCount()));
    }
  }
  out << "# format: " << kRigLogFormat << '\n';
  const auto rate = log.metadata.find("sample_rate_hz");
  if (rate != log.metadata.end()) writeMetadataLine(out, rate->first, rate->second);
  for (const auto& [key, value] : log.metadata) {
    if (key == "format" || key == "sample_rate_hz") continue;
    if (key.empty() || key.find_first_of(":\r\n") != std::string::npos || trim(key) != key) {
      throw std::invalid_argument("RigLog.metadata key '" + key +
                                  "': must be non-empty, without ':' or line ends");
    }
    writeMetadataLine(out, key, value);
  }
  for (std::size_t c = 0; c < log.columnNames.size(); ++c) {
    out << (c == 0 ? "" : ",") << log.columnNames[c];
  }
  out << '\n';
  const std::size_t rows = log.rowCount();
  constexpr std::size_t kRowsPerReport = 8192;
  for (std::size_t r = 0; r < rows; ++r) {
    if (r % kRowsPerReport == 0) {
      reportProgress(progress, static_cast<double>(r) / static_cast<double>(rows), "rig-log write");
    }
    for (std::size_t c = 0; c < log.columns.size(); ++c) {
      if (c > 0) out << ',';
      writeNumber(out, log.columns[c][r]);
    }
    out << '\n';
  }
  reportProgress(progress, 1.0, "rig-log write");
}

void writeRigLogFile(const RigLog& log, const std::string& path, const Progress& progress) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("rig log " + path + ": cannot open for writing");
  writeRigLog(log, out, progress);
  out.flush();
  if (!out) throw std::runtime_error("rig log " + path + ": write failed");
}

}  // namespace rigbench::db
