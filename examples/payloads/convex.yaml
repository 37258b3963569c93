# A convex hexagonal tray, 2.6 m across, CoM at its area centroid (the default when com is left out).
name: convex
vertices: [[1.3, 0.0], [0.7, 1.1], [-0.6, 1.15], [-1.3, 0.1], [-0.75, -1.1], [0.65, -1.12]]
