overhead:
  position: {x_m: -0.8, y_m: -1.8, z_m: 2.9}
  look_at: {x_m: 1.1, y_m: 1.17, z_m: 0}
  intrinsics:
    width_px: 1280
    height_px: 720
    fx_px: 900
    fy_px: 900
    cx_px: 640
    cy_px: 360
    distortion: {k1: -0.2, k2: 0.05, p1: 0.001, p2: -0.001, k3: 0.0}
eye: {width_px: 192, height_px: 144, hfov_deg: 131}
