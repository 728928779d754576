box: {pose: &p {x_m: 1, y_m: 1, theta_deg: 10}}
goal: {pose: *p}
