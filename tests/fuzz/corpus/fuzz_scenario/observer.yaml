observer:
  red: {h_min: 170, h_max: 10, s_min: 120, s_max: 255, v_min: 70, v_max: 255}
  green: {h_min: 45, h_max: 85}
  robot_colours:
    0: {h_min: 105, h_max: 135}
    1: {h_min: 140, h_max: 160}
  use_network: true
behavior: {d1d2_threshold_px: 30, jerk_pulses: 3, push_min_s: 4, push_max_s: 6}
