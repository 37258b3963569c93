# An example experiment variant: noisy, lossy sensors. swarm-launch --params noisy
swarm_sim:
  ros__parameters:
    proximity_noise: 0.02
    rab_range_noise: 0.01
    rab_bearing_noise: 0.02
    rab_drop: 0.05
