# a robot file with a typo
robot_id: 1
key_file: lab.key
behaviour:
  push_min_s: 4
