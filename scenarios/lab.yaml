# The lab's common furniture, shared by both arenas: the cardboard box with its red patches,
# the green goal, the Khepera IV's eye, the Observer's C920 webcam intrinsics and colour
# thresholds, and the simulation rates. An arena file extends this and adds the arena, the
# floor's peculiarities, the camera's pose and default placements.
floor:
  box_mu: 0.45        # cardboard on worn lab floor; calibrated (docs/calibration.md)
  robot_mu: 0.6
  colour: [150, 140, 125]

box:
  length_m: 0.838     # 33 in
  width_m: 0.112      # 4.4 in
  height_m: 0.183     # 7.2 in
  mass_kg: 0.6        # light cardboard; calibrated: one robot alone barely moves it
  robot_contact_mu: 0.5
  colour: [176, 140, 96]
  markers:
    kind: patch
    size_m: 0.114     # 4.5 in
    inset_m: 0.07
    on_top: true
    on_sides: true
    colour: [200, 20, 25]

goal:
  size_x_m: 0.180     # 7.1 in
  size_y_m: 0.173     # 6.8 in
  height_m: 0.15
  colour: [40, 220, 60]
  solid: true

overhead:
  intrinsics:
    width_px: 1920
    height_px: 1080
    hfov_deg: 70      # Logitech C920 (about 78° diagonal)
    distortion: {k1: 0.05, k2: -0.02, p1: 0.0, p2: 0.0, k3: 0.0}
  noise_sd: 2.0
  blur_sigma_px: 0.0
  rate_hz: 10

eye:
  width_px: 192
  height_px: 144
  lens: equisolid     # the Khepera IV's wide-angle lens: K-Team quotes 131° across
  hfov_deg: 131
  height_m: 0.025
  near_m: 0.012
  rate_hz: 5.333      # libkhepera's kb_frameRead takes three frames at 16 fps (docs/calibration.md)

observer:
  red: {h_min: 170, h_max: 10, s_min: 120, s_max: 255, v_min: 70, v_max: 255}
  green: {h_min: 45, h_max: 85, s_min: 120, s_max: 255, v_min: 70, v_max: 255}
  # The robots' top LEDs (robot 0 blue, robot 1 magenta): SEARCH and the wrong-side test
  # need the robots' own positions in the image.
  robot_colours:
    0: {h_min: 105, h_max: 135, s_min: 120, s_max: 255, v_min: 70, v_max: 255}
    1: {h_min: 145, h_max: 165, s_min: 120, s_max: 255, v_min: 70, v_max: 255}
  min_blob_area_px: 30
  rate_hz: 2          # 1920×1080 frames are the loop's main cost (docs/calibration.md)

timing:
  physics_hz: 100
  control_hz: 20

# The robots as they behaved in the thesis's runs (calibrated with Experiments A and B).
robot_model:
  wheel_speed_noise_frac: 0.10  # real robots drift apart when pushing
  wheel_speed_noise_tau_s: 3.0  # over seconds, not within one: the trials' spread (docs/calibration.md)

behavior:
  push_speed_mps: 0.05
  creep_speed_mps: 0.04         # REPOSITION's last centimetres (docs/calibration.md, 11)
  backoff_after_push: 1         # re-dock after every push (docs/behaviors.md, "After a push")
  backoff_distance_m: 0.10      # back out of I_min's range, so APPROACH re-aims at the marker (docs/calibration.md)
  backoff_look_m: 0.15          # no red there: reverse on until the box's end is in the lens (docs/behaviors.md)
  narrow_end_go_around: 1       # at the box's narrow end, go round to a long face (docs/behaviors.md)
  align_yield_docked: 1         # an ALIGN yield leaves the peer its turn once re-docked (docs/behaviors.md)
  unseen_box_trial_push: 1      # a marker hidden on dockings in a row: one ALIGN push by trial (docs/behaviors.md)
  peer_ahead_backoff: 1         # docked with the peer between us and the box: back off (docs/behaviors.md)
