# `headway grid LOG --config configs/laser-outdoor-loops.yaml` (or the `grid` section of a `run`
# config): laser SLAM for a large outdoor loop driven from wheel odometry, where the robot comes
# back to places after hundreds of metres and the estimate has drifted by more than the default
# loop window (4 m) allows. Not for buildings of repeated corridors: a window this wide finds the
# same corridor a few metres over (docs/maps.md, "What closes freiburg-campus, and why it is not
# the default").
#
# Measured on freiburg-campus from seeded noisy odometry (seeds 1 / 2 / 3; mean / worst relation):
# the defaults 14.7 / 13.5 / 5.7 m, 145 / 144 / 88 m (a gross failure); these settings 0.083 /
# 0.099 / 0.110 m, 1.40 / 1.95 / 1.87 m (no gross failure; over the 0.3 m aim; 2026-12-24
# late evening), 94-100 scans a second. On the simulated branches (two identical corridors 5 m apart) they fold the map (3 m ATE).
grid:
  slam:
    # The loop window grows 0.1 m a metre driven up to 20 m (default 4 m), and submaps within
    # 30 m of the node's estimate are searched (default 15 m).
    loop_linear: 20
    loop_search_radius: 30
    front_end:
      # The matches fused with the odometry by their information, refused where the two
      # disagree beyond what both uncertainties explain (scans that barely overlap).
      fuse: "true"
      # The odometry's heading bias (radians a metre) estimated from the matches and taken out
      # of its steps: the drift then stays within the 20 m window.
      heading_bias: true
