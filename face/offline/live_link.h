// ARKit weights from a file: the CSV that Epic's Live Link Face app records (one row per frame,
// ARKit's 52 blendshapes and the head and eye angles), turned into MPEG-4 FAPs (face/arkit.h).
//
// What is read: a header row naming the columns, then one row per frame, comma-separated, no
// quoting. Columns by name (the first letter's case ignored, as findArkitBlendshape does):
//   Timecode, BlendShapeCount   read past (the frame rate is the caller's: Live Link Face records
//                               at 60 fps unless set otherwise);
//   the 52 ARKit names          required, each a weight in [0, 1] (anything else is an error);
//   HeadYaw, HeadPitch, HeadRoll        optional, radians within a turn (|a| <= 2 pi): FAPs 49, 48, 50
//   (head_yaw, head_pitch,
//                               head_roll) = angle / 1e-5 (AU), signs taken as the standard's (yaw
//                               to the face's left, pitch down, roll to its right positive): no
//                               recording is at hand to check Live Link Face's own;
//   LeftEyeYaw, LeftEyePitch, RightEyeYaw, RightEyePitch   optional, radians: FAPs 23, 25, 24, 26;
//   LeftEyeRoll, RightEyeRoll   read past (MPEG-4 has no eyeball roll).
// Any other column is an error (nothing is dropped unseen). Blank lines are skipped; a file without
// a row of frames after its header is an error.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "face/arkit.h"
#include "face/fap_file.h"

namespace mien::face::offline {

struct LiveLinkFrame {
  ArkitWeights weights{};
  // FAPs 48-50 and 23-26 as read (AU); absent columns leave them 0, `has_head` / `has_eyes` false.
  float head_pitch = 0, head_yaw = 0, head_roll = 0;
  float left_eye_yaw = 0, left_eye_pitch = 0, right_eye_yaw = 0, right_eye_pitch = 0;
};

struct LiveLinkTake {
  std::vector<LiveLinkFrame> frames;
  bool has_head = false;
  bool has_eyes = false;
};

// Parses the CSV text; `source` names it in errors ("source:line: face::offline::readLiveLinkCsv():
// ..."). Throws InputError for a missing header, a missing ARKit column, an unknown or repeated
// column, a row of another width or a cell that is not a number.
LiveLinkTake parseLiveLinkCsv(std::string_view text, std::string_view source);
LiveLinkTake readLiveLinkCsv(const std::filesystem::path& file);

// The take as FAP frames at `fps`: FAPs 3-68 from the weights through `map` (weightsToFaps), every
// FAP any row of the map moves masked in every frame; 48-50 and 23-26 from the angle columns when
// present (masked then).
FapSequence liveLinkToFaps(const LiveLinkTake& take, const ArkitFapMap& map, double fps);

}  // namespace mien::face::offline
