# `headway simulate --preset small --config configs/sim-handheld.yaml --seed S --out SEQ`: a
# stand-in, with exact truth, for a hand-held RGB-D sequence such as TUM's fr1 ones (which the
# shared data hold only nine frames of): the `small` roadway's path (5 m in and back, 34 s) with
# the camera swept the way a hand holds it, at 30 frames a second (1 032 frames).
#
# Yaw +-25 degrees over 3 s periods (52 degrees/s at the peak, 1.7 degrees a frame), pitch +-10
# degrees over 2.2 s (29 degrees/s), roll +-6 degrees over 3.7 s: TUM fr1/desk and fr1/room turn
# at 20-50 degrees/s. What it shows (docs/odometry.md, "A hand-held sweep, simulated"): every
# frame past a 0.6-degree turn is a keyframe, as on the real hand-held sequence of issue 20.
motion:
  yaw_amplitude: 25
  pitch_amplitude: 10
  roll_amplitude: 6
  oscillation_speedup: 3
camera:
  rate: 30
