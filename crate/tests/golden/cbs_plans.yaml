cost: 90
schedule:
  agent0:
  - t: 0
    x: 3
    y: 5
  - t: 1
    x: 3
    y: 6
  - t: 2
    x: 4
    y: 6
  - t: 3
    x: 5
    y: 6
  - t: 4
    x: 6
    y: 6
  agent1:
  - t: 0
    x: 2
    y: 6
  - t: 1
    x: 2
    y: 5
  - t: 2
    x: 2
    y: 4
  - t: 3
    x: 2
    y: 3
  - t: 4
    x: 2
    y: 2
  - t: 5
    x: 3
    y: 2
  - t: 6
    x: 4
    y: 2
  - t: 7
    x: 5
    y: 2
  - t: 8
    x: 5
    y: 1
  agent2:
  - t: 0
    x: 3
    y: 6
  - t: 1
    x: 2
    y: 6
  - t: 2
    x: 2
    y: 5
  - t: 3
    x: 2
    y: 4
  - t: 4
    x: 2
    y: 3
  agent3:
  - t: 0
    x: 1
    y: 0
  - t: 1
    x: 0
    y: 0
  - t: 2
    x: 0
    y: 1
  agent4:
  - t: 0
    x: 3
    y: 1
  - t: 1
    x: 3
    y: 2
  - t: 2
    x: 4
    y: 2
  - t: 3
    x: 4
    y: 3
  - t: 4
    x: 5
    y: 3
  - t: 5
    x: 6
    y: 3
  - t: 6
    x: 6
    y: 4
  - t: 7
    x: 6
    y: 4
  - t: 8
    x: 6
    y: 5
  - t: 9
    x: 5
    y: 5
  agent5:
  - t: 0
    x: 6
    y: 5
  - t: 1
    x: 6
    y: 4
  - t: 2
    x: 6
    y: 3
  - t: 3
    x: 5
    y: 3
  - t: 4
    x: 5
    y: 2
  - t: 5
    x: 5
    y: 1
  - t: 6
    x: 4
    y: 1
  agent6:
  - t: 0
    x: 1
    y: 5
  - t: 1
    x: 1
    y: 5
  - t: 2
    x: 0
    y: 5
  - t: 3
    x: 0
    y: 4
  - t: 4
    x: 0
    y: 3
  - t: 5
    x: 0
    y: 2
  agent7:
  - t: 0
    x: 0
    y: 6
  - t: 1
    x: 0
    y: 5
  - t: 2
    x: 0
    y: 4
  - t: 3
    x: 0
    y: 3
  - t: 4
    x: 0
    y: 2
  - t: 5
    x: 1
    y: 2
  - t: 6
    x: 2
    y: 2
  - t: 7
    x: 3
    y: 2
  agent8:
  - t: 0
    x: 2
    y: 5
  - t: 1
    x: 2
    y: 4
  - t: 2
    x: 2
    y: 3
  - t: 3
    x: 2
    y: 2
  - t: 4
    x: 2
    y: 1
  - t: 5
    x: 3
    y: 1
  - t: 6
    x: 3
    y: 0
  - t: 7
    x: 4
    y: 0
  - t: 8
    x: 5
    y: 0
  agent9:
  - t: 0
    x: 2
    y: 4
  - t: 1
    x: 2
    y: 3
  - t: 2
    x: 2
    y: 2
  - t: 3
    x: 3
    y: 2
  - t: 4
    x: 4
    y: 2
  - t: 5
    x: 4
    y: 3
  - t: 6
    x: 5
    y: 3
  - t: 7
    x: 6
    y: 3
  - t: 8
    x: 6
    y: 4
  - t: 9
    x: 6
    y: 5
  - t: 10
    x: 7
    y: 5
  agent10:
  - t: 0
    x: 5
    y: 1
  - t: 1
    x: 6
    y: 1
  - t: 2
    x: 7
    y: 1
  - t: 3
    x: 7
    y: 2
  - t: 4
    x: 7
    y: 3
  - t: 5
    x: 7
    y: 4
  - t: 6
    x: 7
    y: 5
  - t: 7
    x: 6
    y: 5
  - t: 8
    x: 5
    y: 5
  - t: 9
    x: 4
    y: 5
  - t: 10
    x: 3
    y: 5
  - t: 11
    x: 2
    y: 5
  - t: 12
    x: 2
    y: 6
  agent11:
  - t: 0
    x: 5
    y: 2
  - t: 1
    x: 5
    y: 1
  - t: 2
    x: 5
    y: 0
  - t: 3
    x: 6
    y: 0
---
cost: 52
schedule:
  1:
  - t: 0
    x: 9
    y: 9
  - t: 1
    x: 8
    y: 9
  - t: 2
    x: 7
    y: 9
  - t: 3
    x: 6
    y: 9
  - t: 4
    x: 5
    y: 9
  - t: 5
    x: 4
    y: 9
  - t: 6
    x: 4
    y: 8
  - t: 7
    x: 4
    y: 7
  - t: 8
    x: 5
    y: 7
  - t: 9
    x: 6
    y: 7
  - t: 10
    x: 7
    y: 7
  - t: 11
    x: 8
    y: 7
  - t: 12
    x: 8
    y: 6
  - t: 13
    x: 9
    y: 6
  - t: 14
    x: 9
    y: 5
  - t: 15
    x: 8
    y: 5
  - t: 16
    x: 7
    y: 5
  - t: 17
    x: 6
    y: 5
  - t: 18
    x: 6
    y: 4
  - t: 19
    x: 6
    y: 3
  - t: 20
    x: 7
    y: 3
  - t: 21
    x: 7
    y: 2
  - t: 22
    x: 7
    y: 1
  - t: 23
    x: 6
    y: 1
  - t: 24
    x: 5
    y: 1
  - t: 25
    x: 5
    y: 0
  - t: 26
    x: 4
    y: 0
  - t: 27
    x: 3
    y: 0
  2:
  - t: 0
    x: 0
    y: 9
  - t: 1
    x: 1
    y: 9
  - t: 2
    x: 2
    y: 9
  - t: 3
    x: 3
    y: 9
  - t: 4
    x: 3
    y: 8
  - t: 5
    x: 3
    y: 7
  - t: 6
    x: 2
    y: 7
  - t: 7
    x: 2
    y: 6
  - t: 8
    x: 1
    y: 6
  - t: 9
    x: 0
    y: 6
  - t: 10
    x: 0
    y: 5
  - t: 11
    x: 1
    y: 5
  - t: 12
    x: 2
    y: 5
  - t: 13
    x: 3
    y: 5
  - t: 14
    x: 4
    y: 5
  - t: 15
    x: 5
    y: 5
  - t: 16
    x: 5
    y: 4
  - t: 17
    x: 5
    y: 3
  - t: 18
    x: 6
    y: 3
  - t: 19
    x: 7
    y: 3
  - t: 20
    x: 7
    y: 2
  - t: 21
    x: 7
    y: 1
  - t: 22
    x: 7
    y: 0
  - t: 23
    x: 6
    y: 0
---
