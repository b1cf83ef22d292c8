#!/usr/bin/python3
"""Which side the scans take on a laser SLAM's worst relations: the reference's or the estimate's.
Measures only.

  /usr/bin/python3 scripts/laser_worst_relations.py LOG.gz RELATIONS REFERENCE ESTIMATE [THRESHOLD]

LOG is a CARMEN log (FLASER lines); RELATIONS a relations file made from REFERENCE (`headway
evaluate --make-relations`); REFERENCE and ESTIMATE TUM trajectories of the log's scans in the
same order (`headway grid --noisy-odometry` writes log_poses.txt and laser_trajectory.txt).

A corrected log's poses are themselves an estimate. First, every consecutive pair of scans is
registered directly (a point-to-line ICP of the later scan onto the earlier, as
scripts/laser_reference_check.py, started from the reference's relation, from the estimate's and
from a correlative search around both; the start that ends with the most points within 10 cm
wins): a step where the scans' own relation lies more than STEP_XY / STEP_THETA from the
reference's and within them of the estimate's is a *reference break*. Then every relation whose
translational error exceeds THRESHOLD (default 0.3 m, issue 19's bound) is registered the same way
and put down to
- "estimate": only the estimate lies farther than THRESHOLD from the scans' relation (the SLAM's
  error);
- "reference": only the reference does (the scans side with the estimate);
- "both" / "neither": both or neither lie farther than THRESHOLD (often ICP caught on another
  minimum along a corridor);
- "unknown": under 30 % of the points within 10 cm after ICP: the two scans do not see the same
  walls, so they cannot tell. Such a relation "spans a reference break" when the reference's chain
  between the two scans contains one; its reference relation is then suspect, though the estimate
  may be wrong as well.
It prints the breaks, one line per relation over THRESHOLD and a summary: the maximum error over
all relations, and over those not put down to the reference (neither "reference" nor "spans a
reference break").
Needs Debian's python3-numpy and python3-scipy.
"""
import sys

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from laser_reference_check import icp_from, place, points, read_poses, read_scans, relative  # noqa: E402

MIN_OVERLAP = 0.3  # share of points within OVERLAP_DISTANCE after ICP for a verdict
OVERLAP_DISTANCE = 0.1  # m: a point this close to the other scan counts as overlapping
# A reference's consecutive step is a break when the scans' own relation lies farther than this
# from it: five times what consecutive real scans register to (2-4 cm, 0.2-0.5 deg; docs/maps.md).
STEP_XY = 0.15  # m
STEP_THETA = np.radians(2.5)


def stamps(path):
    return [round(float(line.split()[0]), 6) for line in open(path) if not line.startswith("#")]


def relation_error(g, r):
    """Translational (m) and rotational (rad) error of relation r against relation g."""
    c, s = np.cos(g[2]), np.sin(g[2])
    d = r[:2] - g[:2]
    e = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    return np.linalg.norm(e), abs((r[2] - g[2] + np.pi) % (2 * np.pi) - np.pi)


def normals_of(p, tree):
    k = min(5, len(p))  # a scan of fewer returns than that (freiburg-campus has some) fits them all
    if k < 2:
        return np.tile([1.0, 0.0], (len(p), 1))
    _, nn = tree.query(p, k=k)
    return np.array([np.linalg.eigh((q - q.mean(0)).T @ (q - q.mean(0)))[1][:, 0] for q in (p[k] for k in nn)])


def correlative(a, b, x0, x1):
    """The relation on a grid around x0 and x1 (their box, widened by 0.3 m and 3 deg) that puts the
    most points of b within OVERLAP_DISTANCE of a: a start from which ICP converges."""
    from scipy.ndimage import distance_transform_edt
    cell = 0.05
    lo = a.min(0) - 2.0
    shape = np.ceil((a.max(0) + 2.0 - lo) / cell).astype(int) + 1
    occ = np.ones(shape, bool)
    k = np.floor((a - lo) / cell).astype(int)
    occ[k[:, 0], k[:, 1]] = False
    near = distance_transform_edt(occ) * cell < OVERLAP_DISTANCE
    box_lo = np.minimum(x0, x1) - np.array([0.3, 0.3, np.radians(3)])
    box_hi = np.maximum(x0, x1) + np.array([0.3, 0.3, np.radians(3)])
    tx = np.arange(box_lo[0], box_hi[0] + 1e-9, cell)
    ty = np.arange(box_lo[1], box_hi[1] + 1e-9, cell)
    best, arg = -1, x0
    for th in np.arange(box_lo[2], box_hi[2] + 1e-9, np.radians(0.5)):
        c, s = np.cos(th), np.sin(th)
        q = b @ np.array([[c, s], [-s, c]])
        ix = np.floor((q[:, 0][:, None] + tx[None, :] - lo[0]) / cell).astype(int)
        iy = np.floor((q[:, 1][:, None] + ty[None, :] - lo[1]) / cell).astype(int)
        okx = (ix >= 0) & (ix < shape[0])
        oky = (iy >= 0) & (iy < shape[1])
        ixc, iyc = np.clip(ix, 0, shape[0] - 1), np.clip(iy, 0, shape[1] - 1)
        # score[t_x, t_y] = points near a
        hit = near[ixc[:, :, None], iyc[:, None, :]] & okx[:, :, None] & oky[:, None, :]
        score = hit.sum(0)
        m = np.unravel_index(np.argmax(score), score.shape)
        if score[m] > best:
            best, arg = score[m], np.array([tx[m[0]], ty[m[1]], th])
    return arg


def overlap(tree, b, x):
    d, _ = tree.query(place(b, x))
    return (d < OVERLAP_DISTANCE).mean()


class Judge:
    """Registers pairs of scans directly and says whose relation they support."""

    def __init__(self, scans, ref, est):
        self.scans, self.ref, self.est = scans, ref, est
        self.trees, self.normals = {}, {}

    def scans_relation(self, i, j):
        """(overlap share, relation of scan j in scan i's frame) as the scans register it."""
        if i not in self.trees:
            self.trees[i] = cKDTree(self.scans[i])
            self.normals[i] = normals_of(self.scans[i], self.trees[i])
        a, b, tree = self.scans[i], self.scans[j], self.trees[i]
        r, e = relative(self.ref[i], self.ref[j]), relative(self.est[i], self.est[j])
        fits = []
        for start in (r, e, correlative(a, b, r, e)):
            x = icp_from(a, tree, self.normals[i], b, start)
            if x is not None:
                fits.append((overlap(tree, b, x), x))
        return max(fits, key=lambda v: v[0]) if fits else (0.0, None)

    def verdict(self, i, j, max_xy, max_theta):
        """'reference', 'estimate', 'both', 'neither' or 'unknown', and the two distances (m, rad)
        of the reference's and the estimate's relation from the scans' own."""
        share, x = self.scans_relation(i, j)
        if x is None or share < MIN_OVERLAP:
            return "unknown", share, (np.nan, np.nan), (np.nan, np.nan)
        d_ref = relation_error(x, relative(self.ref[i], self.ref[j]))
        d_est = relation_error(x, relative(self.est[i], self.est[j]))
        off_ref = d_ref[0] > max_xy or d_ref[1] > max_theta
        off_est = d_est[0] > max_xy or d_est[1] > max_theta
        if off_ref and off_est:
            v = "both"
        elif off_ref:
            v = "reference"
        elif off_est:
            v = "estimate"
        else:
            v = "neither"
        return v, share, d_ref, d_est


def main():
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    threshold = float(sys.argv[5]) if len(sys.argv) == 6 else 0.3
    scans = [points(r) for r in read_scans(sys.argv[1])]
    ref, est = read_poses(sys.argv[3]), read_poses(sys.argv[4])
    index = {t: i for i, t in enumerate(stamps(sys.argv[3]))}
    if len(ref) != len(scans) or len(est) != len(scans):
        sys.exit(f"{len(scans)} scans, {len(ref)} reference poses, {len(est)} estimated poses")
    judge = Judge(scans, ref, est)
    # The reference's breaks: consecutive steps the scans place more than STEP_XY / STEP_THETA
    # away from the reference's step and within them of the estimate's.
    breaks = [k for k in range(len(scans) - 1)
              if judge.verdict(k, k + 1, STEP_XY, STEP_THETA)[0] == "reference"]
    print(f"reference breaks (consecutive steps the scans contradict by > {STEP_XY} m or "
          f"{np.degrees(STEP_THETA):.1f} deg, where the estimate agrees): {len(breaks)} of "
          f"{len(scans) - 1}: {' '.join(map(str, breaks))}")
    worst_all = worst_kept = 0.0
    counts = {}
    for line in open(sys.argv[2]):
        if line.startswith("#"):
            continue
        f = line.split()
        i, j = index.get(round(float(f[0]), 6)), index.get(round(float(f[1]), 6))
        if i is None or j is None:
            continue
        i, j = min(i, j), max(i, j)
        g = np.array([float(f[2]), float(f[3]), float(f[7])])
        err = relation_error(g, relative(est[i], est[j]))[0] if index[round(float(f[0]), 6)] == i \
            else relation_error(relative(ref[j], ref[i]), relative(est[j], est[i]))[0]
        worst_all = max(worst_all, err)
        if err <= threshold:
            worst_kept = max(worst_kept, err)
            continue
        v, share, d_ref, d_est = judge.verdict(i, j, threshold, np.inf)
        if v == "unknown":
            spanned = [k for k in breaks if i <= k < j]
            if spanned:
                v = "spans a reference break"
        counts[v] = counts.get(v, 0) + 1
        if v not in ("reference", "spans a reference break"):
            worst_kept = max(worst_kept, err)
        print(f"scans {i} -> {j}: error {err:.3f} m; the scans' relation (overlap {100 * share:.0f} %) "
              f"lies {d_ref[0]:.3f} m from the reference, {d_est[0]:.3f} m from the estimate: {v}")
    print(f"summary: max error {worst_all:.3f} m; over {threshold} m: " +
          ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) +
          f"; max error not put down to the reference {worst_kept:.3f} m")


if __name__ == "__main__":
    main()
