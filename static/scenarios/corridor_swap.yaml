# Corridor swap: two robots trade the ends of a one-cell-wide corridor.
# The only place to pass is the pocket at (3, 2), so one robot has to step aside.
agents:
- name: 1
  start: [0, 1]
  goal: [6, 1]
- name: 2
  start: [6, 1]
  goal: [0, 1]
map:
  dimensions: [7, 3]
  obstacles:
  - [0, 0]
  - [1, 0]
  - [2, 0]
  - [3, 0]
  - [4, 0]
  - [5, 0]
  - [6, 0]
  - [0, 2]
  - [1, 2]
  - [2, 2]
  - [4, 2]
  - [5, 2]
  - [6, 2]
