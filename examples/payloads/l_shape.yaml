# An L-shaped crate, 2.4 x 2.0 m, its frame at the corner's inside; the CoM measured off the area centroid
# (heavier in the long arm). Fits 47 foot-bots.
name: l_shape
vertices: [[-1.2, -1.0], [1.2, -1.0], [1.2, -0.2], [-0.3, -0.2], [-0.3, 1.0], [-1.2, 1.0]]
com: [-0.45, -0.35]
