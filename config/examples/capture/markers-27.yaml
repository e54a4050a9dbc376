# A marker map for `mien capture import TAKE.trc --model MODEL --markers markers-27.yaml -o OUT.fap`
# (face/offline/marker_capture.h): 27 face markers on MPEG-4 feature points, the order of size
# Kshirsagar et al. 2001 recorded speech with on a VICON system (about 27 face markers plus
# head-reference markers; the exact set is not published with the abstract, so this one is mien's),
# plus 6 head-reference markers that move only with the skull.
# Kind: capture-markers (`mien config dump capture-markers`, `mien config check capture-markers FILE`).
# Names are the take's marker names; rename them to match your capture software's labels.
markers:
  # brows: inner, uppermost and outer points (FAPs 31-38)
  brow_inner_l: "4.1"
  brow_inner_r: "4.2"
  brow_mid_l: "4.3"
  brow_mid_r: "4.4"
  brow_outer_l: "4.5"
  brow_outer_r: "4.6"
  # cheeks: centres (puff, FAPs 39-40) and cheek bones (lift, 41-42)
  cheek_l: "5.1"
  cheek_r: "5.2"
  cheekbone_l: "5.3"
  cheekbone_r: "5.4"
  # outer lip contour: middles, corners, and midway between (FAPs 51-60)
  lip_upper_mid: "8.1"
  lip_lower_mid: "8.2"
  lip_corner_l: "8.3"
  lip_corner_r: "8.4"
  lip_upper_l: "8.5"
  lip_upper_r: "8.6"
  lip_lower_l: "8.7"
  lip_lower_r: "8.8"
  # nose: nostril borders and tip (FAPs 61-64)
  nostril_l: "9.1"
  nostril_r: "9.2"
  nose_tip: "9.3"
  # chin and jaw (FAPs 3, 14-18)
  chin: "2.1"
  chin_boss: "2.10"
  chin_corner_l: "2.11"
  chin_corner_r: "2.12"
  jaw_l: "2.13"
  jaw_r: "2.14"
  # head reference: hairline, nose bone, ear tops
  forehead: "11.1"
  forehead_r: "11.2"
  forehead_l: "11.3"
  nose_bridge: "9.12"
  ear_l: "10.1"
  ear_r: "10.2"
# The rigid head motion is fitted to these (at least 3, not in a line).
stable: [forehead, forehead_r, forehead_l, nose_bridge, ear_l, ear_r]
