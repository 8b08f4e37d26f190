"""Measures how PyBullet moves the course's kobuki, for planlab's pybullet-* presets.

Not part of the build or the tests (it needs PyBullet): run it to re-derive the figures in
crate/src/robot/preset.rs after a PyBullet or URDF change.

    python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install pybullet numpy
    /tmp/pyb/bin/python tools/pybullet/step_response.py

The robot is kobuki_collision.urdf: the collision shapes, masses and inertias of the
"turtlebot.urdf" the course's scripts load (its visual meshes left out), driven as the
scripts drive it: setJointMotorControl2(…, VELOCITY_CONTROL, targetVelocity, force=1) on
both wheels, stepped at PyBullet's default 240 Hz.
"""
import math
import os

import pybullet as p
import pybullet_data

HERE = os.path.dirname(os.path.abspath(__file__))


def body_twist(robot):
    linear, angular = p.getBaseVelocity(robot)
    heading = p.getEulerFromQuaternion(p.getBasePositionAndOrientation(robot)[1])[2]
    return linear[0] * math.cos(heading) + linear[1] * math.sin(heading), angular[2]


def drive(robot, left, right):
    for joint, speed in ((0, left), (1, right)):
        p.setJointMotorControl2(robot, joint, p.VELOCITY_CONTROL, targetVelocity=speed, force=1)


def settle(robot, left, right, seconds=2.0):
    drive(robot, left, right)
    for _ in range(int(seconds * 240)):
        p.stepSimulation()
    return body_twist(robot)


def main():
    p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath())
    p.loadURDF("plane.urdf")
    p.setGravity(0, 0, -10)
    robot = p.loadURDF(os.path.join(HERE, "kobuki_collision.urdf"), (0, 0, 0))
    settle(robot, 0, 0)

    # The script's law: wheels 20·cos θ ∓ 5·θ rad/s for a heading error θ.
    straight, _ = settle(robot, 20, 20)
    print(f"straight at 20 rad/s: {straight:.3f} m/s  (k1 = {straight:.2f} m/s)")

    # From rest to full speed: the time to 90 % gives the forward acceleration.
    settle(robot, 0, 0)
    drive(robot, 20, 20)
    t = 0.0
    while body_twist(robot)[0] < 0.9 * straight:
        p.stepSimulation()
        t += 1 / 240
    linear_accel = straight / (t / 0.9)
    print(f"rest to 90 % of full speed in {t:.3f} s: about {linear_accel:.1f} m/s²")

    # Swinging round from full speed: forward speed and turn rate change together, so the
    # turn acceleration is what is left of the ramp once the braking's share is taken.
    estimates, gains = [], []
    for theta in (0.3, 1.0, 1.5, 2.0, 3.0):
        v0, w0 = settle(robot, 20, 20)
        left, right = 20 * math.cos(theta) - 5 * theta, 20 * math.cos(theta) + 5 * theta
        drive(robot, left, right)
        rows = []
        for _ in range(240):
            p.stepSimulation()
            rows.append(body_twist(robot))
        v1, w1 = rows[-1]
        k = next(i for i, (_, w) in enumerate(rows) if abs(w - w0) >= 0.9 * abs(w1 - w0))
        ramp = (k + 1) / 240 / 0.9
        braking = abs(v1 - v0) / linear_accel
        turning = math.sqrt(max(ramp**2 - braking**2, 1e-12))
        estimates.append(abs(w1 - w0) / turning)
        gains.append(w1 / theta)
        print(f"θ = {theta}: v {v0:.2f} → {v1:.2f} m/s, ω {w0:.2f} → {w1:.2f} rad/s, ramp {ramp:.3f} s"
              f" → turn acceleration about {estimates[-1]:.0f} rad/s²")
    median = lambda xs: sorted(xs)[len(xs) // 2]
    print(f"median turn gain ω/θ: {median(gains):.2f} /s (k2)")
    print(f"median turn acceleration: {median(estimates):.0f} rad/s²")


if __name__ == "__main__":
    main()
