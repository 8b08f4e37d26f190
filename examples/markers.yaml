# The four ArUco corner markers as the arena camera sees them (metres, camera frame), for
# `planlab export-real --markers`. id500 top left, id501 top right, id502 bottom right,
# id503 bottom left; by default they map to the simulation corners (-1, 10), (10, 10),
# (10, -1), (-1, -1). Replace the values with `rostopic echo /id50N/aruco_single/pose`'s
# x and y for your arena (docs/rollouts.md lists every accepted form).
id500: [-0.52, 0.41]
id501: [0.55, 0.43]
id502: [0.57, -0.38]
id503: [-0.50, -0.40]
