# One robot's range-and-bearing sensor reading for one simulation tick.
std_msgs/Header header   # stamp: sim time of the tick [s]; frame_id: "<robot>/base_link"
RabReading[] readings    # one entry per emitter heard this tick (robots within range, plus the payload beacon)
