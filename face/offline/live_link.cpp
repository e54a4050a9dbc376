// Live Link Face CSV -> ARKit weights -> FAPs; what is read is in live_link.h.
#include "face/offline/live_link.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "config/error.h"
#include "face/face_model.h"

namespace mien::face::offline {

namespace {

constexpr std::string_view kWhere = "face::offline::readLiveLinkCsv";
// The largest head or eye angle read, radians: a whole turn.
constexpr double kMaxAngle = 6.283185307179586;

// Angle columns: name, where the value goes.
enum class Slot : std::uint8_t {
  kSkip,
  kWeight,
  kHeadYaw,
  kHeadPitch,
  kHeadRoll,
  kLeftYaw,
  kLeftPitch,
  kRightYaw,
  kRightPitch
};

struct Column {
  Slot slot = Slot::kSkip;
  std::size_t blendshape = 0;
  std::string name;  // as the header spells it
};

bool sameName(std::string_view a, std::string_view b) {
  return a.size() == b.size() && !a.empty() && a.substr(1) == b.substr(1) &&
         std::tolower(static_cast<unsigned char>(a[0])) == std::tolower(static_cast<unsigned char>(b[0]));
}

std::optional<Slot> namedSlot(std::string_view name) {
  static constexpr std::pair<std::string_view, Slot> kNamed[] = {
      {"Timecode", Slot::kSkip},          {"BlendShapeCount", Slot::kSkip},
      {"HeadYaw", Slot::kHeadYaw},        {"HeadPitch", Slot::kHeadPitch},
      {"HeadRoll", Slot::kHeadRoll},      {"LeftEyeYaw", Slot::kLeftYaw},
      {"LeftEyePitch", Slot::kLeftPitch}, {"LeftEyeRoll", Slot::kSkip},
      {"RightEyeYaw", Slot::kRightYaw},   {"RightEyePitch", Slot::kRightPitch},
      {"RightEyeRoll", Slot::kSkip}};
  for (const auto& [known, slot] : kNamed) {
    if (sameName(known, name)) return slot;
  }
  return std::nullopt;
}

std::vector<std::string_view> splitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view cell =
        line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t' || cell.back() == '\r'))
      cell.remove_suffix(1);
    cells.push_back(cell);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

}  // namespace

LiveLinkTake parseLiveLinkCsv(std::string_view text, std::string_view source) {
  const auto fail = [&](int line, std::string_view what, std::string_view expected, std::string_view got) {
    throw InputError(placeText(source, line, 0, errorText(kWhere, what, expected, got)));
  };
  LiveLinkTake take;
  std::vector<Column> columns;
  std::istringstream stream{std::string(text)};
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(stream, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string_view> cells = splitCells(line);
    if (!header) {
      header = true;
      std::array<bool, kArkitBlendshapeCount> seen{};
      std::vector<std::string> named;
      for (std::string_view cell : cells) {
        Column column;
        if (const auto b = findArkitBlendshape(cell)) {
          if (seen[*b]) fail(number, "column " + quote(cell), "each column once", "it twice");
          seen[*b] = true;
          column = {Slot::kWeight, *b};
        } else if (const auto slot = namedSlot(cell)) {
          for (const std::string& other : named) {
            if (sameName(other, cell)) fail(number, "column " + quote(cell), "each column once", "it twice");
          }
          named.emplace_back(cell);
          column.slot = *slot;
          take.has_head = take.has_head || *slot == Slot::kHeadYaw || *slot == Slot::kHeadPitch ||
                          *slot == Slot::kHeadRoll;
          take.has_eyes = take.has_eyes || *slot == Slot::kLeftYaw || *slot == Slot::kLeftPitch ||
                          *slot == Slot::kRightYaw || *slot == Slot::kRightPitch;
        } else {
          fail(number, "column " + quote(cell),
               "Timecode, BlendShapeCount, ARKit's 52 blendshapes, head and eye angles "
               "(face/offline/live_link.h)",
               "an unknown name");
        }
        column.name = std::string(cell);
        columns.push_back(column);
      }
      std::vector<std::string_view> missing;
      for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
        if (!seen[b]) missing.push_back(kArkitBlendshapeNames[b]);
      }
      if (!missing.empty())
        fail(number, "header", "all 52 ARKit blendshape columns", "none for " + joinNames(missing));
      continue;
    }
    if (cells.size() != columns.size()) {
      fail(number, "row", std::to_string(columns.size()) + " cells as the header",
           std::to_string(cells.size()));
    }
    LiveLinkFrame frame;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (columns[c].slot == Slot::kSkip) continue;
      double value = 0;
      const std::string_view cell = cells[c];
      const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (error != std::errc() || end != cell.data() + cell.size() || !std::isfinite(value)) {
        fail(number, "column " + std::to_string(c + 1) + " (" + columns[c].name + ")", "a finite number",
             quote(cell));
      }
      if (columns[c].slot == Slot::kWeight && !(value >= 0 && value <= 1)) {
        fail(number, "column " + std::to_string(c + 1) + " (" + columns[c].name + ")", "a weight in [0, 1]",
             quote(cell));
      }
      // A head or eye angle beyond a turn is no pose (and past 3.4e33 rad no float of AU).
      if (columns[c].slot != Slot::kWeight && !(std::abs(value) <= kMaxAngle)) {
        fail(number, "column " + std::to_string(c + 1) + " (" + columns[c].name + ")",
             "an angle in radians within [-6.28319, 6.28319]", quote(cell));
      }
      const float angle = static_cast<float>(value / Fapu::kAngle);
      switch (columns[c].slot) {
        case Slot::kWeight:
          frame.weights[columns[c].blendshape] = static_cast<float>(value);
          break;
        case Slot::kHeadYaw:
          frame.head_yaw = angle;
          break;
        case Slot::kHeadPitch:
          frame.head_pitch = angle;
          break;
        case Slot::kHeadRoll:
          frame.head_roll = angle;
          break;
        case Slot::kLeftYaw:
          frame.left_eye_yaw = angle;
          break;
        case Slot::kLeftPitch:
          frame.left_eye_pitch = angle;
          break;
        case Slot::kRightYaw:
          frame.right_eye_yaw = angle;
          break;
        case Slot::kRightPitch:
          frame.right_eye_pitch = angle;
          break;
        case Slot::kSkip:
          break;
      }
    }
    take.frames.push_back(frame);
  }
  if (!header) {
    throw InputError(std::string(source) + ": " +
                     errorText(kWhere, "the file", "a header row naming the columns", "no rows"));
  }
  if (take.frames.empty()) {
    throw InputError(std::string(source) + ": " +
                     errorText(kWhere, "the file", "a row per frame after the header", "none"));
  }
  return take;
}

LiveLinkTake readLiveLinkCsv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(
        errorText(kWhere, "cannot read file " + quote(file.string()), "a readable file", "no such file"));
  std::ostringstream text;
  text << in.rdbuf();
  return parseLiveLinkCsv(text.str(), file.string());
}

FapSequence liveLinkToFaps(const LiveLinkTake& take, const ArkitFapMap& map, double fps) {
  FapSequence sequence;
  sequence.fps = fps;
  std::bitset<kFapCount> mask;
  for (const FapValues& row : map.rows()) {
    for (std::size_t k = 2; k < kFapCount; ++k) {
      if (row[k] != 0) mask.set(k);
    }
  }
  if (take.has_head) mask.set(47), mask.set(48), mask.set(49);
  if (take.has_eyes) mask.set(22), mask.set(23), mask.set(24), mask.set(25);
  for (const LiveLinkFrame& in : take.frames) {
    FapFrame frame;
    frame.mask = mask;
    map.weightsToFaps(in.weights, frame.values);
    if (take.has_head) {
      frame.values[47] = in.head_pitch, frame.values[48] = in.head_yaw, frame.values[49] = in.head_roll;
    }
    if (take.has_eyes) {
      frame.values[22] = in.left_eye_yaw, frame.values[23] = in.right_eye_yaw;
      frame.values[24] = in.left_eye_pitch, frame.values[25] = in.right_eye_pitch;
    }
    for (std::size_t k = 0; k < kFapCount; ++k) {
      if (!frame.mask[k]) frame.values[k] = 0;
    }
    sequence.frames.push_back(frame);
  }
  return sequence;
}

}  // namespace mien::face::offline
