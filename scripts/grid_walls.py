#!/usr/bin/python3
"""Doubled or displaced walls in an occupancy grid, against the true map (measures only).

    scripts/grid_walls.py GRID.yaml TRUTH.yaml [--align EST.txt GT.txt] [--within M]
                          [--png OUT.png] [--crop X0 Y0 X1 Y1] [--scale S]

Both are ROS map_server pairs (YAML + trinary PGM, row 0 at the top, `origin` the lower-left
cell's corner in metres), as `headway grid` and `headway simulate --floor-plan` write them, in
the same map frame, or (--align) the grid's cells first moved by the rigid motion that best fits the
estimated trajectory to the true one (TUM files, poses matched by stamp; the alignment ATE uses),
so that a small heading error at the start does not count as displaced walls. Prints:
  - precision: the share of the grid's occupied cells lying within M metres (default 0.1: two
    5 cm cells) of a true occupied cell. A wall laid twice, or a pass laid beside another, puts
    cells in free space and lowers it;
  - recall: the share of the true occupied cells the grid observed (an estimated free or occupied
    cell within M) that have an estimated occupied cell within M;
  - the farthest estimated occupied cell from any true wall, metres.
With --png it writes the grid (or the crop, in metres in the map frame) as a greyscale PNG, scaled
by S (default 1; a fraction shrinks by taking each block's darkest cell, so thin walls stay).
Needs python3-numpy, python3-scipy and python3-pil (Debian 12).
"""
import argparse
import os
import sys

import numpy as np
from PIL import Image
from scipy import ndimage


def read_map(path):
    meta = {}
    try:
        with open(path) as f:
            for line in f:
                if ":" in line:
                    key, value = line.split(":", 1)
                    meta[key.strip()] = value.strip()
    except OSError as e:
        sys.exit(f"{path}: cannot read: {e.strerror}")
    image = meta.get("image")
    if image is None or "resolution" not in meta or "origin" not in meta:
        sys.exit(f"{path}: not a map YAML (image, resolution and origin needed)")
    if not image.startswith("/"):
        image = path.rsplit("/", 1)[0] + "/" + image if "/" in path else image
    try:
        pixels = np.array(Image.open(image).convert("L"))
        origin = [float(v) for v in meta["origin"].strip("[]").split(",")[:2]]
        resolution = float(meta["resolution"])
    except (OSError, ValueError) as e:
        sys.exit(f"{path}: {image}: {e}")
    if len(origin) != 2 or not resolution > 0:
        sys.exit(f"{path}: origin needs x and y, resolution must be positive")
    return pixels, resolution, np.array(origin)


def cell_centres(mask, resolution, origin):
    rows, cols = np.nonzero(mask)
    height = mask.shape[0]
    x = origin[0] + (cols + 0.5) * resolution
    y = origin[1] + (height - 1 - rows + 0.5) * resolution
    return np.column_stack([x, y])


def read_tum_xy(path):
    poses = {}
    try:
        f = open(path)
    except OSError as e:
        sys.exit(f"{path}: cannot read: {e.strerror}")
    with f:
        for number, line in enumerate(f, 1):
            if line.startswith("#") or not line.strip():
                continue
            v = line.split()
            if len(v) < 3:
                sys.exit(f"{path}:{number}: a pose needs a stamp, x and y")
            try:
                poses[v[0]] = (float(v[1]), float(v[2]))
            except ValueError:
                sys.exit(f"{path}:{number}: not a number")
    return poses


def rigid_fit(est_path, gt_path):
    """Rotation and translation taking the estimated positions onto the true ones (2D Kabsch)."""
    est, gt = read_tum_xy(est_path), read_tum_xy(gt_path)
    stamps = sorted(set(est) & set(gt), key=float)
    if len(stamps) < 2:
        sys.exit(f"grid_walls: {est_path} and {gt_path} share fewer than two stamps")
    a = np.array([est[s] for s in stamps])
    b = np.array([gt[s] for s in stamps])
    ma, mb = a.mean(axis=0), b.mean(axis=0)
    u, _, vt = np.linalg.svd((a - ma).T @ (b - mb))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rotation = vt.T @ np.diag([1.0, d]) @ u.T
    return rotation, mb - rotation @ ma


def distance_to(mask, resolution, origin, points):
    """Metres from each point to the nearest cell set in `mask` (inf outside the map)."""
    distance = ndimage.distance_transform_edt(~mask) * resolution
    height, width = mask.shape
    cols = np.floor((points[:, 0] - origin[0]) / resolution).astype(int)
    rows = height - 1 - np.floor((points[:, 1] - origin[1]) / resolution).astype(int)
    inside = (cols >= 0) & (cols < width) & (rows >= 0) & (rows < height)
    out = np.full(len(points), np.inf)
    out[inside] = distance[rows[inside], cols[inside]]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("grid")
    parser.add_argument("truth")
    parser.add_argument("--align", nargs=2, metavar=("EST", "GT"))
    parser.add_argument("--within", type=float, default=0.1)
    parser.add_argument("--png")
    parser.add_argument("--crop", type=float, nargs=4)
    parser.add_argument("--scale", type=float, default=1.0)
    a = parser.parse_args()
    grid, res, origin = read_map(a.grid)
    truth, true_res, true_origin = read_map(a.truth)
    occupied, known = grid < 100, grid != 205
    true_occupied = truth < 100
    if not occupied.any() or not true_occupied.any():
        sys.exit("grid_walls: no occupied cells in one of the maps")
    est = cell_centres(occupied, res, origin)
    if a.align:
        rotation, translation = rigid_fit(*a.align)
        est = est @ rotation.T + translation
    to_truth = distance_to(true_occupied, true_res, true_origin, est)
    walls = cell_centres(true_occupied, true_res, true_origin)
    if a.align:  # the true walls into the grid's frame
        walls_in_grid = (walls - translation) @ rotation
    else:
        walls_in_grid = walls
    to_est = distance_to(occupied, res, origin, walls_in_grid)
    to_known = distance_to(known, res, origin, walls_in_grid)
    seen = to_known <= a.within
    print(f"occupied cells {len(est)}; true occupied cells observed {int(seen.sum())} of {len(walls)}")
    print(f"precision {np.mean(to_truth <= a.within):.4f} (within {a.within} m of a true wall)")
    print(f"recall {np.mean(to_est[seen] <= a.within):.4f} (observed true walls with a cell within {a.within} m)")
    print(f"farthest occupied cell from a true wall {np.max(to_truth):.2f} m")
    if a.png:
        image = grid
        if a.crop:
            x0, y0, x1, y1 = a.crop
            h = grid.shape[0]
            c0, c1 = int((x0 - origin[0]) / res), int((x1 - origin[0]) / res)
            r0, r1 = h - int((y1 - origin[1]) / res), h - int((y0 - origin[1]) / res)
            image = grid[max(r0, 0):max(r1, 0), max(c0, 0):max(c1, 0)]
        if a.scale < 1.0:
            k = int(round(1.0 / a.scale))
            h, w = image.shape[0] // k * k, image.shape[1] // k * k
            image = image[:h, :w].reshape(h // k, k, w // k, k).min(axis=(1, 3))
        if os.path.lexists(a.png) and not os.path.isfile(a.png):
            sys.exit(f"{a.png}: exists and is not a regular file")
        partial = f"{a.png}.partial-{os.getpid()}"
        try:
            Image.fromarray(image.astype(np.uint8)).save(partial, format="PNG", optimize=True)
            os.replace(partial, a.png)
        finally:
            if os.path.exists(partial):
                os.remove(partial)


if __name__ == "__main__":
    main()
