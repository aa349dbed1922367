#!/usr/bin/env python3
"""Checks a run with lio.loop_closure: every accepted loop in loops.json within 0.3 m / 2 deg
of the ground truth's relative pose (groundtruth.tum, nearest stamp), trajectory_optimized.tum
as long as trajectory.tum, evaluation_optimized.json written, pose_graph.g2o holding one
vertex per keyframe and one edge per odometry step and loop, map_optimized.pcd non-empty.
End errors are with the estimate aligned at its first pose (evo's --align_origin).
  loop_closure_check.py RUN [--max-ate-ratio R] [--max-end-error M]
With the options (issue #17's must-show on campus_loop): optimized ATE <= R x the LIO's, and
the optimized trajectory's last position within M of the ground truth. Pure Python."""
import argparse, bisect, json, math, sys

def quat_to_R(qx, qy, qz, qw):
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    qx, qy, qz, qw = qx / n, qy / n, qz / n, qw / n
    return [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
            [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
            [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]

def mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]

def inv(T):
    R = [[T[j][i] for j in range(3)] for i in range(3)]
    t = [-sum(R[i][k] * T[k][3] for k in range(3)) for i in range(3)]
    return [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0, 0, 0, 1]]

def read_tum(path):
    poses = {}
    for line in open(path):
        f = line.split()
        if not f or f[0].startswith('#'):
            continue
        x, y, z, qx, qy, qz, qw = map(float, f[1:8])
        R = quat_to_R(qx, qy, qz, qw)
        poses[round(float(f[0]) * 1e9)] = [R[0] + [x], R[1] + [y], R[2] + [z], [0, 0, 0, 1]]
    return poses

def check_pose_graph(run, loops):
    vertices = edges = 0
    for line in open(run + '/pose_graph.g2o'):
        tag = line.split()[0] if line.strip() else ''
        vertices += tag == 'VERTEX_SE3:QUAT'
        edges += tag == 'EDGE_SE3:QUAT'
    assert vertices >= 2 and edges == vertices - 1 + loops, \
        'pose_graph.g2o: %d vertices, %d edges, %d loops' % (vertices, edges, loops)
    with open(run + '/map_optimized.pcd', 'rb') as f:
        header = f.read(4096).decode('ascii', 'replace')
    points = int(header.split('POINTS ')[1].split()[0])
    assert points > 1000, 'map_optimized.pcd holds %d points' % points
    return vertices

def end_error(path, gt, gt_at):
    """The last pose's position error with the estimate aligned at its first pose (evo's
    --align_origin): the drift over the walk, which a loop closure has to take out."""
    poses = read_tum(path)
    first, last = min(poses), max(poses)
    align = mul(gt_at(first), inv(poses[first]))
    p, g = mul(align, poses[last]), gt_at(last)
    return math.sqrt(sum((p[i][3] - g[i][3]) ** 2 for i in range(3)))

def main(run, max_ate_ratio, max_end_error):
    gt = read_tum(run + '/groundtruth.tum')
    stamps = sorted(gt)
    def at(ns):
        i = bisect.bisect_left(stamps, ns)
        j = min((k for k in (i - 1, i) if 0 <= k < len(stamps)), key=lambda k: abs(stamps[k] - ns))
        assert abs(stamps[j] - ns) <= 10_000_000, 'no ground truth within 10 ms of %d' % ns
        return gt[stamps[j]]
    loops = json.load(open(run + '/loops.json'))
    assert loops['format'] == 'emvlio-loops', loops.get('format')
    accepted = worst_t = worst_r = 0.0
    for l in loops['loops']:
        if not l['accepted']:
            continue
        accepted += 1
        truth = mul(inv(at(l['from_stamp_ns'])), at(l['to_stamp_ns']))
        M = [l['T_from_to'][4 * i:4 * i + 4] for i in range(4)]
        E = mul(inv(truth), M)
        t = math.sqrt(sum(E[i][3] ** 2 for i in range(3)))
        r = math.degrees(math.acos(max(-1.0, min(1.0, (E[0][0] + E[1][1] + E[2][2] - 1) / 2))))
        worst_t, worst_r = max(worst_t, t), max(worst_r, r)
        assert t <= 0.3 and r <= 2.0, 'loop %d -> %d is %.3f m / %.2f deg off the truth' % (l['from_keyframe'], l['to_keyframe'], t, r)
    n = sum(1 for _ in open(run + '/trajectory.tum'))
    m = sum(1 for _ in open(run + '/trajectory_optimized.tum'))
    assert n == m, 'trajectory_optimized.tum has %d lines, trajectory.tum %d' % (m, n)
    ev = json.load(open(run + '/evaluation.json'))['ape']['stats']['rmse']
    evo = json.load(open(run + '/evaluation_optimized.json'))['ape']['stats']['rmse']
    both = json.load(open(run + '/evaluation.json'))
    assert both['optimized']['ape']['stats']['rmse'] == evo, 'evaluation.json must report the optimized ATE too'
    stats = json.load(open(run + '/stats.json'))['loop_closure']
    assert stats['loops'] == len(loops['loops']) and stats['accepted'] == accepted, stats
    assert 1 <= stats['solves'] <= len(loops['loops']) and stats['solve_ms_max'] >= stats['solve_ms_median'] > 0, stats
    keyframes = check_pose_graph(run, len(loops['loops']))
    end_lio = end_error(run + '/trajectory.tum', gt, at)
    end = end_error(run + '/trajectory_optimized.tum', gt, at)
    print('loops %d (%d accepted) over %d keyframes, worst accepted %.3f m / %.2f deg; ATE %.5f m, '
          'optimized %.5f m (%.0f %%); end error %.3f m, optimized %.3f m; %d solves, median %.1f ms, max %.1f ms'
          % (len(loops['loops']), accepted, keyframes, worst_t, worst_r, ev, evo, 100 * evo / ev, end_lio, end,
             stats['solves'], stats['solve_ms_median'], stats['solve_ms_max']))
    assert accepted >= 1, 'no loop accepted on a walk that revisits its start'
    if max_ate_ratio is not None:
        assert evo <= max_ate_ratio * ev, 'optimized ATE %.4f m is above %.2f x %.4f m' % (evo, max_ate_ratio, ev)
    if max_end_error is not None:
        assert end <= max_end_error, 'optimized end error %.3f m is above %.3f m' % (end, max_end_error)

if __name__ == '__main__':
    a = argparse.ArgumentParser()
    a.add_argument('run')
    a.add_argument('--max-ate-ratio', type=float)
    a.add_argument('--max-end-error', type=float)
    o = a.parse_args()
    main(o.run, o.max_ate_ratio, o.max_end_error)
