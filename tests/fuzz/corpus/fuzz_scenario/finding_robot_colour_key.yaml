observer:
  red: {h_min: 170, h_max: 10, s_min: 12}
  green: {h_min: 45, h_max: 85}
  robot_colours:
    0: {h_min: 105, h_max: 135}
    1:á{h140, h._max: 160}
  uss: 6}
