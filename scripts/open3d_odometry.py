#!/usr/bin/python3
"""Open3D's frame-to-frame RGB-D odometry (hybrid photometric + geometric term) on a sequence in
Headway's layout (rgb.txt, depth.txt, camera.yaml), written as a TUM trajectory of the colour
frames, for a side-by-side comparison with `headway odometry` (scripts/compare_open3d.sh).

  /usr/bin/python3 scripts/open3d_odometry.py SEQ OUT.txt [--max-frames N]

Needs Debian's python3-open3d (0.16). Prints the wall time per frame to stderr.
"""
import argparse
import os
import sys
import time

import numpy as np
import open3d as o3d


def read_list(path):
    rows = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.split()
            if len(parts) < 2:
                sys.exit(f"{path}:{n}: expected 'timestamp file'")
            rows.append((float(parts[0]), parts[1]))
    return rows


def read_camera(path):
    values = {}
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0]
            if ":" in line:
                key, value = line.split(":", 1)
                try:
                    values[key.strip()] = float(value)
                except ValueError:
                    pass
    for key in ("fx", "fy", "cx", "cy"):
        if key not in values:
            sys.exit(f"{path}: no {key}")
    return values


def associate(rgb, depth, max_dt=0.02):
    """Each colour frame with the nearest depth frame within max_dt seconds, as TUM's associate.py."""
    stamps = np.array([t for t, _ in depth])
    pairs = []
    for t, f in rgb:
        i = int(np.argmin(np.abs(stamps - t)))
        if abs(stamps[i] - t) <= max_dt:
            pairs.append((t, f, depth[i][1]))
    return pairs


def quaternion(R):
    q = np.empty(4)
    tr = np.trace(R)
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q[3] = 0.25 * s
        q[0] = (R[2, 1] - R[1, 2]) / s
        q[1] = (R[0, 2] - R[2, 0]) / s
        q[2] = (R[1, 0] - R[0, 1]) / s
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q[i] = 0.25 * s
        q[3] = (R[k, j] - R[j, k]) / s
        q[j] = (R[j, i] + R[i, j]) / s
        q[k] = (R[k, i] + R[i, k]) / s
    return q / np.linalg.norm(q)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("seq")
    ap.add_argument("out")
    ap.add_argument("--max-frames", type=int, default=0)
    a = ap.parse_args()
    cam = read_camera(os.path.join(a.seq, "camera.yaml"))
    scale = cam.get("depth_scale", 5000.0)
    pairs = associate(read_list(os.path.join(a.seq, "rgb.txt")),
                      read_list(os.path.join(a.seq, "depth.txt")))
    if a.max_frames > 0:
        pairs = pairs[: a.max_frames]
    if len(pairs) < 2:
        sys.exit(f"{a.seq}: fewer than two associated frames")

    def load(rgb, depth):
        color = o3d.io.read_image(os.path.join(a.seq, rgb))
        d = o3d.io.read_image(os.path.join(a.seq, depth))
        return o3d.geometry.RGBDImage.create_from_color_and_depth(
            color, d, depth_scale=scale, depth_trunc=4.0, convert_rgb_to_intensity=True)

    first = load(pairs[0][1], pairs[0][2])
    h, w = np.asarray(first.depth).shape
    intrinsic = o3d.camera.PinholeCameraIntrinsic(w, h, cam["fx"], cam["fy"], cam["cx"], cam["cy"])
    option = o3d.pipelines.odometry.OdometryOption()
    term = o3d.pipelines.odometry.RGBDOdometryJacobianFromHybridTerm()
    pose = np.eye(4)
    poses = [pose.copy()]
    previous = first
    failures = 0
    start = time.perf_counter()
    for t, rgb, depth in pairs[1:]:
        current = load(rgb, depth)
        ok, T, _ = o3d.pipelines.odometry.compute_rgbd_odometry(
            current, previous, intrinsic, np.eye(4), term, option)
        if not ok:
            failures += 1
            T = np.eye(4)
        pose = pose @ T  # T maps the current frame into the previous one
        poses.append(pose.copy())
        previous = current
    seconds = time.perf_counter() - start
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        for (t, _, _), P in zip(pairs, poses):
            q = quaternion(P[:3, :3])
            f.write("%.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n" % (t, *P[:3, 3], *q))
    os.replace(tmp, a.out)
    print(f"open3d: {len(pairs)} frames, {failures} failed, {seconds:.1f} s, "
          f"{seconds / (len(pairs) - 1):.3f} s a frame", file=sys.stderr)


if __name__ == "__main__":
    main()
