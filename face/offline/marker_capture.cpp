// Marker trajectories -> FAPs; the method is in marker_capture.h.
#include "face/offline/marker_capture.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "face/fap_table.h"
#include "face/feature_points.h"
#include "face/offline/fap_fit.h"

namespace mien::face::offline {

namespace {

constexpr float kGap = std::numeric_limits<float>::quiet_NaN();

std::vector<std::string_view> split(std::string_view line, char separator) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    std::string_view cell =
        line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t' || cell.back() == '\r'))
      cell.remove_suffix(1);
    cells.push_back(cell);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return cells;
}

std::vector<std::string> lines(std::string_view text) {
  std::vector<std::string> out;
  std::istringstream stream{std::string(text)};
  std::string line;
  while (std::getline(stream, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(line);
  }
  return out;
}

bool blank(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

// The largest coordinate read, in the file's units (metres become millimetres, still a float).
constexpr double kMostCoordinate = 1e30;

// A coordinate cell: a number, or a gap (empty, NaN). `ok` false for anything else.
float coordinate(std::string_view cell, bool& ok) {
  ok = true;
  if (cell.empty() || cell == "NaN" || cell == "nan" || cell == "NAN") return kGap;
  double value = 0;
  const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  // A float in millimetres after any unit's scale: 1e39 is a double but no float, and an infinite
  // sample would read as a gap.
  ok = error == std::errc() && end == cell.data() + cell.size() && std::abs(value) <= kMostCoordinate;
  return static_cast<float>(value);
}

}  // namespace

void MarkerMap::describe(config::Schema& s) {
  s.field("markers", markers, "Marker name (as the take names it) -> the MPEG-4 FDP it sits on, e.g. \"2.1\"",
          {.required = true});
  s.field("stable", stable,
          "Markers that move only with the head (forehead, nose bridge, ears): the rigid head motion is "
          "fitted to them; at least 3, not in a line",
          {.required = true});
  if (!s.loading()) return;
  std::set<std::string> fdps;
  for (const auto& [name, fdp] : markers) {
    const auto id = parseFdpId(fdp);
    s.check(id.has_value(), "markers." + name, "an MPEG-4 FDP id such as \"2.1\"", quote(fdp));
    s.check(fdps.insert(fdp).second, "markers." + name, "one marker per FDP", "a second marker on " + fdp);
  }
  std::set<std::string> seen;
  for (const std::string& name : stable) {
    const bool known =
        std::any_of(markers.begin(), markers.end(), [&](const auto& m) { return m.first == name; });
    s.check(known, "stable", "names of markers listed under markers", quote(name));
    s.check(seen.insert(name).second, "stable", "each marker once", quote(name) + " twice");
  }
  s.check(stable.size() >= 3, "stable", "at least 3 markers", std::to_string(stable.size()));
}

MarkerMap loadMarkerMap(const std::filesystem::path& file) {
  MarkerMap map = config::load<MarkerMap>(file);
  // An empty document keeps the defaults (config::loadNode), required keys included.
  if (map.stable.size() < 3) {
    throw InputError(file.string() + ": " +
                     errorText("face::offline::loadMarkerMap", "stable", "at least 3 markers",
                               std::to_string(map.stable.size())));
  }
  return map;
}

MarkerTake parseTrc(std::string_view text, std::string_view source) {
  constexpr std::string_view kWhere = "face::offline::parseTrc";
  const auto fail = [&](int line, std::string_view what, std::string_view expected, std::string_view got) {
    throw InputError(placeText(source, line, 0, errorText(kWhere, what, expected, got)));
  };
  const std::vector<std::string> rows = lines(text);
  if (rows.size() < 5 || rows[0].rfind("PathFileType", 0) != 0) {
    fail(1, "header", "a TRC file (\"PathFileType\" on line 1, 5 header lines)", "something else");
  }
  const auto keys = split(rows[1], '\t');
  const auto values = split(rows[2], '\t');
  if (keys.size() != values.size()) {
    fail(3, "header values", std::to_string(keys.size()) + " values as line 2 names",
         std::to_string(values.size()));
  }
  MarkerTake take;
  double scale = 0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k] == "Units") {
      if (values[k] == "mm")
        scale = 1;
      else if (values[k] == "m")
        scale = 1000;
      else
        fail(3, "Units", "mm or m", quote(values[k]));
    } else if (keys[k] == "DataRate") {
      bool ok = false;
      take.rate = coordinate(values[k], ok);
      if (!ok || !(take.rate > 0)) fail(3, "DataRate", "a positive number", quote(values[k]));
    } else if (keys[k] == "NumMarkers") {
      bool ok = false;
      const float n = coordinate(values[k], ok);
      if (!ok || !(n >= 1) || n != std::floor(n))
        fail(3, "NumMarkers", "a whole number >= 1", quote(values[k]));
      count = static_cast<std::size_t>(n);
    }
  }
  if (scale == 0) fail(2, "header", "a Units key", "none");
  if (take.rate == 0) fail(2, "header", "a DataRate key", "none");
  const auto names = split(rows[3], '\t');
  if (names.size() < 2 || names[0] != "Frame#" || names[1] != "Time") {
    fail(4, "marker names", "\"Frame#\", \"Time\", then the names", quote(rows[3]));
  }
  for (std::size_t c = 2; c < names.size(); ++c) {
    if (!names[c].empty()) take.names.emplace_back(names[c]);
  }
  if (count != 0 && take.names.size() != count) {
    fail(4, "marker names", std::to_string(count) + " (NumMarkers)", std::to_string(take.names.size()));
  }
  for (std::size_t r = 5; r < rows.size(); ++r) {
    const int line = static_cast<int>(r) + 1;
    if (blank(rows[r])) continue;
    const auto cells = split(rows[r], '\t');
    // Trailing gaps may drop their tabs.
    if (cells.size() < 2 || cells.size() > 2 + 3 * take.names.size()) {
      fail(line, "row", "frame, time and " + std::to_string(3 * take.names.size()) + " coordinates",
           std::to_string(cells.size()) + " cells");
    }
    std::vector<glm::vec3> frame(take.names.size(), glm::vec3(kGap));
    for (std::size_t c = 2; c < cells.size(); ++c) {
      bool ok = false;
      const float value = coordinate(cells[c], ok);
      if (!ok) {
        fail(line, "marker " + quote(take.names[(c - 2) / 3]) + " " + "XYZ"[(c - 2) % 3],
             "a number or an empty cell", quote(cells[c]));
      }
      frame[(c - 2) / 3][static_cast<int>((c - 2) % 3)] = value * static_cast<float>(scale);
    }
    take.frames.push_back(std::move(frame));
  }
  if (take.frames.empty()) fail(static_cast<int>(rows.size()), "the file", "at least one frame", "none");
  return take;
}

MarkerTake parseMarkerCsv(std::string_view text, std::string_view source) {
  constexpr std::string_view kWhere = "face::offline::parseMarkerCsv";
  const auto fail = [&](int line, std::string_view what, std::string_view expected, std::string_view got) {
    throw InputError(placeText(source, line, 0, errorText(kWhere, what, expected, got)));
  };
  const std::vector<std::string> rows = lines(text);
  if (rows.empty())
    throw InputError(std::string(source) + ": " + errorText(kWhere, "the file", "a header row", "none"));
  const auto header = split(rows[0], ',');
  if (header.size() < 5 || (header.size() - 2) % 3 != 0 || header[0] != "frame" || header[1] != "time") {
    fail(1, "header", "frame,time, then NAME_x,NAME_y,NAME_z per marker", quote(rows[0]));
  }
  MarkerTake take;
  for (std::size_t c = 2; c < header.size(); c += 3) {
    const std::string_view x = header[c];
    if (x.size() < 3 || (x.substr(x.size() - 2) != "_x" && x.substr(x.size() - 2) != "_X")) {
      fail(1, "column " + std::to_string(c + 1), "NAME_x", quote(x));
    }
    const std::string name(x.substr(0, x.size() - 2));
    for (int axis = 1; axis < 3; ++axis) {
      const std::string_view cell = header[c + static_cast<std::size_t>(axis)];
      const char lower = "xyz"[axis], upper = "XYZ"[axis];
      const bool ok = cell.size() == name.size() + 2 && cell.substr(0, name.size()) == name &&
                      cell[name.size()] == '_' && (cell.back() == lower || cell.back() == upper);
      if (!ok)
        fail(1, "column " + std::to_string(c + 1 + static_cast<std::size_t>(axis)), name + "_" + lower,
             quote(cell));
    }
    take.names.push_back(name);
  }
  double first_time = 0, last_time = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const int line = static_cast<int>(r) + 1;
    if (blank(rows[r])) continue;
    const auto cells = split(rows[r], ',');
    if (cells.size() != header.size()) {
      fail(line, "row", std::to_string(header.size()) + " cells as the header", std::to_string(cells.size()));
    }
    bool ok = false;
    const float time = coordinate(cells[1], ok);
    if (!ok || std::isnan(time)) fail(line, "time", "a number (seconds)", quote(cells[1]));
    if (take.frames.empty())
      first_time = time;
    else if (!(time > last_time))
      fail(line, "time", "more than the previous row's", quote(cells[1]));
    last_time = time;
    std::vector<glm::vec3> frame(take.names.size(), glm::vec3(kGap));
    for (std::size_t c = 2; c < cells.size(); ++c) {
      const float value = coordinate(cells[c], ok);
      if (!ok) fail(line, "column " + std::string(header[c]), "a number or an empty cell", quote(cells[c]));
      frame[(c - 2) / 3][static_cast<int>((c - 2) % 3)] = value;
    }
    take.frames.push_back(std::move(frame));
  }
  if (take.frames.empty()) fail(static_cast<int>(rows.size()), "the file", "at least one frame", "none");
  take.rate =
      take.frames.size() > 1 ? static_cast<double>(take.frames.size() - 1) / (last_time - first_time) : 25.0;
  return take;
}

MarkerTake readMarkerFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(errorText("face::offline::readMarkerFile", "cannot read file " + quote(file.string()),
                               "a readable file", "no such file"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  const std::string extension = file.extension().string();
  if (extension == ".trc" || extension == ".TRC") return parseTrc(text.str(), file.string());
  if (extension == ".csv" || extension == ".CSV") return parseMarkerCsv(text.str(), file.string());
  throw InputError(errorText("face::offline::readMarkerFile", "file " + quote(file.string()),
                             "a .trc or .csv file", quote(extension)));
}

MarkerImport importMarkers(const MarkerTake& take, const MarkerMap& map, const FaceModel& model,
                           std::size_t neutral_frame) {
  constexpr std::string_view kWhere = "face::offline::importMarkers";
  if (neutral_frame >= take.frames.size()) {
    throw InputError(errorText(kWhere, "neutral frame", "one of 0-" + std::to_string(take.frames.size() - 1),
                               std::to_string(neutral_frame)));
  }
  MarkerImport out;
  // The take's column of each mapped marker, and its FDP on the model.
  struct Mapped {
    std::size_t column;
    FdpId fdp;
    glm::vec3 model;
  };
  std::vector<Mapped> mapped;
  for (const auto& [name, fdp_text] : map.markers) {
    const auto it = std::find(take.names.begin(), take.names.end(), name);
    if (it == take.names.end()) {
      throw InputError(errorText(kWhere, "marker " + quote(name) + " of the map", "a marker of the take",
                                 "none of that name (the take has " + joinNames(take.names) + ")"));
    }
    const FdpId fdp = *parseFdpId(fdp_text);
    const auto position = model.fdpPosition(fdp);
    if (!position) {
      throw InputError(errorText(kWhere, "marker " + quote(name), "an FDP the model " + model.name + " has",
                                 fdp_text + ", which it lacks"));
    }
    mapped.push_back({static_cast<std::size_t>(it - take.names.begin()), fdp, *position});
  }
  for (const std::string& name : take.names) {
    if (std::none_of(map.markers.begin(), map.markers.end(), [&](const auto& m) { return m.first == name; }))
      out.unmapped.push_back(name);
  }
  const std::size_t frames = take.frames.size();
  const auto present = [&](std::size_t f, std::size_t m) {
    const glm::vec3 p = take.frames[f][mapped[m].column];
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  };
  const auto toEigen = [](const glm::vec3& p) { return Eigen::Vector3d(p.x, p.y, p.z); };
  std::vector<Eigen::Vector3d> neutral(mapped.size());
  for (std::size_t m = 0; m < mapped.size(); ++m) {
    if (!present(neutral_frame, m)) {
      throw InputError(errorText(kWhere, "marker " + quote(take.names[mapped[m].column]),
                                 "a sample in the neutral frame " + std::to_string(neutral_frame), "a gap"));
    }
    neutral[m] = toEigen(take.frames[neutral_frame][mapped[m].column]);
  }
  std::vector<std::size_t> stable;
  for (const std::string& name : map.stable) {
    for (std::size_t m = 0; m < mapped.size(); ++m) {
      if (take.names[mapped[m].column] == name) stable.push_back(m);
    }
  }
  // A rigid fit needs the stable markers to span a plane: the second singular value of their
  // centred neutral positions at least 1 % of the first.
  {
    Eigen::Matrix3Xd spread(3, static_cast<Eigen::Index>(stable.size()));
    for (std::size_t i = 0; i < stable.size(); ++i)
      spread.col(static_cast<Eigen::Index>(i)) = neutral[stable[i]];
    spread.colwise() -= spread.rowwise().mean();
    const Eigen::Vector3d singular = Eigen::JacobiSVD<Eigen::Matrix3Xd>(spread).singularValues();
    if (!(singular(1) >= 0.01 * singular(0)) || !(singular(0) > 0)) {
      throw InputError(errorText(kWhere, "stable markers " + joinNames(map.stable) + " in the neutral frame",
                                 "points that span a plane", "points in a line or in one place"));
    }
  }
  // 1. The head per frame from the stable markers present (at least 3); frames with fewer take the
  // rotation (slerp) and translation interpolated between the nearest fitted frames.
  std::vector<Eigen::Quaterniond> rotations(frames);
  std::vector<Eigen::Vector3d> translations(frames);
  std::vector<std::size_t> fitted;
  double residual = 0;
  std::size_t residual_count = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    std::vector<std::size_t> here;
    for (std::size_t m : stable) {
      if (present(f, m)) here.push_back(m);
    }
    if (here.size() < 3) continue;
    Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(here.size())),
        to(3, static_cast<Eigen::Index>(here.size()));
    for (std::size_t i = 0; i < here.size(); ++i) {
      from.col(static_cast<Eigen::Index>(i)) = neutral[here[i]];
      to.col(static_cast<Eigen::Index>(i)) = toEigen(take.frames[f][mapped[here[i]].column]);
    }
    const Eigen::Matrix4d rigid = Eigen::umeyama(from, to, false);
    const Eigen::Matrix3d rotation = rigid.topLeftCorner<3, 3>();
    rotations[f] = Eigen::Quaterniond(rotation);
    translations[f] = rigid.topRightCorner<3, 1>();
    for (Eigen::Index i = 0; i < from.cols(); ++i) {
      residual += (rotation * from.col(i) + translations[f] - to.col(i)).squaredNorm();
      ++residual_count;
    }
    fitted.push_back(f);
  }
  if (fitted.empty()) {
    throw InputError(
        errorText(kWhere, "stable markers", "at least 3 present in some frame", "fewer in every frame"));
  }
  out.head_interpolated = frames - fitted.size();
  for (std::size_t f = 0, next = 0; f < frames; ++f) {
    while (next < fitted.size() && fitted[next] < f) ++next;
    if (next < fitted.size() && fitted[next] == f) continue;
    const std::size_t after = next < fitted.size() ? fitted[next] : fitted.back();
    const std::size_t before = next > 0 ? fitted[next - 1] : fitted.front();
    const double t =
        after == before ? 0.0 : static_cast<double>(f - before) / static_cast<double>(after - before);
    rotations[f] = rotations[before].slerp(t, rotations[after]);
    translations[f] = (1 - t) * translations[before] + t * translations[after];
  }
  // 2. Local positions (the head's motion undone); a marker's gaps filled linearly between its
  // nearest samples in that head-fixed frame (held at the ends).
  std::vector<std::vector<Eigen::Vector3d>> local(mapped.size(), std::vector<Eigen::Vector3d>(frames));
  for (std::size_t m = 0; m < mapped.size(); ++m) {
    std::vector<std::size_t> known;
    for (std::size_t f = 0; f < frames; ++f) {
      if (!present(f, m)) continue;
      known.push_back(f);
      local[m][f] = rotations[f].conjugate() * (toEigen(take.frames[f][mapped[m].column]) - translations[f]);
    }
    for (std::size_t f = 0, next = 0; f < frames; ++f) {
      while (next < known.size() && known[next] < f) ++next;
      if (next < known.size() && known[next] == f) continue;
      const std::size_t after = next < known.size() ? known[next] : known.back();
      const std::size_t before = next > 0 ? known[next - 1] : known.front();
      const double t =
          after == before ? 0.0 : static_cast<double>(f - before) / static_cast<double>(after - before);
      local[m][f] = (1 - t) * local[m][before] + t * local[m][after];
    }
    if (known.size() < frames) out.filled.emplace_back(take.names[mapped[m].column], frames - known.size());
  }
  // 3. The neutral frame onto the model: a similarity with scale.
  Eigen::Matrix3Xd neutral_columns(3, static_cast<Eigen::Index>(mapped.size())),
      model_columns(3, static_cast<Eigen::Index>(mapped.size()));
  for (std::size_t m = 0; m < mapped.size(); ++m) {
    neutral_columns.col(static_cast<Eigen::Index>(m)) = neutral[m];
    model_columns.col(static_cast<Eigen::Index>(m)) = toEigen(mapped[m].model);
  }
  const Eigen::Matrix4d similarity = Eigen::umeyama(neutral_columns, model_columns, true);
  const Eigen::Matrix3d scaled = similarity.topLeftCorner<3, 3>();
  const double scale = std::cbrt(scaled.determinant());
  const Eigen::Matrix3d align = scaled / scale;  // A
  // 4. FAPs.
  const Fapu fapu = modelFapu(model);
  out.faps.fps = take.rate;
  std::bitset<kFapCount> mask;
  for (const FapInfo& info : fapTable()) {
    if (info.motion != Motion::kTranslate || !info.fdp.valid() || !(fapu.of(info.unit) > 0)) continue;
    if (std::any_of(mapped.begin(), mapped.end(), [&](const Mapped& m) { return m.fdp == info.fdp; }))
      mask.set(static_cast<std::size_t>(info.number - 1));
  }
  mask.set(47), mask.set(48), mask.set(49);
  std::vector<FdpMotion> motion(mapped.size());
  for (std::size_t f = 0; f < frames; ++f) {
    FapFrame frame;
    frame.mask = mask;
    for (std::size_t m = 0; m < mapped.size(); ++m) {
      const Eigen::Vector3d moved = scale * (align * (local[m][f] - neutral[m]));
      motion[m] = {mapped[m].fdp, glm::vec3(static_cast<float>(moved.x()), static_cast<float>(moved.y()),
                                            static_cast<float>(moved.z()))};
    }
    const FapValues values = fapsFromFdpMotion(fapu, motion);
    for (std::size_t k = 0; k < kFapCount; ++k) {
      if (mask[k]) frame.values[k] = values[k];
    }
    const Eigen::Matrix3d head = align * rotations[f].toRotationMatrix() * align.transpose();
    const double pitch = std::asin(std::clamp(-head(1, 2), -1.0, 1.0));
    const double yaw = std::atan2(head(0, 2), head(2, 2));
    const double roll = std::atan2(head(1, 0), head(1, 1));
    frame.values[47] = static_cast<float>(pitch / Fapu::kAngle);
    frame.values[48] = static_cast<float>(yaw / Fapu::kAngle);
    frame.values[49] = static_cast<float>(roll / Fapu::kAngle);
    out.head.emplace_back(pitch, yaw, roll);
    out.faps.frames.push_back(frame);
  }
  out.fit_rms_mm =
      residual_count > 0 ? static_cast<float>(std::sqrt(residual / static_cast<double>(residual_count))) : 0;
  return out;
}

}  // namespace mien::face::offline
