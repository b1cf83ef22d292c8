#!/usr/bin/python3
"""How consistent a laser trajectory is with its own scans, beside a log's reference poses: the
checks behind docs/maps.md's account of the relations error. Measures only.

  /usr/bin/python3 scripts/laser_reference_check.py LOG.gz REFERENCE.txt ESTIMATE.txt

LOG is a CARMEN log (FLASER lines, 180° scans); REFERENCE and ESTIMATE are TUM trajectories of
its scans in the same order (`headway grid --noisy-odometry` writes log_poses.txt and
laser_trajectory.txt). For each trajectory it prints:
- consecutive fit: the mean distance from each point of scan i+1, placed by the trajectory's
  relative pose, to the nearest point of scan i (best 80 % of points; lower is better);
- sharpness: the median distance from each point to the nearest point of a scan more than GAP
  scans away, for GAP 3 and 50 (revisits), below 0.2 m.
Then, over every other consecutive pair, a plain point-to-line ICP (normals from 5 neighbours,
correspondences within 0.3 m, Huber at 3 cm) started at the reference's relative pose: how far it
moves from the reference's relation, and how far the estimate's relation lies from ICP's.
Needs Debian's python3-numpy and python3-scipy.
"""
import gzip
import sys

import numpy as np
from scipy.spatial import cKDTree


def read_scans(path):
    scans = []
    with gzip.open(path, "rt") if path.endswith(".gz") else open(path) as f:
        for line in f:
            if line.startswith("FLASER"):
                v = line.split()
                n = int(v[1])
                scans.append(np.array(v[2:2 + n], float))
    return scans


def points(ranges):
    # Beam angles as Headway reads a FLASER line (lib/io/src/laser_io.cpp): from -90 deg in steps
    # of 180/(n-1) deg for an odd count (both ends), 180/n for an even one. At the logs' reference
    # poses this gives sharper maps than spreading the beams over [-90, 90] deg.
    n = len(ranges)
    a = -np.pi / 2 + np.arange(n) * (np.pi / (n - 1) if n % 2 == 1 else np.pi / n)
    m = (ranges > 0.05) & (ranges < 20.0)
    return np.stack([ranges[m] * np.cos(a[m]), ranges[m] * np.sin(a[m])], 1)


def read_poses(path):
    e = np.loadtxt(path)
    return np.stack([e[:, 1], e[:, 2], 2.0 * np.arctan2(e[:, 6], e[:, 7])], 1)


def relative(a, b):
    c, s = np.cos(a[2]), np.sin(a[2])
    d = b[:2] - a[:2]
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], b[2] - a[2]])


def place(p, x):
    c, s = np.cos(x[2]), np.sin(x[2])
    return p @ np.array([[c, s], [-s, c]]) + x[:2]


def consecutive_fit(scans, trees, P):
    out = []
    for i in range(len(scans) - 1):
        d, _ = trees[i].query(place(scans[i + 1], relative(P[i], P[i + 1])), distance_upper_bound=0.5)
        d = np.sort(np.minimum(d, 0.5))[: int(0.8 * len(d))]
        out.append(d.mean())
    return np.array(out)


def sharpness(scans, P, gap, cap=0.2, k=64):
    W = np.vstack([place(p, P[i]) for i, p in enumerate(scans)])
    S = np.concatenate([np.full(len(p), i) for i, p in enumerate(scans)])
    d, j = cKDTree(W).query(W, k=k, distance_upper_bound=cap)
    best = np.full(len(W), cap)
    for c in range(k):
        jj = np.minimum(j[:, c], len(W) - 1)
        take = (d[:, c] < cap) & (np.abs(S[jj] - S) > gap) & (best == cap)
        best[take] = d[take, c]
    return np.median(best[best < cap])


def icp_from(a, tree, normals, b, x):
    """Point-to-line ICP of points b onto a from relative pose x; None when it loses overlap."""
    x = x.copy()
    for _ in range(30):
        p = place(b, x)
        d, j = tree.query(p)
        m = d < 0.3
        if m.sum() < 10:
            return None
        n = normals[j[m]]
        r = ((p[m] - a[j[m]]) * n).sum(1)
        c, s = np.cos(x[2]), np.sin(x[2])
        dp = np.stack([-s * b[m, 0] - c * b[m, 1], c * b[m, 0] - s * b[m, 1]], 1)
        jac = np.stack([n[:, 0], n[:, 1], (dp * n).sum(1)], 1)
        w = np.minimum(1.0, 0.03 / np.maximum(np.abs(r), 1e-9))
        x = x - np.linalg.solve((jac * w[:, None]).T @ jac + 1e-9 * np.eye(3), (jac * w[:, None]).T @ r)
    return x


def icp_check(scans, trees, ref, est):
    moved, apart = [], []
    for i in range(0, len(scans) - 1, 2):
        a, b = scans[i], scans[i + 1]
        if len(a) < 20 or len(b) < 20:
            continue
        _, nn = trees[i].query(a, k=5)
        normals = np.array([np.linalg.eigh((q - q.mean(0)).T @ (q - q.mean(0)))[1][:, 0]
                            for q in (a[k] for k in nn)])
        x0 = relative(ref[i], ref[i + 1])
        x = icp_from(a, trees[i], normals, b, x0)
        if x is None:
            continue
        moved.append(np.linalg.norm(x[:2] - x0[:2]))
        apart.append(np.linalg.norm(relative(est[i], est[i + 1])[:2] - x[:2]))
    return np.array(moved), np.array(apart)


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    scans = [points(r) for r in read_scans(sys.argv[1])]
    trees = [cKDTree(p) for p in scans]
    trajectories = {"reference": read_poses(sys.argv[2]), "estimate": read_poses(sys.argv[3])}
    for name, P in trajectories.items():
        if len(P) != len(scans):
            sys.exit(f"{name}: {len(P)} poses for {len(scans)} scans")
    fits = {name: consecutive_fit(scans, trees, P) for name, P in trajectories.items()}
    for name, P in trajectories.items():
        print(f"{name:10s} consecutive fit {100 * fits[name].mean():.2f} cm   "
              f"sharpness gap>3 {1000 * sharpness(scans, P, 3):.1f} mm   "
              f"gap>50 {1000 * sharpness(scans, P, 50):.1f} mm")
    better = (fits["estimate"] < fits["reference"]).mean()
    print(f"the estimate fits consecutive scans better on {100 * better:.0f} % of the pairs")
    moved, apart = icp_check(scans, trees, trajectories["reference"], trajectories["estimate"])
    print(f"ICP from the reference's relation ({len(moved)} pairs) moves {100 * moved.mean():.2f} cm "
          f"(median {100 * np.median(moved):.2f}); the estimate lies {100 * apart.mean():.2f} cm "
          f"(median {100 * np.median(apart):.2f}) from ICP's relation")


if __name__ == "__main__":
    main()
