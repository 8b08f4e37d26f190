agents:
- name: 1
  start: [1, 0]
  goal: [7, 4]
- name: 2
  start: [1, 4]
  goal: [7, 0]
- name: 3
  start: [7, 1]
  goal: [1, 3]
- name: 4
  start: [7, 3]
  goal: [1, 1]
map:
  dimensions: [9, 5]
  obstacles:
  - [4, 0]
  - [4, 1]
  - [4, 3]
  - [4, 4]
