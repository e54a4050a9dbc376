#include "face/fap_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <span>
#include <sstream>
#include <type_traits>

#include "config/error.h"

namespace mien::face {
namespace {

constexpr std::string_view kReader = "face::readFap";

struct Line {
  int number;                                // 1-based line in the file
  std::span<const std::string_view> tokens;  // into the tokens of tokenize()'s result
};

// The non-empty lines of a text, as tokens: `#` comments, CR and tabs dropped. One token list for
// the whole text, reserved for the most tokens the text can hold (one per two bytes), that each
// line views a slice of.
struct Tokens {
  std::vector<std::string_view> all;
  std::vector<Line> lines;
};

Tokens tokenize(std::string_view text) {
  Tokens out;
  out.all.reserve(text.size() / 2 + 1);
  out.lines.reserve(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1);
  int number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++number;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const std::size_t first = out.all.size();
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      if (j > i) out.all.push_back(line.substr(i, j - i));
      i = j;
    }
    // No reallocation (the reserve above), so the slice stays valid.
    if (out.all.size() > first)
      out.lines.push_back({number, std::span<const std::string_view>(out.all).subspan(first)});
  }
  return out;
}

class Parser {
 public:
  explicit Parser(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(int line, std::string_view what, std::string_view expected,
                         std::string_view got) const {
    throw InputError(placeText(source_, line, 0, errorText(kReader, what, expected, got)));
  }

  // `what` is a string or a callable making one, so that no message is built on success.
  template <class What>
  double number(const Line& line, std::string_view token, const What& what) const {
    double value = 0;
    const char* begin = token.data();
    if (!token.empty() && token.front() == '+') ++begin;
    const auto result = std::from_chars(begin, token.data() + token.size(), value);
    if (result.ec != std::errc() || result.ptr != token.data() + token.size() || !std::isfinite(value)) {
      if constexpr (std::is_invocable_v<What>) {
        fail(line.number, what(), "a number", quote(token));
      } else {
        fail(line.number, what, "a number", quote(token));
      }
    }
    return value;
  }

  long integer(const Line& line, std::string_view token, std::string_view what, long lo, long hi) const {
    const double value = number(line, token, what);
    if (value != std::floor(value) || value < static_cast<double>(lo) || value > static_cast<double>(hi)) {
      fail(line.number, what, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
           quote(token));
    }
    return static_cast<long>(value);
  }

  FapSequence parse(std::string_view text) {
    const Tokens tokens = tokenize(text);
    const std::vector<Line>& lines = tokens.lines;
    if (lines.empty()) fail(1, "header", "<version> <name> <fps> <frames>", "an empty file");
    const Line& header = lines.front();
    if (header.tokens.size() < 4) {
      fail(header.number, "header", "<version> <name> <fps> <frames>",
           std::to_string(header.tokens.size()) + " tokens");
    }
    FapSequence sequence;
    sequence.version = std::string(header.tokens.front());
    if (sequence.version != "2.0" && sequence.version != "2.1" && sequence.version != "2.2") {
      fail(header.number, "header version", "2.0, 2.1 or 2.2", quote(sequence.version));
    }
    sequence.name.clear();
    for (std::size_t i = 1; i + 2 < header.tokens.size(); ++i) {
      if (!sequence.name.empty()) sequence.name += ' ';
      sequence.name.append(header.tokens[i]);
    }
    const auto& fps_token = header.tokens[header.tokens.size() - 2];
    sequence.fps = number(header, fps_token, "header frame rate");
    if (sequence.fps <= 0 || sequence.fps > 1000) {
      fail(header.number, "header frame rate", "a number in (0, 1000]", quote(fps_token));
    }
    const long count = integer(header, header.tokens.back(), "header frame count", 0, kMaxFapFrames);

    // Frames are added as their lines are read: the header's count allocates nothing.
    const bool ends_with_newline = text.ends_with('\n');
    long previous = -1;
    int cut_line = 0;  // the line of a last frame cut short, dropped
    for (std::size_t i = 1; i < lines.size(); i += 2) {
      const Line& mask_line = lines[i];
      if (i + 1 >= lines.size()) {
        cut_line = mask_line.number;
        break;
      }
      const Line& value_line = lines[i + 1];
      FapFrame frame;
      int expected = 0;  // value tokens after the frame number, 4/6-integer form of FAPs 1 and 2
      readMask(mask_line, frame.mask, expected);
      const long highest = std::min<long>(kMaxFapFrames - 1, previous + 1 + kMaxFapFrameGap);
      const long index = integer(value_line, value_line.tokens.front(), "frame number", 0, highest);
      if (index <= previous) {
        fail(value_line.number, "frame number", "a number above " + std::to_string(previous),
             quote(value_line.tokens.front()));
      }
      // A last value line cut short without its newline: the file ends inside that frame.
      if (i + 2 >= lines.size() && !ends_with_newline &&
          valueCount(value_line) < shortForm(frame.mask, expected)) {
        cut_line = value_line.number;
        break;
      }
      previous = index;
      readValues(value_line, frame, expected);
      sequence.frames.resize(static_cast<std::size_t>(index));
      sequence.frames.push_back(frame);
    }
    const long read = static_cast<long>(sequence.frames.size());
    if (read == 0 && count > 0) {  // nothing to go on with: not a short file but no FAP data at all
      fail(header.number, "frames",
           "at least one whole frame (the header declares " + std::to_string(count) + ")",
           cut_line != 0 ? "none (the frame at line " + std::to_string(cut_line) + " is cut short)" : "none");
    }
    if (read != count || cut_line != 0) {
      std::string note = "header declares " + std::to_string(count) + " frames but the file has " +
                         std::to_string(read) + "; " + std::to_string(read) + " read";
      if (cut_line != 0)
        note += " (the frame at line " + std::to_string(cut_line) + " is cut short: dropped)";
      sequence.warnings.push_back(placeText(source_, header.number, 0, note));
    }
    return sequence;
  }

 private:
  void readMask(const Line& line, std::bitset<kFapCount>& mask, int& expected) const {
    if (line.tokens.size() != 68 && line.tokens.size() != 69) {
      fail(line.number, "mask line", "68 flags (or Greta's 69)", std::to_string(line.tokens.size()) + " tokens");
    }
    for (int k = 0; k < kFapCount; ++k) {
      const std::string_view token = line.tokens[static_cast<std::size_t>(k)];
      if (token != "0" && token != "1") {
        fail(line.number, "mask flag of FAP " + std::to_string(k + 1), "0 or 1", quote(token));
      }
      if (token == "1") {
        mask.set(static_cast<std::size_t>(k));
        expected += k == 0 ? 4 : k == 1 ? 6 : 1;
      }
    }
  }

  static int valueCount(const Line& line) { return static_cast<int>(line.tokens.size()) - 1; }
  // Greta writes FAPs 1 and 2 as one value each: the value count of that form.
  static int shortForm(const std::bitset<kFapCount>& mask, int expected) {
    return expected - (mask[0] ? 3 : 0) - (mask[1] ? 5 : 0);
  }

  void readValues(const Line& line, FapFrame& frame, int expected) const {
    const int got = valueCount(line);
    const int short_form = shortForm(frame.mask, expected);
    const bool compact = got == short_form && got != expected;
    if (got != expected && !compact) {
      fail(line.number, "values of frame " + std::string(line.tokens.front()),
           std::to_string(expected) + " numbers for " + std::to_string(frame.mask.count()) + " masked FAPs",
           std::to_string(got));
    }
    std::size_t t = 1;
    for (int k = 0; k < kFapCount; ++k) {
      if (!frame.mask[static_cast<std::size_t>(k)]) continue;
      if (k == 0 && !compact) {
        frame.viseme.select1 = static_cast<std::uint8_t>(integer(line, line.tokens[t++], "viseme_select1", 0, 14));
        frame.viseme.select2 = static_cast<std::uint8_t>(integer(line, line.tokens[t++], "viseme_select2", 0, 14));
        frame.viseme.blend = static_cast<std::uint8_t>(integer(line, line.tokens[t++], "viseme_blend", 0, 63));
        frame.viseme.def = integer(line, line.tokens[t++], "viseme_def", 0, 1) != 0;
      } else if (k == 1 && !compact) {
        auto& e = frame.expression;
        e.select1 = static_cast<std::uint8_t>(integer(line, line.tokens[t++], "expression_select1", 0, 6));
        e.intensity1 = static_cast<std::uint8_t>(integer(line, line.tokens[t++], "expression_intensity1", 0, 63));
        e.select2 = static_cast<std::uint8_t>(integer(line, line.tokens[t++], "expression_select2", 0, 6));
        e.intensity2 = static_cast<std::uint8_t>(integer(line, line.tokens[t++], "expression_intensity2", 0, 63));
        e.init_face = integer(line, line.tokens[t++], "init_face", 0, 1) != 0;
        e.def = integer(line, line.tokens[t++], "expression_def", 0, 1) != 0;
      } else if (k <= 1) {
        // One-value form: the value is the viseme (FAP 1) or expression (FAP 2) number at full weight.
        if (k == 0) {
          frame.viseme = {static_cast<std::uint8_t>(integer(line, line.tokens[t++], "viseme", 0, 14)), 0, 63, false};
        } else {
          frame.expression = {static_cast<std::uint8_t>(integer(line, line.tokens[t++], "expression", 0, 6)),
                              63, 0, 0, false, false};
        }
      } else {
        frame.values[static_cast<std::size_t>(k)] = static_cast<float>(
            number(line, line.tokens[t++], [k] { return "value of FAP " + std::to_string(k + 1); }));
      }
    }
  }

  std::string source_;
};

void appendInt(std::string& out, long value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace

std::vector<int> FapSequence::fapsUsed() const {
  std::bitset<kFapCount> used;
  for (const FapFrame& frame : frames) used |= frame.mask;
  std::vector<int> numbers;
  for (int k = 0; k < kFapCount; ++k) {
    if (used[static_cast<std::size_t>(k)]) numbers.push_back(k + 1);
  }
  return numbers;
}

FapSequence parseFap(std::string_view text, std::string_view source) { return Parser(source).parse(text); }

FapSequence readFapFile(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) {
    throw InputError(errorText(kReader, "cannot read file " + file.string(), "a readable .fap file",
                               std::filesystem::exists(file) ? "an unreadable one" : "no such file"));
  }
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  return parseFap(buffer.str(), file.string());
}

std::string formatFap(const FapSequence& sequence) {
  std::string out = "2.1 ";
  out += sequence.name.empty() ? "mien" : sequence.name;
  out += ' ';
  const double fps = sequence.fps;
  if (fps == std::floor(fps)) {
    appendInt(out, static_cast<long>(fps));
  } else {
    out += std::to_string(fps);
  }
  out += ' ';
  appendInt(out, static_cast<long>(sequence.frames.size()));
  out += '\n';
  out.reserve(out.size() + sequence.frames.size() * 200);
  for (std::size_t f = 0; f < sequence.frames.size(); ++f) {
    const FapFrame& frame = sequence.frames[f];
    for (int k = 0; k < kFapCount; ++k) {
      out += frame.mask[static_cast<std::size_t>(k)] ? '1' : '0';
      out += k + 1 < kFapCount ? ' ' : '\n';
    }
    appendInt(out, static_cast<long>(f));
    for (int k = 0; k < kFapCount; ++k) {
      if (!frame.mask[static_cast<std::size_t>(k)]) continue;
      if (k == 0) {
        const auto& v = frame.viseme;
        for (long x : {long{v.select1}, long{v.select2}, long{v.blend}, long{v.def}}) {
          out += ' ';
          appendInt(out, x);
        }
      } else if (k == 1) {
        const auto& e = frame.expression;
        for (long x : {long{e.select1}, long{e.intensity1}, long{e.select2}, long{e.intensity2},
                       long{e.init_face}, long{e.def}}) {
          out += ' ';
          appendInt(out, x);
        }
      } else {
        out += ' ';
        appendInt(out, std::lround(frame.values[static_cast<std::size_t>(k)]));
      }
    }
    out += '\n';
  }
  return out;
}

void writeFapFile(const std::filesystem::path& file, const FapSequence& sequence) {
  std::ofstream stream(file, std::ios::binary);
  const std::string text = formatFap(sequence);
  stream.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!stream) {
    throw RuntimeError(errorText("face::writeFapFile", "cannot write " + file.string(), "a writable path",
                                 "a failed write"));
  }
}

}  // namespace mien::face
