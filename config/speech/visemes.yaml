# The 15 MPEG-4 visemes (visemes.csv, ISO/IEC 14496-2 numbering 0-14), each a target shape of
# the speech FAPs in FAPU (jaw and lips in MNS, corner stretch in MW, tongue in MNS/MW), with its
# Cohen-Massaro dominance (alpha: magnitude; anticipation / carryover: decay rates theta in 1/s
# before / after the segment's centre) and the legibility constraint it keeps under any expression.
# Signs follow the standard: open_jaw > 0 opens; lower_t_midlip > 0 lowers the upper lip (closes);
# raise_b_midlip > 0 raises the lower lip (closes); stretch > 0 widens; push > 0 protrudes.
# Values are mien's own, of the magnitudes the Xface/Crystal TTVS viseme tables use.
# Kind: speech-visemes (`mien config dump speech-visemes`).
visemes:
  # 0 sil: neutral: silence and pauses
  - name: sil
    faps: {}
    dominance: 3
    anticipation: 16
    carryover: 16
    constraint: none
  # 1 PP: p, b, m: lips closed, slightly pressed and pushed
  - name: PP
    faps: {open_jaw: 20, lower_t_midlip: 12, raise_b_midlip: 12, stretch_l_cornerlip: -10, stretch_r_cornerlip: -10, lower_t_lip_lm: 10, lower_t_lip_rm: 10, raise_b_lip_lm: 11, raise_b_lip_rm: 11, push_b_lip: 25, push_t_lip: 20, lower_t_midlip_o: 11, raise_b_midlip_o: 11, stretch_l_cornerlip_o: -10, stretch_r_cornerlip_o: -10, lower_t_lip_lm_o: 10, lower_t_lip_rm_o: 10, raise_b_lip_lm_o: 10, raise_b_lip_rm_o: 10}
    dominance: 6
    anticipation: 32
    carryover: 36
    constraint: bilabial
  # 2 FF: f, v: lower lip tucked to the upper teeth
  - name: FF
    faps: {open_jaw: 60, lower_t_midlip: -45, stretch_l_cornerlip: -10, stretch_r_cornerlip: -10, lower_t_lip_lm: -38, lower_t_lip_rm: -38, push_b_lip: -40, push_t_lip: 10, lower_t_midlip_o: -40, stretch_l_cornerlip_o: -10, stretch_r_cornerlip_o: -10, lower_t_lip_lm_o: -36, lower_t_lip_rm_o: -36}
    dominance: 4
    anticipation: 32
    carryover: 36
    constraint: labiodental
  # 3 TH: th: tongue tip between the teeth
  - name: TH
    faps: {open_jaw: 100, lower_t_midlip: -60, raise_b_midlip: -70, stretch_l_cornerlip: 10, stretch_r_cornerlip: 10, lower_t_lip_lm: -51, lower_t_lip_rm: -51, raise_b_lip_lm: -63, raise_b_lip_rm: -63, raise_tongue_tip: 60, thrust_tongue_tip: 220, lower_t_midlip_o: -54, raise_b_midlip_o: -63, stretch_l_cornerlip_o: 10, stretch_r_cornerlip_o: 10, lower_t_lip_lm_o: -48, lower_t_lip_rm_o: -48, raise_b_lip_lm_o: -60, raise_b_lip_rm_o: -60}
    dominance: 2.5
    anticipation: 28
    carryover: 32
    constraint: none
  # 4 DD: t, d: tongue tip on the alveolar ridge
  - name: DD
    faps: {open_jaw: 90, lower_t_midlip: -50, raise_b_midlip: -70, stretch_l_cornerlip: 10, stretch_r_cornerlip: 10, lower_t_lip_lm: -42, lower_t_lip_rm: -42, raise_b_lip_lm: -63, raise_b_lip_rm: -63, raise_tongue_tip: 250, lower_t_midlip_o: -45, raise_b_midlip_o: -63, stretch_l_cornerlip_o: 10, stretch_r_cornerlip_o: 10, lower_t_lip_lm_o: -40, lower_t_lip_rm_o: -40, raise_b_lip_lm_o: -60, raise_b_lip_rm_o: -60}
    dominance: 1.8
    anticipation: 28
    carryover: 32
    constraint: none
  # 5 kk: k, g: tongue body raised to the velum
  - name: kk
    faps: {open_jaw: 120, lower_t_midlip: -60, raise_b_midlip: -90, lower_t_lip_lm: -51, lower_t_lip_rm: -51, raise_b_lip_lm: -81, raise_b_lip_rm: -81, raise_tongue: 220, lower_t_midlip_o: -54, raise_b_midlip_o: -81, lower_t_lip_lm_o: -48, lower_t_lip_rm_o: -48, raise_b_lip_lm_o: -76, raise_b_lip_rm_o: -76}
    dominance: 1.4
    anticipation: 28
    carryover: 32
    constraint: none
  # 6 CH: ch, j, sh: lips protruded and squared
  - name: CH
    faps: {open_jaw: 70, lower_t_midlip: -90, raise_b_midlip: -80, stretch_l_cornerlip: -80, stretch_r_cornerlip: -80, lower_t_lip_lm: -76, lower_t_lip_rm: -76, raise_b_lip_lm: -72, raise_b_lip_rm: -72, push_b_lip: 140, push_t_lip: 150, raise_tongue_tip: 180, lower_t_midlip_o: -81, raise_b_midlip_o: -72, stretch_l_cornerlip_o: -80, stretch_r_cornerlip_o: -80, lower_t_lip_lm_o: -72, lower_t_lip_rm_o: -72, raise_b_lip_lm_o: -68, raise_b_lip_rm_o: -68}
    dominance: 3
    anticipation: 26
    carryover: 30
    constraint: none
  # 7 SS: s, z: teeth close, lips slightly spread
  - name: SS
    faps: {open_jaw: 40, lower_t_midlip: -50, raise_b_midlip: -50, stretch_l_cornerlip: 40, stretch_r_cornerlip: 40, lower_t_lip_lm: -42, lower_t_lip_rm: -42, raise_b_lip_lm: -45, raise_b_lip_rm: -45, raise_tongue_tip: 160, lower_t_midlip_o: -45, raise_b_midlip_o: -45, stretch_l_cornerlip_o: 40, stretch_r_cornerlip_o: 40, lower_t_lip_lm_o: -40, lower_t_lip_rm_o: -40, raise_b_lip_lm_o: -42, raise_b_lip_rm_o: -42}
    dominance: 3
    anticipation: 28
    carryover: 32
    constraint: none
  # 8 nn: n, l: tongue tip up, jaw half open
  - name: nn
    faps: {open_jaw: 80, lower_t_midlip: -50, raise_b_midlip: -60, lower_t_lip_lm: -42, lower_t_lip_rm: -42, raise_b_lip_lm: -54, raise_b_lip_rm: -54, raise_tongue_tip: 280, lower_t_midlip_o: -45, raise_b_midlip_o: -54, lower_t_lip_lm_o: -40, lower_t_lip_rm_o: -40, raise_b_lip_lm_o: -51, raise_b_lip_rm_o: -51}
    dominance: 1.4
    anticipation: 28
    carryover: 32
    constraint: none
  # 9 RR: r: slight rounding
  - name: RR
    faps: {open_jaw: 90, lower_t_midlip: -70, raise_b_midlip: -80, stretch_l_cornerlip: -50, stretch_r_cornerlip: -50, lower_t_lip_lm: -60, lower_t_lip_rm: -60, raise_b_lip_lm: -72, raise_b_lip_rm: -72, push_b_lip: 80, push_t_lip: 80, raise_tongue_tip: 100, lower_t_midlip_o: -63, raise_b_midlip_o: -72, stretch_l_cornerlip_o: -50, stretch_r_cornerlip_o: -50, lower_t_lip_lm_o: -56, lower_t_lip_rm_o: -56, raise_b_lip_lm_o: -68, raise_b_lip_rm_o: -68}
    dominance: 1.5
    anticipation: 24
    carryover: 30
    constraint: none
  # 10 aa: A: open jaw, open lips
  - name: aa
    faps: {open_jaw: 330, lower_t_midlip: -120, raise_b_midlip: -220, stretch_l_cornerlip: 30, stretch_r_cornerlip: 30, lower_t_lip_lm: -102, lower_t_lip_rm: -102, raise_b_lip_lm: -198, raise_b_lip_rm: -198, raise_l_cornerlip: -20, raise_r_cornerlip: -20, raise_tongue: -150, lower_t_midlip_o: -108, raise_b_midlip_o: -198, stretch_l_cornerlip_o: 30, stretch_r_cornerlip_o: 30, lower_t_lip_lm_o: -96, lower_t_lip_rm_o: -96, raise_b_lip_lm_o: -187, raise_b_lip_rm_o: -187, raise_l_cornerlip_o: -20, raise_r_cornerlip_o: -20}
    dominance: 1.2
    anticipation: 24
    carryover: 28
    constraint: none
  # 11 E: e: jaw half open, lips spread a little
  - name: E
    faps: {open_jaw: 210, lower_t_midlip: -100, raise_b_midlip: -150, stretch_l_cornerlip: 60, stretch_r_cornerlip: 60, lower_t_lip_lm: -85, lower_t_lip_rm: -85, raise_b_lip_lm: -135, raise_b_lip_rm: -135, raise_tongue: -40, lower_t_midlip_o: -90, raise_b_midlip_o: -135, stretch_l_cornerlip_o: 60, stretch_r_cornerlip_o: 60, lower_t_lip_lm_o: -80, lower_t_lip_rm_o: -80, raise_b_lip_lm_o: -128, raise_b_lip_rm_o: -128}
    dominance: 1.0
    anticipation: 24
    carryover: 28
    constraint: none
  # 12 ih: I: lips spread, jaw nearly closed
  - name: ih
    faps: {open_jaw: 110, lower_t_midlip: -70, raise_b_midlip: -80, stretch_l_cornerlip: 110, stretch_r_cornerlip: 110, lower_t_lip_lm: -60, lower_t_lip_rm: -60, raise_b_lip_lm: -72, raise_b_lip_rm: -72, raise_l_cornerlip: 20, raise_r_cornerlip: 20, raise_tongue: 120, lower_t_midlip_o: -63, raise_b_midlip_o: -72, stretch_l_cornerlip_o: 110, stretch_r_cornerlip_o: 110, lower_t_lip_lm_o: -56, lower_t_lip_rm_o: -56, raise_b_lip_lm_o: -68, raise_b_lip_rm_o: -68, raise_l_cornerlip_o: 20, raise_r_cornerlip_o: 20}
    dominance: 1.0
    anticipation: 24
    carryover: 28
    constraint: none
  # 13 oh: Q: rounded, jaw open
  - name: oh
    faps: {open_jaw: 240, lower_t_midlip: -110, raise_b_midlip: -170, stretch_l_cornerlip: -120, stretch_r_cornerlip: -120, lower_t_lip_lm: -94, lower_t_lip_rm: -94, raise_b_lip_lm: -153, raise_b_lip_rm: -153, push_b_lip: 140, push_t_lip: 140, raise_tongue: -60, lower_t_midlip_o: -99, raise_b_midlip_o: -153, stretch_l_cornerlip_o: -120, stretch_r_cornerlip_o: -120, lower_t_lip_lm_o: -88, lower_t_lip_rm_o: -88, raise_b_lip_lm_o: -144, raise_b_lip_rm_o: -144}
    dominance: 1.3
    anticipation: 20
    carryover: 28
    constraint: rounded
  # 14 ou: U: strongly rounded and protruded
  - name: ou
    faps: {open_jaw: 120, lower_t_midlip: -60, raise_b_midlip: -70, stretch_l_cornerlip: -200, stretch_r_cornerlip: -200, lower_t_lip_lm: -51, lower_t_lip_rm: -51, raise_b_lip_lm: -63, raise_b_lip_rm: -63, push_b_lip: 220, push_t_lip: 220, raise_tongue: 100, lower_t_midlip_o: -54, raise_b_midlip_o: -63, stretch_l_cornerlip_o: -200, stretch_r_cornerlip_o: -200, lower_t_lip_lm_o: -48, lower_t_lip_rm_o: -48, raise_b_lip_lm_o: -60, raise_b_lip_rm_o: -60}
    dominance: 2.0
    anticipation: 14
    carryover: 28
    constraint: rounded
# Cohen-Massaro exponent c (1: a plain negative exponential).
exponent: 1
# Segments shorter than this (seconds) are widened around their centre for the constraints.
min_duration: 0.04
# Seconds at each end of a pause over which it gives way to its neighbours; inside, the mouth is neutral.
pause_edge: 0.08
legibility:
  # Inner-lip gap FDP 2.2-2.3 of the neutral face, MNS FAPU (MPEG-4's neutral face has its lips touching).
  neutral_lip_gap: 0
  # Share of open_jaw that the lower lip follows on the deformer: 1 on mien's, whose jaw carries the
  # lower lip (face/offline/influence_builder.h; measured by tests/speech/default_head_test); 0 for a
  # rig where only the lip FAPs move the lip points, as MPEG-4 describes open_jaw.
  jaw_lip_coupling: 1
  # open_jaw allowed during p/b/m, MNS FAPU.
  closure_jaw_max: 30
  # Seconds over which a constraint fades in and out around its phoneme.
  closure_ramp: 0.03
  # raise_b_midlip at least this (plus the jaw it follows) during f/v, MNS FAPU.
  labiodental_lower_lip: -60
  # open_jaw at most this during f/v, MNS FAPU.
  labiodental_jaw_max: 90
  # Corner stretch at most this during rounded vowels (corners drawn in), MW FAPU.
  rounding_stretch_max: -40
  # push_t_lip / push_b_lip at least this during rounded vowels, MNS FAPU.
  rounding_protrusion_min: 80
  # Share of the expression's mouth FAPs added to speech.
  expression_mouth_weight: 1
# The jaw partly follows the audio's loudness (speech/loudness.h): after co-articulation,
# open_jaw = (1 - weight) * open_jaw + weight * open_jaw_loud * e(t), e in [0, 1] the loudness
# envelope (RMS over 30 ms every 10 ms, in dB re the utterance's 95th percentile, mapped linearly
# from -range_db to 0 dB onto 0..1, smoothed). Bilabial and labiodental limits apply after it.
jaw_loudness:
  # Share of open_jaw that follows the loudness; 0: the visemes alone.
  weight: 0.5
  # open_jaw at full loudness, MNS FAPU (between E's 210 and aa's 330).
  open_jaw_loud: 250
  # dB below the reference level at which the envelope reaches 0.
  range_db: 24
  # Seconds: sigma of the Gaussian that smooths the envelope (the jaw cannot follow faster).
  smoothing: 0.02
