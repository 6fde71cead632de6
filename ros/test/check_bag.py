#!/usr/bin/python3
"""The replay check of a recorded closed-loop run (ctest ros_bag_replay).

check_bag.py BAG TRACE_JSON

The bag of `ros/run-simulation --bag` holds what went over the wire. Replayed against the
trace that the simulator wrote:
- every /odom message is the trace's estimated pose at its stamp, one per simulation step;
- the /cmd_vel commands, one per step in the order they were sent, integrated through the
  unicycle's kinematics (RK4 over simulation.dt, as the simulator integrates them), give the
  trace's true trajectory: the bag alone reproduces the run;
- the scans come at the laser's rate, and the last status says goal_reached.
Unicycle runs only (the oracle below is the unicycle's x' = v cos th, y' = v sin th, th' = w).
Exit 0 when all hold, 1 with the first difference otherwise.
"""
import json
import math
import sys

import rosbag


def fail(why):
    print("check_bag: " + why, file=sys.stderr)
    sys.exit(1)


def yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def rk4(x, v, w, dt):
    def f(s):
        return (v * math.cos(s[2]), v * math.sin(s[2]), w)
    k1 = f(x)
    k2 = f([x[i] + 0.5 * dt * k1[i] for i in range(3)])
    k3 = f([x[i] + 0.5 * dt * k2[i] for i in range(3)])
    k4 = f([x[i] + dt * k3[i] for i in range(3)])
    return [x[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(3)]


def main():
    if len(sys.argv) != 3:
        fail("usage: check_bag.py BAG TRACE_JSON")
    trace = json.load(open(sys.argv[2]))
    if trace["model"] != "unicycle":
        fail("the replay oracle is the unicycle's; this run is a " + trace["model"])
    t = trace["trajectory"]["t"]
    q = trace["trajectory"]["q"]
    q_est = trace["estimated_trajectory"]["q"]
    dt = t[1] - t[0]
    odom, cmds, scans, status = [], [], [], []
    with rosbag.Bag(sys.argv[1]) as bag:
        for topic, msg, _ in bag.read_messages(topics=["/odom", "/cmd_vel", "/scan", "/pathdeform/status"]):
            if topic == "/odom":
                odom.append(msg)
            elif topic == "/cmd_vel":
                cmds.append(msg)
            elif topic == "/scan":
                scans.append(msg)
            else:
                status.append(msg)
    steps = len(t) - 1
    print("check_bag: %d steps in the trace; bag: %d odom, %d cmd_vel, %d scans, %d status"
          % (steps, len(odom), len(cmds), len(scans), len(status)))
    if len(odom) < steps:
        fail("%d odometry messages for %d steps" % (len(odom), steps))
    # Odometry: exactly one per step, in order, each the estimate at the step's time.
    worst = 0.0
    for j, msg in enumerate(odom[:steps]):
        k = int(round(msg.header.stamp.to_sec() / dt))
        if k != j:
            fail("odometry message %d is stamped for step %d: a gap or a duplicate" % (j, k))
        if abs(msg.header.stamp.to_sec() - t[k]) > 1e-6:
            fail("odometry stamped %.6f s, no step there" % msg.header.stamp.to_sec())
        p = msg.pose.pose
        e = max(abs(p.position.x - q_est[k][0]), abs(p.position.y - q_est[k][1]),
                abs(math.remainder(yaw(p.orientation) - q_est[k][2], 2 * math.pi)))
        worst = max(worst, e)
    # trace.json keeps 6 decimals.
    if worst > 1e-6:
        fail("odometry differs from the trace's estimate by %.3g" % worst)
    # Replay: the commands through the kinematics give the true trajectory.
    # One command per odometry message; the last may answer the step at which the run ended.
    if len(cmds) not in (steps, steps + 1):
        fail("%d commands for %d steps (rosbag missed or added some)" % (len(cmds), steps))
    # Step by step (each step from the trace's configuration, kept to 6 decimals) and over the
    # whole run (from the start alone, the rounding of q[0] carried along).
    x = list(q[0])
    step_error, drift = 0.0, 0.0
    for k in range(steps):
        v, w = cmds[k].linear.x, cmds[k].angular.z
        y = rk4(q[k], v, w, dt)
        step_error = max(step_error, max(abs(y[i] - q[k + 1][i]) for i in range(3)))
        x = rk4(x, v, w, dt)
        drift = max(drift, max(abs(x[i] - q[k + 1][i]) for i in range(3)))
    if step_error > 2e-6:
        fail("a recorded command, replayed, leaves the trace's next configuration by %.3g" % step_error)
    # The negative control: the commands paired one step off do not replay the run.
    shifted = 0.0
    for k in range(1, steps):
        y = rk4(q[k], cmds[k - 1].linear.x, cmds[k - 1].angular.z, dt)
        shifted = max(shifted, max(abs(y[i] - q[k + 1][i]) for i in range(3)))
    if shifted <= 10 * 2e-6:
        fail("commands shifted by one step replay the run as well (%.3g): the check proves nothing" % shifted)
    if drift > 1e-4:
        fail("the recorded commands, replayed from the start, leave the trajectory by %.3g" % drift)
    moved = math.hypot(q[-1][0] - q[0][0], q[-1][1] - q[0][1])
    if moved < 1.0:
        fail("the run hardly moved (%.2f m): nothing was checked" % moved)
    # Scans at the laser's rate (5 Hz in the shipped examples: within one of T * rate + 1).
    if not scans:
        fail("no scans")
    period = scans[1].header.stamp.to_sec() - scans[0].header.stamp.to_sec() if len(scans) > 1 else 0
    if period <= 0:
        fail("scans not at a steady rate")
    expected = t[-1] / period + 1
    if abs(len(scans) - expected) > 2:
        fail("%d scans over %.2f s at %.3f s apart" % (len(scans), t[-1], period))
    last = dict((kv.key, kv.value) for kv in status[-1].values)
    if last.get("status") != "goal_reached":
        fail("the last status is %s" % last.get("status"))
    print("check_bag: odometry = trace estimate (max error %.2g); commands replayed = trajectory "
          "(max error %.2g per step, %.2g from the start over %.1f m; one step off: %.2g); "
          "%d scans every %.2f s; last status goal_reached"
          % (worst, step_error, drift, moved, shifted, len(scans), period))


if __name__ == "__main__":
    main()
