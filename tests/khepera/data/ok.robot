# valid
robot_id: 1
key_file: lab.key
peers: 127.0.0.1:5601
behavior:
  push_min_s: 4
