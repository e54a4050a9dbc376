// Optical capture to FAPs (face/offline/marker_capture.h): the file readers by hand, and the whole
// import on synthetic truth from the ICT FaceKit's scans (shared data).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "config/error.h"
#include "config/paths.h"
#include "face/offline/marker_capture.h"
#include "tests/face/ict_realism.h"

namespace mien::face {
namespace {

using offline::parseMarkerCsv;
using offline::parseTrc;

const std::string kTrc =
    "PathFileType\t4\t(X/Y/Z)\ttake.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
    "100.00\t100.00\t3\t2\tm\t100.00\t1\t3\n"
    "Frame#\tTime\tchin\t\t\tnose\t\t\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
    "1\t0.00\t0.001\t0.002\t0.003\t0.1\t0.2\t0.3\n"
    "2\t0.01\t\t\t\t0.1\t0.2\tNaN\n"
    "3\t0.02\t0.003\t0.002\t0.001\t0.1\t0.2\n";

std::string error(const std::function<void()>& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MarkerFiles, TrcByHand) {
  const offline::MarkerTake take = parseTrc(kTrc, "take.trc");
  EXPECT_EQ(take.names, (std::vector<std::string>{"chin", "nose"}));
  EXPECT_EQ(take.rate, 100);
  ASSERT_EQ(take.frames.size(), 3u);
  EXPECT_FLOAT_EQ(take.frames[0][0].x, 1);  // metres -> millimetres
  EXPECT_FLOAT_EQ(take.frames[0][1].z, 300);
  EXPECT_TRUE(std::isnan(take.frames[1][0].x));  // empty cells: a gap
  EXPECT_TRUE(std::isnan(take.frames[1][1].z));  // NaN: a gap
  EXPECT_TRUE(std::isnan(take.frames[2][1].z));  // a short row: the rest are gaps
  EXPECT_FLOAT_EQ(take.frames[2][0].x, 3);
}

TEST(MarkerFiles, CsvByHand) {
  const offline::MarkerTake take =
      parseMarkerCsv("frame,time,chin_x,chin_y,chin_z\n0,0,1,2,3\n1,0.04,,,\n2,0.08,3,2,1\n", "take.csv");
  EXPECT_EQ(take.names, std::vector<std::string>{"chin"});
  EXPECT_NEAR(take.rate, 25, 1e-5);
  ASSERT_EQ(take.frames.size(), 3u);
  EXPECT_FLOAT_EQ(take.frames[2][0].x, 3);
  EXPECT_TRUE(std::isnan(take.frames[1][0].y));
}

TEST(MarkerFiles, BadFilesNameTheLine) {
  EXPECT_EQ(
      error([] { parseTrc("hello\n", "t.trc"); }),
      "t.trc:1: face::offline::parseTrc(): header, expected a TRC file (\"PathFileType\" on line 1, 5 header "
      "lines) but got something else");
  std::string feet = kTrc;
  feet.replace(feet.find("\tm\t"), 3, "\tft\t");
  EXPECT_EQ(error([&] { parseTrc(feet, "t.trc"); }),
            "t.trc:3: face::offline::parseTrc(): Units, expected mm or m but got \"ft\"");
  std::string bad = kTrc;
  bad.replace(bad.find("0.003\t0.002\t0.001"), 5, "0.0x3");
  EXPECT_EQ(
      error([&] { parseTrc(bad, "t.trc"); }),
      "t.trc:8: face::offline::parseTrc(): marker \"chin\" X, expected a number or an empty cell but got "
      "\"0.0x3\"");
  // 1e39 is a double but no float: it became an infinite sample, read as a gap.
  std::string huge = kTrc;
  huge.replace(huge.find("0.003\t0.002\t0.001"), 5, "1e39");
  EXPECT_EQ(
      error([&] { parseTrc(huge, "t.trc"); }),
      "t.trc:8: face::offline::parseTrc(): marker \"chin\" X, expected a number or an empty cell but got "
      "\"1e39\"");
  EXPECT_EQ(error([] { parseMarkerCsv("frame,time,chin_x,chin_y,chin_q\n", "t.csv"); }),
            "t.csv:1: face::offline::parseMarkerCsv(): column 5, expected chin_z but got \"chin_q\"");
  EXPECT_EQ(
      error([] { parseMarkerCsv("frame,time,chin_x,chin_y,chin_z\n0,0,1,2,3\n1,0,1,2,3\n", "t.csv"); }),
      "t.csv:3: face::offline::parseMarkerCsv(): time, expected more than the previous row's but got \"0\"");
  EXPECT_EQ(error([] { parseMarkerCsv("frame,time,chin_x,chin_y,chin_z\n0,0,1,2\n", "t.csv"); }),
            "t.csv:2: face::offline::parseMarkerCsv(): row, expected 5 cells as the header but got 4");
}

TEST(MarkerMap, BadMapsNameTheField) {
  const auto load = [](const std::string& text) {
    return error([&] { config::loadText<offline::MarkerMap>(text, "map.yaml"); });
  };
  EXPECT_EQ(load("markers: {chin: \"2.1\", a: \"9.3\", b: \"10.1\"}\nstable: [a, b]\n"),
            "map.yaml:1:1: config::load(): stable, expected at least 3 markers but got 2");
  EXPECT_EQ(load("markers: {chin: \"2.99\", a: \"9.3\", b: \"10.1\", c: \"10.2\"}\nstable: [a, b, c]\n"),
            "map.yaml:1:1: config::load(): markers.chin, expected an MPEG-4 FDP id such as \"2.1\" but got "
            "\"2.99\"");
  EXPECT_EQ(
      load("markers: {chin: \"2.1\", a: \"9.3\", b: \"10.1\", c: \"10.2\"}\nstable: [a, b, d]\n"),
      "map.yaml:1:1: config::load(): stable, expected names of markers listed under markers but got \"d\"");
  EXPECT_EQ(
      load("markers: {chin: \"2.1\", a: \"2.1\", b: \"10.1\", c: \"10.2\"}\nstable: [a, b, c]\n"),
      "map.yaml:1:1: config::load(): markers.a, expected one marker per FDP but got a second marker on 2.1");
  EXPECT_EQ(
      load("markers: {chin: \"2.1\", a: \"9.3\", b: \"10.1\", c: \"10.2\"}\nstable: [a, b, c]\nunits: mm\n"),
      "map.yaml:3:1: config::load(): unknown key units, expected one of: markers, stable but got \"units\"");
  const std::filesystem::path empty = std::filesystem::temp_directory_path() / "mien-empty-marker-map.yaml";
  std::ofstream(empty) << "# nothing\n";
  EXPECT_EQ(
      error([&] { offline::loadMarkerMap(empty); }),
      empty.string() + ": face::offline::loadMarkerMap(): stable, expected at least 3 markers but got 0");
  const offline::MarkerMap shipped =
      offline::loadMarkerMap(config::shippedConfigDir() / "examples" / "capture" / "markers-27.yaml");
  EXPECT_EQ(shipped.markers.size() - shipped.stable.size(), 27u);
}

// A model of four feature points and nothing else: enough for the checks made before the FAPU.
FaceModel fourPoints() {
  FaceModel model;
  model.name = "four";
  model.meshes.resize(1);
  model.meshes[0].positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const char* ids[] = {"2.1", "9.3", "10.1", "10.2"};
  for (std::uint32_t v = 0; v < 4; ++v) model.feature_points.push_back({*parseFdpId(ids[v]), 0, v});
  std::sort(model.feature_points.begin(), model.feature_points.end(),
            [](const FeaturePoint& a, const FeaturePoint& b) { return a.id < b.id; });
  return model;
}

TEST(MarkerImport, BadTakesAndMapsNameTheMarker) {
  const auto map = config::loadText<offline::MarkerMap>(
      "markers: {chin: \"2.1\", nose: \"9.3\", ear_l: \"10.1\", ear_r: \"10.2\"}\nstable: [nose, ear_l, "
      "ear_r]\n",
      "map.yaml");
  offline::MarkerTake take;
  take.names = {"chin", "nose", "ear_l", "ear_r"};
  take.rate = 100;
  take.frames = {{{0, 0, 0}, {10, 0, 0}, {20, 0, 0}, {30, 0, 0}}};  // the stable three in a line
  const FaceModel model = fourPoints();
  EXPECT_EQ(error([&] { offline::importMarkers(take, map, model, 0); }),
            "face::offline::importMarkers(): stable markers nose, ear_l, ear_r in the neutral frame, "
            "expected points "
            "that span a plane but got points in a line or in one place");
  EXPECT_EQ(error([&] { offline::importMarkers(take, map, model, 1); }),
            "face::offline::importMarkers(): neutral frame, expected one of 0-0 but got 1");
  take.frames[0][0] = glm::vec3(std::nanf(""));
  EXPECT_EQ(error([&] { offline::importMarkers(take, map, model, 0); }),
            "face::offline::importMarkers(): marker \"chin\", expected a sample in the neutral frame 0 but "
            "got a gap");
  take.names[0] = "jaw";
  EXPECT_EQ(error([&] { offline::importMarkers(take, map, model, 0); }),
            "face::offline::importMarkers(): marker \"chin\" of the map, expected a marker of the take but "
            "got none "
            "of that name (the take has jaw, nose, ear_l, ear_r)");
}

// A rotation R = Ry(yaw) Rx(pitch) Rz(roll), the deformer's order.
glm::mat3 headRotation(float pitch, float yaw, float roll) {
  const float cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
  const float cr = std::cos(roll), sr = std::sin(roll);
  const glm::mat3 ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);  // column-major
  const glm::mat3 rx(1, 0, 0, 0, cp, sp, 0, -sp, cp);
  const glm::mat3 rz(cr, sr, 0, -sr, cr, 0, 0, 0, 1);
  return ry * rx * rz;
}

// Synthetic truth: the ICT head (cm) going from neutral through jawOpen, mouthSmile_L and
// browInnerUp blends over 48 frames; the mapped FDP vertices as markers in millimetres, in a lab
// frame (z up, offset), under a random rigid head motion (up to 0.25 rad about each axis, 30 mm),
// with N(0, 0.5 mm) noise on every coordinate and 6 samples of one lip marker missing; written as
// TRC, read back and imported. Recovered: the FAPs of every mapped FDP against fitFaps of the
// noise-free posed head (RMS in mm, as v * FAPU), and the head rotation against the truth (degrees).
TEST(MarkerImport, RecoversFapsAndHeadMotionOfIctShapes) {
  MIEN_REQUIRE_SHARED_DATA(ict, "ict-facekit");
  using namespace offline;
  const FaceModel neutral =
      test::rigged(loadFaceModel((ict / "generic_neutral_mesh.obj").string(), {}, nullptr),
                   readLandmarks(ict / "vertex_indices.json"));
  const MarkerMap map =
      loadMarkerMap(config::shippedConfigDir() / "examples" / "capture" / "markers-27.yaml");
  const char* shape_names[] = {"jawOpen", "mouthSmile_L", "browInnerUp_L", "browInnerUp_R"};
  std::vector<FaceModel> shapes;
  for (const char* name : shape_names)
    shapes.push_back(readObjPose(neutral, ict / "expressions" / (std::string(name) + ".obj")));

  constexpr int kFrames = 48;
  std::mt19937 random(17);
  std::normal_distribution<float> noise(0.0f, 0.5f);
  std::uniform_real_distribution<float> angle(-0.25f, 0.25f), shift(-30.0f, 30.0f);
  const glm::mat3 lab(1, 0, 0, 0, 0, 1, 0, -1, 0);  // model y up -> lab z up
  const glm::vec3 lab_offset(120, -40, 1500);
  std::vector<FaceModel> truth;
  std::vector<glm::mat3> head_truth;
  std::ostringstream trc;
  trc << "PathFileType\t4\t(X/Y/Z)\tsynthetic.trc\n"
         "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
      << "60\t60\t" << kFrames << "\t" << map.markers.size() << "\tmm\nFrame#\tTime";
  for (const auto& [name, fdp] : map.markers) trc << "\t" << name << "\t\t";
  trc << "\n\t";
  for (std::size_t m = 0; m < map.markers.size(); ++m)
    trc << "\tX" << m + 1 << "\tY" << m + 1 << "\tZ" << m + 1;
  trc << "\n";
  for (int f = 0; f < kFrames; ++f) {
    const float t = static_cast<float>(f) / (kFrames - 1);
    const float weights[] = {std::sin(3.14159f * t) * 0.8f, t > 0.5f ? 2 * (t - 0.5f) : 0.0f,
                             std::fmod(t * 3, 1.0f) * 0.7f, std::fmod(t * 3, 1.0f) * 0.7f};
    FaceModel posed = neutral;
    for (std::size_t s = 0; s < shapes.size(); ++s) {
      for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
        for (std::size_t v = 0; v < neutral.meshes[m].positions.size(); ++v) {
          posed.meshes[m].positions[v] += (f == 0 ? 0.0f : weights[s]) *
                                          (shapes[s].meshes[m].positions[v] - neutral.meshes[m].positions[v]);
        }
      }
    }
    const glm::mat3 head = f == 0 ? glm::mat3(1) : headRotation(angle(random), angle(random), angle(random));
    const glm::vec3 move = f == 0 ? glm::vec3(0) : glm::vec3(shift(random), shift(random), shift(random));
    head_truth.push_back(head);
    trc << f + 1 << "\t" << f / 60.0;
    for (const auto& [name, fdp] : map.markers) {
      const FeaturePoint* point = neutral.find(*parseFdpId(fdp));
      ASSERT_NE(point, nullptr) << fdp;
      const glm::vec3 at = posed.meshes[point->mesh].positions[point->vertex] * 10.0f;  // mm
      const glm::vec3 p =
          lab * (head * at + move) + lab_offset + glm::vec3(noise(random), noise(random), noise(random));
      if (name == "lip_lower_l" && f >= 20 && f < 26) {
        trc << "\t\t\t";
      } else {
        trc << "\t" << p.x << "\t" << p.y << "\t" << p.z;
      }
    }
    trc << "\n";
    truth.push_back(std::move(posed));
  }
  const MarkerTake take = parseTrc(trc.str(), "synthetic.trc");
  const MarkerImport result = importMarkers(take, map, neutral, 0);
  ASSERT_EQ(result.faps.frames.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(result.filled, (std::vector<std::pair<std::string, std::size_t>>{{"lip_lower_l", 6}}));
  EXPECT_TRUE(result.unmapped.empty());
  EXPECT_EQ(result.faps.fps, 60);

  const Fapu fapu = modelFapu(neutral);
  double fap_error = 0, fap_motion = 0, worst_angle = 0;
  std::size_t count = 0;
  for (int f = 0; f < kFrames; ++f) {
    const FapValues expected = fitFaps(neutral, truth[static_cast<std::size_t>(f)]);
    for (const FapInfo& info : fapTable()) {
      const std::size_t k = static_cast<std::size_t>(info.number - 1);
      if (info.motion != Motion::kTranslate || !result.faps.frames[0].mask[k]) continue;
      const double unit = fapu.of(info.unit) * 10.0;  // mm per FAPU
      const double off = (result.faps.frames[static_cast<std::size_t>(f)].values[k] - expected[k]) * unit;
      fap_error += off * off;
      fap_motion += expected[k] * unit * expected[k] * unit;
      ++count;
    }
    const glm::vec3 angles = result.head[static_cast<std::size_t>(f)];
    const glm::mat3 recovered = headRotation(angles.x, angles.y, angles.z);
    const glm::mat3 difference = recovered * glm::transpose(head_truth[static_cast<std::size_t>(f)]);
    const double cosine =
        std::clamp((difference[0][0] + difference[1][1] + difference[2][2] - 1.0) / 2.0, -1.0, 1.0);
    worst_angle = std::max(worst_angle, std::acos(cosine) * 180.0 / 3.14159265358979);
  }
  const double rms = std::sqrt(fap_error / static_cast<double>(count));
  const double motion = std::sqrt(fap_motion / static_cast<double>(count));
  std::printf(
      "marker import on synthetic truth: FAP RMS error %.3f mm (FAP motion RMS %.3f mm), head rotation worst "
      "%.3f deg, stable-marker fit RMS %.3f mm\n",
      rms, motion, worst_angle, result.fit_rms_mm);
  // Measured (seeds 17, 5, 99): FAP RMS 0.70-0.92 mm, the noise of a displacement between two noisy
  // samples alone being 0.71 mm; head rotation worst 0.65-0.85 degrees. The FAP motion (3.7 mm RMS)
  // counts the lower lip relative to the jaw, as mien's FAPs do (fap_fit.h), so the noise is a
  // quarter of it.
  EXPECT_LT(rms, 1.2);
  EXPECT_LT(rms, 0.3 * motion);
  EXPECT_LT(worst_angle, 1.2);
}

}  // namespace
}  // namespace mien::face
