#!/usr/bin/env python3
"""The timing of KITTI's OXTS reference and the slow error of its 10 Hz gyro (docs/kitti.md,
"The reference's timing and the 10 Hz gyro"). Standard library only.

    liotrack run --kitti ../shared/data/kitti-tracking --sequence 0000 --detections none \
        --no-report -q --set input.kitti.timestamps=raw --set odometry.mode=lidar_only --out RUN
    bench/kitti_gyro_timing.py RUN ../shared/data/kitti-tracking/training/oxts/0000.txt

RUN holds trajectory.tum and ground_truth.tum (stamped with the packet stamps). Prints the
RMS yaw difference per step between the gyro (wz, trapezoid) over the packet intervals or over
the least-squares line's intervals and LiDAR-only's or the OXTS attitude's steps; the same
over 10 steps (mean, standard deviation, regression slope); and the x, y axes per step.
"""
import math
import sys


def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def qinv(a):
    return (-a[0], -a[1], -a[2], a[3])


def rotvec(q):
    x, y, z, w = q
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        return (2 * x, 2 * y, 2 * z)
    ang = 2 * math.atan2(s, w)
    return (x / s * ang, y / s * ang, z / s * ang)


def load_tum(path):
    out = []
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        v = [float(x) for x in line.split()]
        out.append((v[0], tuple(v[4:8])))
    return out


def line_fit(ts):
    n = len(ts)
    mi = (n - 1) / 2
    mt = sum(ts) / n
    b = sum((i - mi) * (t - mt) for i, t in enumerate(ts)) / sum((i - mi) ** 2 for i in range(n))
    return [mt + b * (i - mi) for i in range(n)], b


def main():
    run, oxts_file = sys.argv[1], sys.argv[2]
    est = load_tum(run + '/trajectory.tum')
    gt = load_tum(run + '/ground_truth.tum')
    ts = [g[0] for g in gt]
    n = len(ts)
    line, period = line_fit(ts)
    rates = [tuple(float(x) for x in l.split()[17:20]) for l in open(oxts_file)][:n]

    def rate(t, axis):  # linear between packets, held outside
        if t <= ts[0]:
            return rates[0][axis]
        if t >= ts[-1]:
            return rates[-1][axis]
        j = max(k for k in range(n) if ts[k] <= t)
        u = (t - ts[j]) / (ts[j + 1] - ts[j])
        return rates[j][axis] + u * (rates[j + 1][axis] - rates[j][axis])

    def integral(a, b, axis):  # trapezoid over the pieces between packets
        pts = [a] + [t for t in ts if a < t < b] + [b]
        return sum(0.5 * (rate(pts[k], axis) + rate(pts[k + 1], axis)) * (pts[k + 1] - pts[k])
                   for k in range(len(pts) - 1))

    def step(poses, i, d, axis):
        return rotvec(qmul(qinv(poses[i][1]), poses[i + d][1]))[axis]

    def rms(xs):
        return math.degrees(math.sqrt(sum(x * x for x in xs) / len(xs)))

    print('packets %d, line period %.5f s, packets off the line by at most %.1f ms' %
          (n, period, 1e3 * max(abs(t - s) for t, s in zip(ts, line))))
    rng = range(2, n - 2)
    print('yaw per step, RMS deg      gyro over packet intervals   gyro over line intervals')
    for name, poses in (('LiDAR-only', est), ('OXTS attitude', gt)):
        a = rms([step(poses, i, 1, 2) - integral(ts[i], ts[i + 1], 2) for i in rng])
        b = rms([step(poses, i, 1, 2) - integral(line[i], line[i + 1], 2) for i in rng])
        print('  %-24s %10.4f %28.4f' % (name, a, b))
    for axis, label in ((0, 'x'), (1, 'y')):
        a = rms([step(est, i, 1, axis) - integral(line[i], line[i + 1], axis) for i in rng])
        g = rms([step(gt, i, 1, axis) - integral(ts[i], ts[i + 1], axis) for i in rng])
        print('%s per step, RMS deg: LiDAR-only vs gyro (line) %.4f, OXTS vs gyro (packets) %.4f' % (label, a, g))

    def regression(xs, ys):
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        return b, math.degrees(math.sqrt(sum((y - my - b * (x - mx)) ** 2 for x, y in zip(xs, ys)) / len(xs)))

    r10 = range(2, n - 12)
    diff = [step(est, i, 10, 2) - integral(line[i], line[i + 10], 2) for i in r10]
    mean = sum(diff) / len(diff)
    sd = math.sqrt(sum((x - mean) ** 2 for x in diff) / len(diff))
    print('yaw over 10 steps, LiDAR-only - gyro (line): mean %.4f deg, sd %.4f deg' % (math.degrees(mean), math.degrees(sd)))
    slope, resid = regression([integral(line[i], line[i + 10], 2) for i in r10], [step(est, i, 10, 2) for i in r10])
    print('  regression of LiDAR-only on the gyro: slope %.4f, residual %.4f deg' % (slope, resid))
    slope, resid = regression([integral(ts[i], ts[i + 10], 2) for i in r10], [step(gt, i, 10, 2) for i in r10])
    print('  regression of the OXTS attitude on the gyro (packets): slope %.4f, residual %.4f deg' % (slope, resid))


if __name__ == '__main__':
    main()
