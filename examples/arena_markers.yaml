# The real arena's four corner markers in the camera frame (metres), as the lab's ArUco
# poses give them: id500 top left, id501 top right, id502 bottom right, id503 bottom left.
# Read by `planlab export-real --markers` and `planlab simulate --markers`; the format is
# described in docs/rollouts.md.
id500: [-0.52, 0.41]
id501: [0.55, 0.43]
id502: [0.57, -0.38]
id503: [-0.50, -0.40]
