# Room with four robots: four quarters joined by doorways and a centre gap.
# Each robot fetches a parcel in the next quarter and delivers it to the opposite corner.
agents:
- name: 1
  start: [0, 0]
  fetch: [[7, 2]]
  goal: [9, 9]
- name: 2
  start: [9, 0]
  fetch: [[7, 8]]
  goal: [0, 9]
- name: 3
  start: [9, 9]
  fetch: [[1, 8]]
  goal: [0, 0]
- name: 4
  start: [0, 9]
  fetch: [[2, 2]]
  goal: [9, 0]
map:
  dimensions: [10, 10]
  obstacles:
  - [4, 0]
  - [4, 1]
  - [4, 3]
  - [4, 4]
  - [0, 5]
  - [2, 5]
  - [3, 5]
  - [5, 5]
  - [6, 5]
  - [8, 5]
  - [9, 5]
  - [4, 6]
  - [4, 7]
  - [4, 9]
