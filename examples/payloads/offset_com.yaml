# A rectangular machine base, 2.8 x 1.6 m, in a frame rotated 30 degrees and offset (2.3, 1.1) m from its centre,
# its CoM 0.5 m off the area centroid towards the motor end (and 0.1 m sideways).
name: offset_com
vertices: [[1.4876, -0.2928], [3.9124, 1.1072], [3.1124, 2.4928], [0.6876, 1.0928]]
com: [2.683, 1.4366]
