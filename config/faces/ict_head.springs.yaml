# mien springs of the default head (config/faces/ict_head.obj, the same FDPs): fitted by
#   mien face fit-springs $D/ict-facekit/generic_neutral_mesh.obj --fdp-sidecar ICT.fdp.json \
#     --poses $D/ict-facekit/expressions -o config/faces/ict_head.springs.yaml
# (D = the shared data; the sidecar from `mien face place-fdp ... --landmarks $D/ict-facekit/vertex_indices.json`)
# from the 57 scanned expressions of the ICT FaceKit (MIT: config/faces/ICT-FaceKit-LICENSE), neighbours 4,
# ridge 1. Apply with `mien say --springs config/faces/ict_head.springs.yaml` or `mien face pose MODEL
# --springs FILE`; the method: face/offline/spring_fit.h, the figures: docs/performance.md.
# Multiplies every gain: 1 = as fitted, 0 = springs off. Range: 0 to 10.
strength: 1
# The springs: the steady state of the network, d = u + G u (face/spring_network.h).
springs:
  # Each item:
  #   from: The FDP whose FAP-driven displacement pulls, e.g. "2.1". Required.
  #   axis: The axis of that displacement (the FAPs' axes): x, y or z. One of: x, y, z.
  #   to: The FDP it moves (may be `from`: its axes the FAPs lack). Required.
  #   direction: Direction of the motion of `to`, 3 numbers in the face's frame (x from the right pupil to the left, y up, z out of the face). Required.
  #   gain: Displacement of `to` per unit displacement of `from` (dimensionless). Range: 0 to 100. Required.
  - from: "2.1"
    axis: "y"
    to: "2.1"
    direction: [-0.0007, -0.2151, 0.9766]
    gain: 0.4499
  - from: "2.3"
    axis: "y"
    to: "2.1"
    direction: [0.0028, -0.5968, -0.8024]
    gain: 0.0737
  - from: "2.1"
    axis: "z"
    to: "2.1"
    direction: [-0.0004, 0.6165, 0.7874]
    gain: 0.0863
  - from: "2.1"
    axis: "x"
    to: "2.1"
    direction: [-1, -0.0003, -0.0003]
    gain: 0.1524
  - from: "2.3"
    axis: "z"
    to: "2.1"
    direction: [0.0009, 0.1721, 0.9851]
    gain: 0.2279
  - from: "2.10"
    axis: "y"
    to: "2.1"
    direction: [-0.0008, -0.1872, 0.9823]
    gain: 0.0731
  - from: "8.7"
    axis: "y"
    to: "2.1"
    direction: [-0.2896, 0.5301, -0.797]
    gain: 0.0463
  - from: "8.8"
    axis: "y"
    to: "2.1"
    direction: [0.3028, 0.5482, -0.7796]
    gain: 0.0451
  - from: "2.2"
    axis: "y"
    to: "2.2"
    direction: [0.005, -0.0633, 0.998]
    gain: 0.0544
  - from: "2.3"
    axis: "y"
    to: "2.2"
    direction: [-0.4831, 0.4771, -0.7342]
    gain: 0.0166
  - from: "2.8"
    axis: "y"
    to: "2.2"
    direction: [0.1932, 0.2252, -0.955]
    gain: 0.0738
  - from: "2.3"
    axis: "z"
    to: "2.2"
    direction: [-0.0125, 0.619, -0.7853]
    gain: 0.0195
  - from: "2.2"
    axis: "z"
    to: "2.2"
    direction: [-0.0013, 0.15, -0.9887]
    gain: 0.2277
  - from: "2.10"
    axis: "y"
    to: "2.2"
    direction: [-0.0944, -0.0785, 0.9924]
    gain: 0.0401
  - from: "8.1"
    axis: "y"
    to: "2.2"
    direction: [0.0048, 0.1794, -0.9838]
    gain: 0.0864
  - from: "2.2"
    axis: "y"
    to: "2.3"
    direction: [-0.0005, 0.3384, -0.941]
    gain: 0.0155
  - from: "2.3"
    axis: "y"
    to: "2.3"
    direction: [0.0298, -0.0575, -0.9979]
    gain: 0.0571
  - from: "2.8"
    axis: "y"
    to: "2.3"
    direction: [-0.2157, -0.4358, 0.8738]
    gain: 0.0206
  - from: "2.3"
    axis: "z"
    to: "2.3"
    direction: [0.0007, 0.2104, -0.9776]
    gain: 0.2705
  - from: "2.2"
    axis: "z"
    to: "2.3"
    direction: [0.0012, -0.053, 0.9986]
    gain: 0.0587
  - from: "2.10"
    axis: "y"
    to: "2.3"
    direction: [0.019, -0.1492, -0.9886]
    gain: 0.0665
  - from: "8.1"
    axis: "y"
    to: "2.3"
    direction: [0.0011, 0.1939, -0.981]
    gain: 0.0441
  - from: "2.4"
    axis: "x"
    to: "2.4"
    direction: [-0.1099, 0.1309, -0.9853]
    gain: 0.291
  - from: "2.6"
    axis: "y"
    to: "2.4"
    direction: [0.444, 0.4584, -0.7699]
    gain: 0.0393
  - from: "2.8"
    axis: "y"
    to: "2.4"
    direction: [0.0414, -0.337, 0.9406]
    gain: 0.118
  - from: "2.4"
    axis: "y"
    to: "2.4"
    direction: [-0.0751, -0.4003, 0.9133]
    gain: 0.1102
  - from: "5.1"
    axis: "x"
    to: "2.4"
    direction: [-0.4452, -0.1155, 0.888]
    gain: 0.061
  - from: "8.3"
    axis: "x"
    to: "2.4"
    direction: [-0.077, 0.1311, -0.9884]
    gain: 0.2637
  - from: "8.3"
    axis: "y"
    to: "2.4"
    direction: [0.3889, -0.6555, 0.6473]
    gain: 0.037
  - from: "2.5"
    axis: "x"
    to: "2.5"
    direction: [-0.1098, -0.1308, 0.9853]
    gain: 0.2916
  - from: "2.7"
    axis: "y"
    to: "2.5"
    direction: [-0.4454, 0.4237, -0.7887]
    gain: 0.0391
  - from: "2.9"
    axis: "y"
    to: "2.5"
    direction: [-0.0462, -0.3369, 0.9404]
    gain: 0.1185
  - from: "2.5"
    axis: "y"
    to: "2.5"
    direction: [0.0807, -0.4024, 0.9119]
    gain: 0.1097
  - from: "5.2"
    axis: "x"
    to: "2.5"
    direction: [-0.4525, 0.1155, -0.8843]
    gain: 0.0609
  - from: "8.4"
    axis: "x"
    to: "2.5"
    direction: [-0.0772, -0.1311, 0.9884]
    gain: 0.2642
  - from: "8.4"
    axis: "y"
    to: "2.5"
    direction: [-0.3988, -0.669, 0.6272]
    gain: 0.036
  - from: "2.3"
    axis: "y"
    to: "2.6"
    direction: [-0.3333, -0.3625, -0.8704]
    gain: 0.0371
  - from: "2.6"
    axis: "y"
    to: "2.6"
    direction: [0.5061, 0.1303, -0.8526]
    gain: 0.0334
  - from: "2.8"
    axis: "y"
    to: "2.6"
    direction: [-0.0842, -0.1859, -0.979]
    gain: 0.0455
  - from: "2.3"
    axis: "z"
    to: "2.6"
    direction: [-0.2501, -0.3044, 0.9191]
    gain: 0.1013
  - from: "8.5"
    axis: "y"
    to: "2.6"
    direction: [0.5862, -0.1384, 0.7982]
    gain: 0.0391
  - from: "8.7"
    axis: "y"
    to: "2.6"
    direction: [-0.2112, -0.1738, -0.9619]
    gain: 0.0449
  - from: "2.3"
    axis: "y"
    to: "2.7"
    direction: [0.3287, -0.3772, -0.8659]
    gain: 0.0361
  - from: "2.7"
    axis: "y"
    to: "2.7"
    direction: [-0.4984, 0.1361, -0.8562]
    gain: 0.0342
  - from: "2.9"
    axis: "y"
    to: "2.7"
    direction: [0.0561, -0.1827, -0.9816]
    gain: 0.0459
  - from: "2.3"
    axis: "z"
    to: "2.7"
    direction: [0.2491, -0.3008, 0.9206]
    gain: 0.1021
  - from: "8.6"
    axis: "y"
    to: "2.7"
    direction: [-0.5975, -0.1353, 0.7904]
    gain: 0.0388
  - from: "8.8"
    axis: "y"
    to: "2.7"
    direction: [0.1959, -0.1673, -0.9663]
    gain: 0.0456
  - from: "2.3"
    axis: "y"
    to: "2.8"
    direction: [0.0368, 0.9749, 0.2197]
    gain: 0.0186
  - from: "2.6"
    axis: "y"
    to: "2.8"
    direction: [-0.1601, 0.1171, -0.9801]
    gain: 0.0194
  - from: "2.8"
    axis: "y"
    to: "2.8"
    direction: [0.0942, 0.4308, 0.8975]
    gain: 0.0311
  - from: "2.3"
    axis: "z"
    to: "2.8"
    direction: [-0.2004, 0.6215, 0.7573]
    gain: 0.0525
  - from: "8.5"
    axis: "y"
    to: "2.8"
    direction: [0.5036, 0.3139, -0.8049]
    gain: 0.0042
  - from: "8.7"
    axis: "y"
    to: "2.8"
    direction: [-0.1094, 0.9856, -0.129]
    gain: 0.0105
  - from: "2.3"
    axis: "y"
    to: "2.9"
    direction: [-0.0159, 0.9754, 0.2198]
    gain: 0.0186
  - from: "2.7"
    axis: "y"
    to: "2.9"
    direction: [0.16, 0.1115, -0.9808]
    gain: 0.0191
  - from: "2.9"
    axis: "y"
    to: "2.9"
    direction: [-0.0789, 0.4276, 0.9005]
    gain: 0.0313
  - from: "2.3"
    axis: "z"
    to: "2.9"
    direction: [0.198, 0.6201, 0.7592]
    gain: 0.0526
  - from: "8.6"
    axis: "y"
    to: "2.9"
    direction: [-0.5514, 0.2975, -0.7794]
    gain: 0.0039
  - from: "8.8"
    axis: "y"
    to: "2.9"
    direction: [0.1406, 0.985, -0.1002]
    gain: 0.0105
  - from: "2.2"
    axis: "y"
    to: "2.10"
    direction: [0.0007, 0.4191, -0.9079]
    gain: 0.0052
  - from: "2.3"
    axis: "y"
    to: "2.10"
    direction: [0.0111, -0.9853, 0.1703]
    gain: 0.0138
  - from: "2.3"
    axis: "z"
    to: "2.10"
    direction: [0.0002, -0.1234, -0.9924]
    gain: 0.076
  - from: "2.2"
    axis: "z"
    to: "2.10"
    direction: [0, -0.6414, -0.7672]
    gain: 0.0062
  - from: "2.10"
    axis: "y"
    to: "2.10"
    direction: [0.0037, -0.0825, 0.9966]
    gain: 0.0278
  - from: "8.7"
    axis: "y"
    to: "2.10"
    direction: [0.2227, -0.2961, 0.9288]
    gain: 0.0214
  - from: "8.8"
    axis: "y"
    to: "2.10"
    direction: [-0.2098, -0.2964, 0.9317]
    gain: 0.0215
  - from: "3.1"
    axis: "y"
    to: "3.1"
    direction: [0.8441, 0.4801, -0.2385]
    gain: 0.017
  - from: "3.3"
    axis: "y"
    to: "3.1"
    direction: [-0.0814, 0.8633, -0.4981]
    gain: 0.0039
  - from: "4.1"
    axis: "y"
    to: "3.1"
    direction: [0.4697, 0.7705, -0.4309]
    gain: 0.0077
  - from: "4.3"
    axis: "y"
    to: "3.1"
    direction: [0.4336, 0.7559, -0.4905]
    gain: 0.0215
  - from: "4.5"
    axis: "y"
    to: "3.1"
    direction: [0.3098, 0.8452, -0.4355]
    gain: 0.0124
  - from: "4.1"
    axis: "x"
    to: "3.1"
    direction: [0.6464, 0.4975, -0.5785]
    gain: 0.0047
  - from: "3.2"
    axis: "y"
    to: "3.2"
    direction: [-0.859, 0.4532, -0.2382]
    gain: 0.0168
  - from: "3.4"
    axis: "y"
    to: "3.2"
    direction: [0.08, 0.8535, -0.515]
    gain: 0.0039
  - from: "4.2"
    axis: "y"
    to: "3.2"
    direction: [-0.4558, 0.7961, -0.3981]
    gain: 0.008
  - from: "4.4"
    axis: "y"
    to: "3.2"
    direction: [-0.4311, 0.7654, -0.4779]
    gain: 0.0217
  - from: "4.6"
    axis: "y"
    to: "3.2"
    direction: [-0.3085, 0.8515, -0.424]
    gain: 0.0124
  - from: "4.2"
    axis: "x"
    to: "3.2"
    direction: [0.644, -0.5083, 0.5717]
    gain: 0.0048
  - from: "3.1"
    axis: "y"
    to: "3.3"
    direction: [0.9282, -0.0514, 0.3685]
    gain: 0.0263
  - from: "3.3"
    axis: "y"
    to: "3.3"
    direction: [-0.6017, 0.5461, 0.5828]
    gain: 0.0207
  - from: "4.3"
    axis: "y"
    to: "3.3"
    direction: [0.577, -0.6507, -0.4936]
    gain: 0.0043
  - from: "4.5"
    axis: "y"
    to: "3.3"
    direction: [0.7546, -0.45, -0.4775]
    gain: 0.0026
  - from: "5.3"
    axis: "y"
    to: "3.3"
    direction: [-0.4406, 0.6908, 0.5733]
    gain: 0.0359
  - from: "3.2"
    axis: "y"
    to: "3.4"
    direction: [-0.9276, -0.0629, 0.3682]
    gain: 0.0264
  - from: "3.4"
    axis: "y"
    to: "3.4"
    direction: [0.6093, 0.53, 0.5898]
    gain: 0.021
  - from: "4.4"
    axis: "y"
    to: "3.4"
    direction: [-0.5855, -0.6235, -0.5182]
    gain: 0.0043
  - from: "4.6"
    axis: "y"
    to: "3.4"
    direction: [-0.7605, -0.4231, -0.4926]
    gain: 0.0026
  - from: "5.4"
    axis: "y"
    to: "3.4"
    direction: [0.4531, 0.6635, 0.5954]
    gain: 0.0367
  - from: "3.1"
    axis: "y"
    to: "4.1"
    direction: [0.141, -0.9736, -0.1795]
    gain: 0.0066
  - from: "3.3"
    axis: "y"
    to: "4.1"
    direction: [-0.119, -0.7447, -0.6567]
    gain: 0.0011
  - from: "4.1"
    axis: "y"
    to: "4.1"
    direction: [0.6776, -0.6158, -0.4021]
    gain: 0.0056
  - from: "4.2"
    axis: "y"
    to: "4.1"
    direction: [0.2031, -0.9653, -0.1643]
    gain: 0.0095
  - from: "4.3"
    axis: "y"
    to: "4.1"
    direction: [0.626, -0.3739, -0.6843]
    gain: 0.0115
  - from: "4.1"
    axis: "x"
    to: "4.1"
    direction: [0.4471, -0.0002, -0.8945]
    gain: 0.0046
  - from: "4.2"
    axis: "x"
    to: "4.1"
    direction: [-0.3889, 0.542, 0.745]
    gain: 0.0026
  - from: "3.2"
    axis: "y"
    to: "4.2"
    direction: [-0.1477, -0.9746, -0.1684]
    gain: 0.007
  - from: "3.4"
    axis: "y"
    to: "4.2"
    direction: [0.1206, -0.7915, -0.5992]
    gain: 0.0012
  - from: "4.1"
    axis: "y"
    to: "4.2"
    direction: [-0.189, -0.9665, -0.1737]
    gain: 0.0095
  - from: "4.2"
    axis: "y"
    to: "4.2"
    direction: [-0.5401, -0.7647, -0.3515]
    gain: 0.0065
  - from: "4.4"
    axis: "y"
    to: "4.2"
    direction: [-0.5454, -0.526, -0.6526]
    gain: 0.012
  - from: "4.1"
    axis: "x"
    to: "4.2"
    direction: [-0.3462, -0.5445, -0.764]
    gain: 0.0027
  - from: "4.2"
    axis: "x"
    to: "4.2"
    direction: [0.3966, 0.0445, 0.9169]
    gain: 0.0047
  - from: "3.1"
    axis: "y"
    to: "4.3"
    direction: [0.0878, -0.9626, -0.2564]
    gain: 0.0173
  - from: "3.3"
    axis: "y"
    to: "4.3"
    direction: [-0.2652, -0.9276, -0.263]
    gain: 0.002
  - from: "4.1"
    axis: "y"
    to: "4.3"
    direction: [0.76, -0.3194, -0.566]
    gain: 0.0267
  - from: "4.3"
    axis: "y"
    to: "4.3"
    direction: [0.7512, -0.2235, -0.6211]
    gain: 0.0636
  - from: "4.5"
    axis: "y"
    to: "4.3"
    direction: [0.7401, -0.3645, -0.5652]
    gain: 0.0308
  - from: "4.1"
    axis: "x"
    to: "4.3"
    direction: [0.7323, -0.0058, -0.681]
    gain: 0.0172
  - from: "3.2"
    axis: "y"
    to: "4.4"
    direction: [-0.0857, -0.9621, -0.2587]
    gain: 0.0178
  - from: "3.4"
    axis: "y"
    to: "4.4"
    direction: [0.2704, -0.9257, -0.2647]
    gain: 0.0021
  - from: "4.2"
    axis: "y"
    to: "4.4"
    direction: [-0.7721, -0.259, -0.5804]
    gain: 0.0265
  - from: "4.4"
    axis: "y"
    to: "4.4"
    direction: [-0.7598, -0.1749, -0.6262]
    gain: 0.0631
  - from: "4.6"
    axis: "y"
    to: "4.4"
    direction: [-0.7564, -0.3021, -0.5802]
    gain: 0.0302
  - from: "4.2"
    axis: "x"
    to: "4.4"
    direction: [0.7368, -0.0136, 0.676]
    gain: 0.0172
  - from: "3.1"
    axis: "y"
    to: "4.5"
    direction: [0.2714, -0.8843, -0.38]
    gain: 0.0102
  - from: "3.3"
    axis: "y"
    to: "4.5"
    direction: [-0.347, 0.3566, 0.8674]
    gain: 0.0127
  - from: "4.1"
    axis: "y"
    to: "4.5"
    direction: [0.4689, -0.4297, -0.7717]
    gain: 0.025
  - from: "4.3"
    axis: "y"
    to: "4.5"
    direction: [0.522, -0.3115, -0.794]
    gain: 0.0665
  - from: "4.5"
    axis: "y"
    to: "4.5"
    direction: [0.488, -0.4747, -0.7325]
    gain: 0.0318
  - from: "4.1"
    axis: "x"
    to: "4.5"
    direction: [0.5552, -0.0463, -0.8304]
    gain: 0.0194
  - from: "3.2"
    axis: "y"
    to: "4.6"
    direction: [-0.2977, -0.8698, -0.3934]
    gain: 0.0093
  - from: "3.4"
    axis: "y"
    to: "4.6"
    direction: [0.3462, 0.3573, 0.8674]
    gain: 0.0127
  - from: "4.2"
    axis: "y"
    to: "4.6"
    direction: [-0.4692, -0.431, -0.7708]
    gain: 0.025
  - from: "4.4"
    axis: "y"
    to: "4.6"
    direction: [-0.5223, -0.313, -0.7933]
    gain: 0.0666
  - from: "4.6"
    axis: "y"
    to: "4.6"
    direction: [-0.4883, -0.4764, -0.7312]
    gain: 0.0319
  - from: "4.2"
    axis: "x"
    to: "4.6"
    direction: [0.5553, 0.0472, 0.8303]
    gain: 0.0194
  - from: "2.4"
    axis: "x"
    to: "5.1"
    direction: [-0.0774, 0.1624, -0.9837]
    gain: 0.1655
  - from: "2.6"
    axis: "y"
    to: "5.1"
    direction: [-0.0166, -0.0511, 0.9986]
    gain: 0.0502
  - from: "2.8"
    axis: "y"
    to: "5.1"
    direction: [-0.1674, -0.9607, -0.2215]
    gain: 0.0721
  - from: "2.4"
    axis: "y"
    to: "5.1"
    direction: [-0.0298, -0.2871, 0.9574]
    gain: 0.1786
  - from: "5.1"
    axis: "x"
    to: "5.1"
    direction: [-0.5014, 0.464, -0.7303]
    gain: 0.0248
  - from: "8.3"
    axis: "x"
    to: "5.1"
    direction: [-0.1139, 0.1497, -0.9822]
    gain: 0.1615
  - from: "8.3"
    axis: "y"
    to: "5.1"
    direction: [-0.0014, -0.2533, 0.9674]
    gain: 0.1412
  - from: "2.5"
    axis: "x"
    to: "5.2"
    direction: [-0.0725, -0.1643, 0.9837]
    gain: 0.1651
  - from: "2.7"
    axis: "y"
    to: "5.2"
    direction: [0.0118, -0.0253, 0.9996]
    gain: 0.0502
  - from: "2.9"
    axis: "y"
    to: "5.2"
    direction: [0.1719, -0.9647, -0.1997]
    gain: 0.0714
  - from: "2.5"
    axis: "y"
    to: "5.2"
    direction: [0.0224, -0.2909, 0.9565]
    gain: 0.1763
  - from: "5.2"
    axis: "x"
    to: "5.2"
    direction: [-0.4611, -0.4609, 0.7583]
    gain: 0.0248
  - from: "8.4"
    axis: "x"
    to: "5.2"
    direction: [-0.1079, -0.1511, 0.9826]
    gain: 0.1613
  - from: "8.4"
    axis: "y"
    to: "5.2"
    direction: [-0.0074, -0.2508, 0.968]
    gain: 0.1399
  - from: "3.3"
    axis: "y"
    to: "5.3"
    direction: [-0.4305, 0.5777, 0.6935]
    gain: 0.0207
  - from: "5.1"
    axis: "x"
    to: "5.3"
    direction: [-0.4782, 0.4805, -0.7351]
    gain: 0.037
  - from: "5.3"
    axis: "y"
    to: "5.3"
    direction: [-0.0697, 0.3493, 0.9344]
    gain: 0.094
  - from: "8.3"
    axis: "x"
    to: "5.3"
    direction: [-0.1968, 0.2529, -0.9473]
    gain: 0.0844
  - from: "8.3"
    axis: "y"
    to: "5.3"
    direction: [0.0635, 0.5341, 0.843]
    gain: 0.0562
  - from: "9.1"
    axis: "x"
    to: "5.3"
    direction: [-0.0964, 0.5475, -0.8312]
    gain: 0.0192
  - from: "3.4"
    axis: "y"
    to: "5.4"
    direction: [0.449, 0.5584, 0.6976]
    gain: 0.0201
  - from: "5.2"
    axis: "x"
    to: "5.4"
    direction: [-0.537, -0.4377, 0.7211]
    gain: 0.0382
  - from: "5.4"
    axis: "y"
    to: "5.4"
    direction: [0.0777, 0.345, 0.9354]
    gain: 0.0918
  - from: "8.4"
    axis: "x"
    to: "5.4"
    direction: [-0.2356, -0.2418, 0.9413]
    gain: 0.0844
  - from: "8.4"
    axis: "y"
    to: "5.4"
    direction: [-0.0384, 0.5226, 0.8517]
    gain: 0.0531
  - from: "9.2"
    axis: "x"
    to: "5.4"
    direction: [-0.1322, -0.5289, 0.8383]
    gain: 0.0192
  - from: "2.2"
    axis: "y"
    to: "8.1"
    direction: [0.0018, -0.7195, 0.6945]
    gain: 0.0407
  - from: "2.3"
    axis: "y"
    to: "8.1"
    direction: [-0.1055, 0.9592, 0.2624]
    gain: 0.0163
  - from: "2.3"
    axis: "z"
    to: "8.1"
    direction: [0.0074, -0.9972, -0.0747]
    gain: 0.0205
  - from: "2.2"
    axis: "z"
    to: "8.1"
    direction: [-0.0013, -0.1237, -0.9923]
    gain: 0.15
  - from: "8.1"
    axis: "y"
    to: "8.1"
    direction: [0.0017, -0.4582, -0.8888]
    gain: 0.0629
  - from: "8.5"
    axis: "y"
    to: "8.1"
    direction: [0.4153, -0.5964, -0.6869]
    gain: 0.04
  - from: "8.6"
    axis: "y"
    to: "8.1"
    direction: [-0.3478, -0.5832, -0.7341]
    gain: 0.0457
  - from: "2.4"
    axis: "x"
    to: "8.3"
    direction: [0.1368, 0.1522, -0.9788]
    gain: 0.2454
  - from: "2.6"
    axis: "y"
    to: "8.3"
    direction: [0.0078, 0.1555, 0.9878]
    gain: 0.0105
  - from: "2.8"
    axis: "y"
    to: "8.3"
    direction: [-0.0166, -0.2727, 0.9619]
    gain: 0.0755
  - from: "2.4"
    axis: "y"
    to: "8.3"
    direction: [-0.0549, -0.194, 0.9795]
    gain: 0.1364
  - from: "5.1"
    axis: "x"
    to: "8.3"
    direction: [0.2898, 0.1105, -0.9507]
    gain: 0.0606
  - from: "8.3"
    axis: "x"
    to: "8.3"
    direction: [0.139, 0.1441, -0.9798]
    gain: 0.2311
  - from: "8.3"
    axis: "y"
    to: "8.3"
    direction: [0.0003, -0.1278, 0.9918]
    gain: 0.0893
  - from: "2.5"
    axis: "x"
    to: "8.4"
    direction: [0.137, -0.1527, 0.9787]
    gain: 0.2454
  - from: "2.7"
    axis: "y"
    to: "8.4"
    direction: [0.0028, 0.2034, 0.9791]
    gain: 0.0108
  - from: "2.9"
    axis: "y"
    to: "8.4"
    direction: [0.0168, -0.2748, 0.9614]
    gain: 0.0755
  - from: "2.5"
    axis: "y"
    to: "8.4"
    direction: [0.056, -0.1931, 0.9796]
    gain: 0.1368
  - from: "5.2"
    axis: "x"
    to: "8.4"
    direction: [0.29, -0.1117, 0.9505]
    gain: 0.0606
  - from: "8.4"
    axis: "x"
    to: "8.4"
    direction: [0.1392, -0.1446, 0.9797]
    gain: 0.2311
  - from: "8.4"
    axis: "y"
    to: "8.4"
    direction: [0.0011, -0.1222, 0.9925]
    gain: 0.0896
  - from: "2.2"
    axis: "y"
    to: "8.5"
    direction: [0.2894, -0.5439, 0.7877]
    gain: 0.0268
  - from: "2.6"
    axis: "y"
    to: "8.5"
    direction: [0.7446, -0.213, 0.6326]
    gain: 0.0142
  - from: "2.8"
    axis: "y"
    to: "8.5"
    direction: [-0.2651, -0.5012, -0.8237]
    gain: 0.0339
  - from: "2.2"
    axis: "z"
    to: "8.5"
    direction: [0.2989, -0.8302, -0.4706]
    gain: 0.0231
  - from: "8.1"
    axis: "y"
    to: "8.5"
    direction: [0.6434, -0.7526, 0.1403]
    gain: 0.0204
  - from: "8.5"
    axis: "y"
    to: "8.5"
    direction: [0.8618, -0.0977, -0.4978]
    gain: 0.0262
  - from: "2.2"
    axis: "y"
    to: "8.6"
    direction: [-0.2919, -0.4868, 0.8233]
    gain: 0.0271
  - from: "2.7"
    axis: "y"
    to: "8.6"
    direction: [-0.7896, -0.1897, 0.5835]
    gain: 0.0134
  - from: "2.9"
    axis: "y"
    to: "8.6"
    direction: [0.1965, -0.4922, -0.848]
    gain: 0.0338
  - from: "2.2"
    axis: "z"
    to: "8.6"
    direction: [-0.3327, -0.8468, -0.415]
    gain: 0.0216
  - from: "8.1"
    axis: "y"
    to: "8.6"
    direction: [-0.6812, -0.6865, 0.2544]
    gain: 0.0196
  - from: "8.6"
    axis: "y"
    to: "8.6"
    direction: [-0.8551, -0.0709, -0.5136]
    gain: 0.0267
  - from: "2.3"
    axis: "y"
    to: "8.7"
    direction: [-0.2689, -0.4416, 0.8559]
    gain: 0.0484
  - from: "2.6"
    axis: "y"
    to: "8.7"
    direction: [0.1698, 0.6414, 0.7481]
    gain: 0.0071
  - from: "2.8"
    axis: "y"
    to: "8.7"
    direction: [0.3578, -0.8018, 0.4786]
    gain: 0.0109
  - from: "2.3"
    axis: "z"
    to: "8.7"
    direction: [-0.2306, -0.27, 0.9348]
    gain: 0.0717
  - from: "2.10"
    axis: "y"
    to: "8.7"
    direction: [-0.2511, -0.1486, 0.9565]
    gain: 0.0661
  - from: "8.7"
    axis: "y"
    to: "8.7"
    direction: [0.0935, 0.1445, 0.9851]
    gain: 0.0276
  - from: "2.3"
    axis: "y"
    to: "8.8"
    direction: [0.2658, -0.4406, 0.8574]
    gain: 0.0484
  - from: "2.7"
    axis: "y"
    to: "8.8"
    direction: [-0.1714, 0.6418, 0.7475]
    gain: 0.007
  - from: "2.9"
    axis: "y"
    to: "8.8"
    direction: [-0.3562, -0.7909, 0.4976]
    gain: 0.011
  - from: "2.3"
    axis: "z"
    to: "8.8"
    direction: [0.2271, -0.2716, 0.9352]
    gain: 0.0715
  - from: "2.10"
    axis: "y"
    to: "8.8"
    direction: [0.2488, -0.1485, 0.9571]
    gain: 0.066
  - from: "8.8"
    axis: "y"
    to: "8.8"
    direction: [-0.0953, 0.1438, 0.985]
    gain: 0.0278
  - from: "5.3"
    axis: "y"
    to: "9.1"
    direction: [-0.0856, -0.2191, 0.9719]
    gain: 0.0676
  - from: "8.1"
    axis: "y"
    to: "9.1"
    direction: [-0.0123, -0.6415, -0.767]
    gain: 0.0853
  - from: "8.5"
    axis: "y"
    to: "9.1"
    direction: [-0.1653, -0.6561, -0.7364]
    gain: 0.0456
  - from: "9.1"
    axis: "x"
    to: "9.1"
    direction: [0.5637, 0.3456, -0.7502]
    gain: 0.0804
  - from: "9.3"
    axis: "y"
    to: "9.1"
    direction: [-0.0493, 0.1116, 0.9925]
    gain: 0.0653
  - from: "9.3"
    axis: "x"
    to: "9.1"
    direction: [0.6054, 0.3848, -0.6967]
    gain: 0.0959
  - from: "5.4"
    axis: "y"
    to: "9.2"
    direction: [0.08, -0.3147, 0.9458]
    gain: 0.0627
  - from: "8.1"
    axis: "y"
    to: "9.2"
    direction: [0.0193, -0.6288, -0.7773]
    gain: 0.0788
  - from: "8.6"
    axis: "y"
    to: "9.2"
    direction: [0.1519, -0.6302, -0.7615]
    gain: 0.0512
  - from: "9.2"
    axis: "x"
    to: "9.2"
    direction: [0.5566, -0.3177, 0.7677]
    gain: 0.082
  - from: "9.3"
    axis: "y"
    to: "9.2"
    direction: [0.0542, 0.1123, 0.9922]
    gain: 0.066
  - from: "9.3"
    axis: "x"
    to: "9.2"
    direction: [0.604, -0.3744, 0.7036]
    gain: 0.0964
  - from: "8.1"
    axis: "y"
    to: "9.3"
    direction: [0.0104, -0.4005, -0.9162]
    gain: 0.1458
  - from: "8.5"
    axis: "y"
    to: "9.3"
    direction: [-0.1264, -0.7683, -0.6275]
    gain: 0.0605
  - from: "9.1"
    axis: "x"
    to: "9.3"
    direction: [0.6615, -0.1874, 0.7262]
    gain: 0.0282
  - from: "9.2"
    axis: "x"
    to: "9.3"
    direction: [0.7763, 0.3551, -0.5208]
    gain: 0.0236
  - from: "9.3"
    axis: "y"
    to: "9.3"
    direction: [0.0026, 0.0054, 1]
    gain: 0.0808
  - from: "9.3"
    axis: "x"
    to: "9.3"
    direction: [0.9962, -0.0011, 0.0873]
    gain: 0.0258
  - from: "3.3"
    axis: "y"
    to: "10.1"
    direction: [0.748, 0.5622, -0.3528]
    gain: 0.0021
  - from: "4.5"
    axis: "y"
    to: "10.1"
    direction: [0.1923, 0.7332, 0.6523]
    gain: 0.0052
  - from: "10.1"
    axis: "y"
    to: "10.1"
    direction: [0.3377, 0.8827, 0.3268]
    gain: 0.0087
  - from: "10.3"
    axis: "x"
    to: "10.1"
    direction: [0.9161, 0.2896, -0.2774]
    gain: 0.0059
  - from: "3.4"
    axis: "y"
    to: "10.2"
    direction: [-0.7395, 0.6054, -0.2943]
    gain: 0.0021
  - from: "4.6"
    axis: "y"
    to: "10.2"
    direction: [-0.1967, 0.7341, 0.6499]
    gain: 0.0052
  - from: "10.2"
    axis: "y"
    to: "10.2"
    direction: [-0.3402, 0.8822, 0.3255]
    gain: 0.0087
  - from: "10.4"
    axis: "x"
    to: "10.2"
    direction: [0.9161, -0.2893, 0.2776]
    gain: 0.0059
  - from: "3.3"
    axis: "y"
    to: "10.3"
    direction: [0.688, -0.078, -0.7215]
    gain: 0.0028
  - from: "4.5"
    axis: "y"
    to: "10.3"
    direction: [0.221, 0.9508, 0.2173]
    gain: 0.0077
  - from: "10.1"
    axis: "y"
    to: "10.3"
    direction: [0.2956, 0.9172, 0.2671]
    gain: 0.0098
  - from: "10.3"
    axis: "x"
    to: "10.3"
    direction: [0.9164, 0.3005, -0.2645]
    gain: 0.0064
  - from: "3.4"
    axis: "y"
    to: "10.4"
    direction: [-0.6842, -0.0814, -0.7248]
    gain: 0.0028
  - from: "4.6"
    axis: "y"
    to: "10.4"
    direction: [-0.2215, 0.9503, 0.2189]
    gain: 0.0077
  - from: "10.2"
    axis: "y"
    to: "10.4"
    direction: [-0.2963, 0.9168, 0.2678]
    gain: 0.0097
  - from: "10.4"
    axis: "x"
    to: "10.4"
    direction: [0.9167, -0.2993, 0.2647]
    gain: 0.0064
