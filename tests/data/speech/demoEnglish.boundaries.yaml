# mien's phone-boundary annotation of ../shared/data/crystal-ttvs/Demo/demoEnglish.wav (Crystal TTVS
# demo, 16 kHz mono, "Getting married is something you do not want to take lightly."). This is our
# annotation of third-party audio, not the audio; the audio stays in the shared data.
#
# Why our own: the demo's demoEnglish.txt is not a timing of this recording. Its durations sum to
# 3.62 s with a 0.22 s lead and a 0.22 s pause, while the audio's first burst is at 0.395 s, its pause
# lasts 0.335 s (1.750-2.085 s) and its last vowel ends near 3.80 s; the offset between file and
# audio varies inside phrases (tests/speech/align_test.cpp prints the aligners against both).
#
# Method: every boundary below was read off the waveform, never off an aligner's output, in 5 ms
# steps of three measures over a 10 ms window centred on each step: RMS level (dB re full scale),
# zero crossings in the window (zc), and nothing else. A "plateau" is the mean level of the steady
# frames of the segment named. One rule per kind of boundary, the boundary being the centre of the
# first step that meets it:
#   closure     a stop's start after a vowel or sonorant: RMS more than 10 dB below the plateau
#               of the segment before;
#   voicing     a vowel's or sonorant's start after a stop's burst, a fricative or a pause: RMS within
#               10 dB of the segment's plateau with zc < 30 (no frication), holding for 20 ms;
#   midpoint    a nasal's start after a vowel, or a vowel's start after a nasal, liquid or glide:
#               RMS crosses the midpoint (in dB) between the two plateaus;
#   nasal-nasal the RMS minimum between two nasals;
#   frication   a sibilant's start after a vowel: zc >= 50, holding for 20 ms;
#   pause       speech to pause and back: RMS crosses -55 dB (the file's noise floor is below -70 dB,
#               its speech -16 to -35 dB).
# Boundaries these rules cannot place are left out and listed as such: between a glide or liquid
# and a vowel where the level does not change ("you", "married"'s r), between two fricatives or two
# stops of one closure, the first stop's start (it follows silence) and the last vowel's end (it
# fades into creak).
#
# phones: the demo's own phone labels (ARPAbet, as demoEnglish.txt lists them), index 0..38.
# boundaries: [phone index, start or end of that phone, seconds, rule, what the waveform shows].
phones: [g, eh, t, ax, ng, m, eh, r, iy, d, ax, z, s, ah, m, th, ax, ng, y, uw, d, uw, n, aa, t, w, aa, n, t, t,
         ax, t, ey, k, l, ay, t, l, iy]
boundaries:
  - [1, start, 0.420, voicing, "Getting: after the g burst at 0.395; -26.6 dB, zc 11"]
  - [2, start, 0.515, closure, "the flap: eh's plateau -17.2 dB, -29.6 dB here"]
  - [3, start, 0.535, voicing, "after the flap's release at 0.530; -31.6 dB, zc 6"]
  - [4, start, 0.575, midpoint, "ax -23.9 dB to ng -27.7 dB; -25.9 dB here"]
  - [5, start, 0.715, nasal-nasal, "ng to m of married: minimum -38.7 dB"]
  - [6, start, 0.755, midpoint, "m -28.8 dB to eh -24.8 dB; -26.7 dB here"]
  - [9, start, 0.975, closure, "married's d: iy's plateau -27 dB, -38.6 dB here"]
  - [11, start, 1.205, frication, "is: zc 63, 82, 78, 99 from here (the vowel before: zc 3-12)"]
  - [13, start, 1.385, voicing, "something: after the s (zc 120-133); -29.9 dB, zc 17"]
  - [14, start, 1.440, midpoint, "ah -24.4 dB to m -27.0 dB; -26.1 dB here"]
  - [15, start, 1.530, closure, "th (realised as a stop): m's plateau -27 dB, -38.9 dB here"]
  - [16, start, 1.605, voicing, "after th's release (1.575-1.600, zc 10-23); -29.2 dB, zc 4"]
  - [17, start, 1.665, midpoint, "ax -26.7 dB to ng -28.1 dB; -28.3 dB here"]
  - [17, end, 1.750, pause, "-44.9 dB at 1.745, -58.4 dB here; digital silence from 1.770"]
  - [18, start, 2.085, pause, "-58.9 dB at 2.080, -51.2 dB here"]
  - [20, start, 2.220, closure, "do's d: uw's plateau -21 dB, -32.0 dB here; burst at 2.285"]
  - [21, start, 2.310, voicing, "after the d burst (2.285-2.305, zc 35-86); -28.1 dB, zc 26"]
  - [23, start, 2.490, midpoint, "not: n -24.0 dB to aa -20.5 dB; -22.2 dB here"]
  - [24, start, 2.625, closure, "not's t: aa's plateau -21.3 dB, -32.3 dB here"]
  - [25, start, 2.705, voicing, "want: after the closure (-57 to -62 dB); -35.5 dB, zc 4"]
  - [26, start, 2.770, midpoint, "w -30.3 dB to aa -22.2 dB; -25.4 dB here"]
  - [27, start, 2.880, midpoint, "aa -22.2 dB to n -24.8 dB; -23.7 dB here"]
  - [28, start, 2.925, closure, "want's t: n's plateau -24.8 dB, -38.0 dB here; a weak release at 2.955"]
  - [30, start, 3.055, voicing, "to: after the t burst at 3.010 (zc 56-96); -27.9 dB, zc 11"]
  - [31, start, 3.105, closure, "take's t: ax's plateau -22.6 dB, -34.9 dB here"]
  - [32, start, 3.245, voicing, "take: after the t burst at 3.180 and 60 ms of aspiration; -28.0 dB, zc 10"]
  - [33, start, 3.315, closure, "take's k: ey's plateau -21.9 dB, -33.3 dB here"]
  - [34, start, 3.385, voicing, "lightly: after the k burst (3.360-3.375, zc 21-30); -35.7 dB, zc 6"]
  - [35, start, 3.425, midpoint, "l -29.3 dB to ay -23.8 dB; -24.7 dB here"]
  - [36, start, 3.575, closure, "lightly's t: ay's plateau -24 dB, -38.6 dB here"]
  - [37, start, 3.690, voicing, "after the t release at 3.675; -40.0 dB, zc 14 (l's plateau -34.6 dB)"]
  - [38, start, 3.720, midpoint, "l -34.6 dB to iy -29.9 dB; -31.0 dB here"]
