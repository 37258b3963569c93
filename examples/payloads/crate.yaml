# A tool crate, 1.05 x 0.7 m, a little out of square, its frame's origin at one corner and its CoM 0.15 m off the
# area centroid towards the motor end: a user's payload that ten foot-bots can slide (25 kg at 40 kg/m^2; on the
# transport's ground, 0.3 x m x g = 75 N against their 150 N). Used by the transport study (issue #28).
name: crate
vertices: [[0.0, 0.0], [1.05, 0.05], [0.95, 0.7], [0.05, 0.65]]
com: [0.65, 0.40]
