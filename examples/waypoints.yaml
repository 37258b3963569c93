# Waypoints for swarm-launch --goal-file (issue #28): the payload's CoM goes to each in turn, world frame [m]; the
# goal beacon shows the next one once the CoM is within 0.1 m of the one it shows.
waypoints: [[1.5, 0.0], [2.5, 1.5]]
