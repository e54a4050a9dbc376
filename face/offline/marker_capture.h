// Optical motion capture to MPEG-4 FAPs (Garchery et al.'s §3.2): markers glued on a performer's
// feature points, their trajectories (TRC or CSV), the head's rigid motion removed, the rest turned
// into FAPs by the standard's definitions in the FAPU of the model the markers are mapped to.
//
// Files:
//   TRC (OpenSim's text format, tab-separated): line 1 "PathFileType ...", line 2 the keys of
//     line 3 (DataRate ... NumFrames NumMarkers Units ...), line 4 "Frame#  Time  NAME  ...", one
//     name per marker (its X Y Z below), line 5 the X1 Y1 Z1 ... labels, then one row per frame:
//     frame number, time (s), x y z per marker. Units "mm" or "m".
//   CSV (comma-separated, millimetres): a header "frame,time,NAME_x,NAME_y,NAME_z,..." (the suffixes
//     _x/_y/_z in either case, in that order per marker), then one row per frame.
//   In both, an empty cell or NaN is a gap: a marker missing in that frame.
//   MAP.yaml (kind capture-markers, `mien config dump capture-markers`): `markers`, marker name ->
//     the FDP it sits on ("2.1"); `stable`, the markers that move only with the head (forehead,
//     nose bridge, ears; at least 3, not in a line). Markers in the file but not in the map are
//     reported and left out.
//
// Gaps: every mapped marker must be present in the neutral frame. The head's motion of a frame is
// fitted to the stable markers present in it (at least 3; a frame with fewer takes the rotation and
// translation interpolated, slerp and linear, between the nearest fitted frames, and is counted).
// A marker's gaps are filled by linear interpolation between its nearest samples in the head-fixed
// frame (step 2's coordinates; held at the ends) and counted.
//
// Per frame t, with P0 the markers in the neutral frame (--neutral-frame, default 0):
//   1. Head motion: the rotation R_t and translation T_t that best carry the stable markers from P0
//      to frame t in the least-squares sense (Kabsch / Umeyama's closed form, Eigen::umeyama
//      without scale).
//   2. Local motion: d_i = R_t^T (p_i - T_t) - p0_i for every marker (the head's motion undone).
//   3. Into the model: the similarity (scale s, rotation A, translation; Umeyama with scale) that
//      best carries P0 onto the model's FDPs of the same markers; d_i becomes s A d_i in model
//      units, R_t becomes A R_t A^T.
//   4. FAPs: each translation FAP whose FDP carries a marker gets v = sign * (s A d_i)[axis] / FAPU
//      of the model (fap_fit.h's fapsFromFdpMotion: the FDPs the jaw carries read relative to the
//      jaw's marker 2.1, unidirectional FAPs clamped at 0). The head's rotation
//      gives FAPs 48-50 as the deformer composes them, R = Ry(yaw) Rx(pitch) Rz(roll):
//      pitch = asin(-R12), yaw = atan2(R02, R22), roll = atan2(R10, R11), in 1e-5 rad.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "config/schema.h"
#include "face/face_model.h"
#include "face/fap_file.h"

namespace mien::face::offline {

struct MarkerMap {
  config::OrderedMap<std::string> markers;  // marker name -> FDP id text
  std::vector<std::string> stable;
  void describe(config::Schema& s);
};

MarkerMap loadMarkerMap(const std::filesystem::path& file);

// Marker trajectories in millimetres, NaN where a marker is missing.
struct MarkerTake {
  std::vector<std::string> names;
  double rate = 0;                             // frames per second (TRC DataRate; CSV from its times)
  std::vector<std::vector<glm::vec3>> frames;  // [frame][marker]
};

// Reads a .trc or a .csv (by extension). Throws InputError with file:line for bad input.
MarkerTake readMarkerFile(const std::filesystem::path& file);
MarkerTake parseTrc(std::string_view text, std::string_view source);
MarkerTake parseMarkerCsv(std::string_view text, std::string_view source);

struct MarkerImport {
  FapSequence faps;
  std::vector<std::string> unmapped;                        // markers in the file, not in the map
  std::vector<std::pair<std::string, std::size_t>> filled;  // marker, gap samples interpolated
  std::vector<glm::vec3> head;                              // per frame: pitch, yaw, roll (rad)
  std::size_t head_interpolated = 0;  // frames with fewer than 3 stable markers: head interpolated
  float fit_rms_mm = 0;               // RMS of the stable markers about their rigid fit, over all frames (mm)
};

// Steps 1-4 above. Throws InputError when a mapped marker is not in the take or has a gap in the
// neutral frame, the neutral frame is out of range, the stable markers do not span a plane there
// (second singular value under 1 % of the first), no frame has 3 stable markers, or the model lacks
// a mapped FDP.
MarkerImport importMarkers(const MarkerTake& take, const MarkerMap& map, const FaceModel& model,
                           std::size_t neutral_frame);

}  // namespace mien::face::offline
