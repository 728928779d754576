# CI check of the robot program in the loop (issue 19, tools/robot-in-sim-test.sh): Experiment A
# with the goal 0.95 m ahead instead of 3 m, a push of about half a minute that two coop-robot
# processes (armhf, under qemu-arm) drive in real time. Fixed seed, no floor randomisation
# beyond exp_a's.
extends: exp_a.yaml

goal:
  pose: {x_m: 1.829, y_m: 1.2, theta_deg: 0}

experiment:
  name: ci_robot_in_loop
  trials: 1
  seed: 1901
  time_limit_s: 90
