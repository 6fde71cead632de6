// The typed reading of YAML nodes shared by io's file formats (yaml_reader.hpp).

#include "yaml_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string_view>

namespace pathdeform::io {

bool isValidUtf8(std::string_view text, std::size_t* bad_offset) {
  // RFC 3629: shortest forms only, no surrogates (U+D800..U+DFFF), at most U+10FFFF.
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t size = text.size();
  std::size_t i = 0;
  while (i < size) {
    const unsigned char c = p[i];
    std::size_t length = 0;
    unsigned char lo = 0x80, hi = 0xbf;  // range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xc2 && c <= 0xdf) {
      length = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      length = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      length = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    }
    bool ok = length > 0 && i + length <= size;
    for (std::size_t j = 1; ok && j < length; ++j) {
      const unsigned char b = p[i + j];
      ok = j == 1 ? b >= lo && b <= hi : b >= 0x80 && b <= 0xbf;
    }
    if (!ok) {
      if (bad_offset) *bad_offset = i;
      return false;
    }
    i += length;
  }
  return true;
}

namespace yaml {

namespace {

/// Counts the documents of a YAML stream without building them, and finds the token that
/// yaml-cpp 0.7 cannot consume: a ',' outside brackets where a node or a document should
/// start (", a", "- a\n, b", "[a], b"). There its parser reports an empty document forever
/// without advancing, so YAML::LoadAll never returns: a new document starting where the
/// previous one started is that token.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_ > 0 && mark.pos == last_start_.pos) stuck_ = true;
    last_start_ = mark;
    ++documents_;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  int documents() const { return documents_; }
  bool stuck() const { return stuck_; }
  const YAML::Mark& lastStart() const { return last_start_; }

 private:
  int documents_ = 0;
  bool stuck_ = false;
  YAML::Mark last_start_;
};

}  // namespace

/// The text with every byte of an invalid UTF-8 sequence replaced by '?', for messages.
std::string printable(const std::string& text) {
  std::string out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t bad = 0;
    if (isValidUtf8(std::string_view(text).substr(at), &bad)) {
      out += text.substr(at);
      break;
    }
    out += text.substr(at, bad) + "?";
    at += bad + 1;
  }
  return out;
}

std::string readFile(const std::string& file, std::size_t max_bytes, const std::string& field,
                     const std::string& kind) {
  // O_NONBLOCK: opening a FIFO without a writer would block forever; it is refused below
  // with everything else that is not a regular file (a directory, a device, a socket).
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(field, std::string("cannot read file (") + std::strerror(errno) + ")");
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0)
    fail(field, std::string("cannot read file (") + std::strerror(errno) + ")");
  if (!S_ISREG(info.st_mode)) {
    const char* what = S_ISDIR(info.st_mode)    ? "a directory"
                       : S_ISFIFO(info.st_mode) ? "a FIFO"
                       : S_ISCHR(info.st_mode)  ? "a character device"
                       : S_ISBLK(info.st_mode)  ? "a block device"
                       : S_ISSOCK(info.st_mode) ? "a socket"
                                                : "not a regular file";
    fail(field, std::string("cannot read file (") + what + "; " + kind + " is a regular file)");
  }
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes)
    fail(field, "file too large (more than " + std::to_string(max_bytes >> 20) + " MiB)");
  std::string text;
  text.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      fail(field, std::string("cannot read file (") + std::strerror(errno) + ")");
    }
    if (got == 0) break;
    text.append(buffer, static_cast<std::size_t>(got));
    if (text.size() > max_bytes)
      fail(field, "file too large (more than " + std::to_string(max_bytes >> 20) + " MiB)");
  }
  return text;
}

YAML::Node loadDocument(const std::string& text, const std::string& field, bool utf8,
                        const std::string& kind) {
  if (std::size_t bad = 0; utf8 && !isValidUtf8(text, &bad)) {
    const auto line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
    const std::size_t line = 1 + std::size_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(bad), '\n'));
    const std::size_t column = line_start == std::string::npos ? bad + 1 : bad - line_start;
    fail(field, "not valid UTF-8 at line " + std::to_string(line) + ", column " +
                    std::to_string(column) + " (byte " + std::to_string(bad) + "); " + kind +
                    " is UTF-8 text");
  }
  std::vector<YAML::Node> documents;
  try {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    constexpr int kMaxDocuments = 1000;  // only one is allowed: counting further is pointless
    while (counter.documents() < kMaxDocuments && parser.HandleNextDocument(counter) &&
           !counter.stuck()) {
    }
    if (counter.stuck()) {
      const YAML::Mark& at = counter.lastStart();
      const char c = at.pos >= 0 && std::size_t(at.pos) < text.size() ? text[std::size_t(at.pos)] : '?';
      fail(field, "YAML syntax error at line " + std::to_string(at.line + 1) + ", column " +
                       std::to_string(at.column + 1) + ": unexpected '" + oneLine(std::string(1, c)) +
                       "' outside a flow collection");
    }
    if (counter.documents() > 1)
      fail(field, "expected one YAML document (got " +
                       (counter.documents() >= kMaxDocuments ? "at least " : std::string()) +
                       std::to_string(counter.documents()) + ")");
    if (counter.documents() == 1) documents.push_back(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    // yaml-cpp's message may quote the offending character, a newline included.
    if (e.mark.is_null()) fail(field, "YAML syntax error: " + oneLineMessage(e.msg));
    fail(field, "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                     std::to_string(e.mark.column + 1) + ": " + oneLineMessage(e.msg));
  }
  return documents.empty() ? YAML::Node() : documents.front();
}


[[noreturn]] void fail(const std::string& field, const std::string& reason) {
  throw ScenarioError(field + ": " + reason);
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

/// Text for a one-line message: control characters become spaces, long text is cut.
std::string oneLine(std::string text) {
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return text;
}

/// Short, one-line rendering of a node for "(got ...)".
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return "\"" + oneLine(node.Scalar()) + "\"";
    default:
      return "nothing";
  }
}

/// A message from another layer as one line (a MapError names its file: keep it whole).
std::string oneLineMessage(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return text;
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// yaml-cpp tags quoted scalars "!" and plain ones "?".
bool isPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

double toNumber(const YAML::Node& node, const std::string& field) {
  if (!isPlainScalar(node)) {
    std::string hint;
    if (node.IsScalar()) {  // a quoted scalar: say so when the quotes are all that is wrong
      double ignored = 0.0;
      const std::string& text = node.Scalar();
      const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), ignored);
      if (ec == std::errc() && ptr == text.data() + text.size()) hint = "; remove the quotes";
    }
    fail(field, "expected a number (got " + describe(node) + ")" + hint);
  }
  const std::string& text = node.Scalar();
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == ".nan" || lower == ".inf" || lower == "+.inf" || lower == "-.inf")
    fail(field, "not a finite number (got " + text + ")");
  std::string_view view = text;
  if (!view.empty() && view.front() == '+') view.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (ec == std::errc::invalid_argument || ptr != view.data() + view.size())
    fail(field, "expected a number (got " + describe(node) + ")");
  if (ec == std::errc::result_out_of_range) {
    // Overflow is an error; underflow (1e-400) is a tiny number.
    value = std::strtod(std::string(view).c_str(), nullptr);
  }
  if (!std::isfinite(value)) fail(field, "not a finite number (got " + text + ")");
  return value;
}

int toInt(const YAML::Node& node, const std::string& field) {
  const double value = toNumber(node, field);
  if (value != std::floor(value)) fail(field, "expected an integer (got " + node.Scalar() + ")");
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    fail(field, "integer out of range (got " + node.Scalar() + ")");
  return static_cast<int>(value);
}

double toPositive(const YAML::Node& node, const std::string& field) {
  const double value = toNumber(node, field);
  if (!(value > 0.0)) fail(field, "must be positive (got " + node.Scalar() + ")");
  return value;
}

/// A bound as written in messages and docs: 1e-4, 0.5, 1e6.
std::string boundText(double value) {
  char buffer[32];
  if (value != 0.0 && (std::abs(value) < 1e-3 || std::abs(value) >= 1e5)) {
    std::snprintf(buffer, sizeof buffer, "%.5e", value);
    std::string text = buffer;  // 1.00000e-04 -> 1e-4, 1.00000e+06 -> 1e6
    const auto e = text.find('e');
    std::string mantissa = text.substr(0, e), exponent = text.substr(e + 1);
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa.pop_back();
    const bool negative = exponent.front() == '-';
    exponent.erase(0, 1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    return mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

[[noreturn]] void failRange(const std::string& field, const Bounds& range, const std::string& got) {
  fail(field, "must be in [" + boundText(range.lo) + ", " + boundText(range.hi) + "]" +
                  (*range.unit ? std::string(" ") + range.unit : std::string()) + " (got " +
                  got + ")");
}

double checkRange(double value, const YAML::Node& node, const std::string& field,
                  const Bounds& range) {
  if (!(value >= range.lo && value <= range.hi)) failRange(field, range, node.Scalar());
  return value;
}

/// A positive number within range ("must be positive" for a value <= 0).
double toPositiveIn(const YAML::Node& node, const std::string& field, const Bounds& range) {
  return checkRange(toPositive(node, field), node, field, range);
}

/// A positive number at most hi ("must be positive" for a value <= 0): for the settings
/// whose lower bound is another guard's (a step: the sample count; a planned step: its floor).
double toPositiveAtMost(const YAML::Node& node, const std::string& field, double hi,
                        const char* unit) {
  const double value = toPositive(node, field);
  if (!(value <= hi))
    fail(field, "must be at most " + boundText(hi) + (*unit ? std::string(" ") + unit : "") +
                    " (got " + node.Scalar() + ")");
  return value;
}

/// An angle bound in the open interval (0, upper), and at least 1e-3 rad: below that the
/// turning radius it implies (wheelbase / tan) is no longer a number a planner can use.
double toOpenInterval(const YAML::Node& node, const std::string& field, double upper,
                      const std::string& upper_text) {
  constexpr double kMinAngleBound = 1e-3;  // [rad]
  const double value = toNumber(node, field);
  if (!(value > 0.0 && value < upper))
    fail(field, "must be in (0, " + upper_text + ") (got " + node.Scalar() + ")");
  if (value < kMinAngleBound)
    fail(field, "must be at least " + boundText(kMinAngleBound) + " rad (got " + node.Scalar() +
                    ")");
  return value;
}

bool toBool(const YAML::Node& node, const std::string& field) {
  bool value = false;
  if (!isPlainScalar(node) || !YAML::convert<bool>::decode(node, value))
    fail(field, "expected true or false (got " + describe(node) + ")");
  return value;
}

std::string toString(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) fail(field, "expected a string (got " + describe(node) + ")");
  // Names end up in result files, figure titles and file names: no control characters
  // (U+0000..U+001F, U+007F), which the YAML writer cannot carry through (a NUL) or which
  // break a line of text.
  for (const char c : node.Scalar())
    if ((unsigned char)c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "U+%04X", unsigned((unsigned char)c));
      fail(field, std::string("contains the control character ") + code +
                      "; a string here is printable text");
    }
  // The text was checked, but yaml-cpp decodes some byte sequences around a NUL into bytes
  // that are not UTF-8 (found by fuzz_scenario): check what it returns too.
  if (!isValidUtf8(node.Scalar(), nullptr))
    fail(field, "is not valid UTF-8 after decoding; a string here is printable text");
  return node.Scalar();
}

std::vector<double> toNumbers(const YAML::Node& node, const std::string& field, std::size_t count,
                              const std::string& note) {
  if (!node.IsSequence())
    fail(field, "expected a sequence of " + std::to_string(count) + " numbers" + note + " (got " +
                    describe(node) + ")");
  if (node.size() != count)
    fail(field, "expected " + std::to_string(count) + " numbers" + note + " (got " +
                    std::to_string(node.size()) + ")");
  std::vector<double> values(count);
  std::size_t i = 0;
  for (const auto& element : node) {
    values[i] = toNumber(element, index(field, i));
    ++i;
  }
  return values;
}

Vec toVec(const YAML::Node& node, const std::string& field, int count, const std::string& note) {
  const auto values = toNumbers(node, field, static_cast<std::size_t>(count), note);
  return Eigen::Map<const Vec>(values.data(), count);
}

/// A point [x, y] with |x|, |y| <= limit [m].
Vec2 toPoint(const YAML::Node& node, const std::string& field, double limit) {
  const auto xy = toNumbers(node, field, 2, " [x, y]");
  const Bounds range{-limit, limit, "m"};
  for (std::size_t i = 0; i < 2; ++i)
    if (!(std::abs(xy[i]) <= limit)) failRange(index(field, i), range, formatNumber(xy[i]));
  return {xy[0], xy[1]};
}

}  // namespace yaml
}  // namespace pathdeform::io
