#!/usr/bin/python3
"""Frame-to-model depth tracking with Open3D, KinectFusion's scheme, as a reference point for
`headway odometry`: each frame's depth cloud (2 cm voxels) is registered by point-to-plane ICP
(6 cm, then 2 cm) against the cloud extracted from a TSDF volume (1 cm voxels) of all earlier
frames, starting from a constant-velocity guess, then fused into the volume. Writes a TUM
trajectory of the colour frames; score it with `headway evaluate`.

  /usr/bin/python3 scripts/open3d_frame_to_model.py SEQ OUT.txt [--refresh N]

Needs Debian's python3-open3d (0.16; its tensor SLAM pipeline needs a GPU, so the legacy TSDF
volume is used). About 0.3 s a frame on this machine.
"""
import argparse
import os
import sys
import time

import numpy as np
import open3d as o3d

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from open3d_odometry import associate, quaternion, read_camera, read_list  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("seq")
    ap.add_argument("out")
    ap.add_argument("--refresh", type=int, default=10, help="frames between model extractions")
    a = ap.parse_args()
    cam = read_camera(os.path.join(a.seq, "camera.yaml"))
    scale = cam.get("depth_scale", 5000.0)
    pairs = associate(read_list(os.path.join(a.seq, "rgb.txt")),
                      read_list(os.path.join(a.seq, "depth.txt")))
    if len(pairs) < 2:
        sys.exit(f"{a.seq}: fewer than two associated frames")
    h, w = np.asarray(o3d.io.read_image(os.path.join(a.seq, pairs[0][2]))).shape
    intrinsic = o3d.camera.PinholeCameraIntrinsic(w, h, cam["fx"], cam["fy"], cam["cx"], cam["cy"])
    volume = o3d.pipelines.integration.ScalableTSDFVolume(
        voxel_length=0.01, sdf_trunc=0.04,
        color_type=o3d.pipelines.integration.TSDFVolumeColorType.NoColor)
    criteria = o3d.pipelines.registration.ICPConvergenceCriteria(max_iteration=30)
    point_to_plane = o3d.pipelines.registration.TransformationEstimationPointToPlane()
    pose, previous, model, poses = np.eye(4), np.eye(4), None, []
    start = time.perf_counter()
    for i, (t, rgb, depth_file) in enumerate(pairs):
        depth = o3d.io.read_image(os.path.join(a.seq, depth_file))
        color = o3d.io.read_image(os.path.join(a.seq, rgb))
        cloud = o3d.geometry.PointCloud.create_from_depth_image(
            depth, intrinsic, np.eye(4), depth_scale=scale, depth_trunc=4.0).voxel_down_sample(0.02)
        if i > 0:
            guess = pose @ np.linalg.inv(previous) @ pose  # constant velocity
            for threshold in (0.06, 0.02):
                guess = o3d.pipelines.registration.registration_icp(
                    cloud, model, threshold, guess, point_to_plane, criteria).transformation
            previous, pose = pose, guess
        poses.append((t, pose.copy()))
        rgbd = o3d.geometry.RGBDImage.create_from_color_and_depth(
            color, depth, depth_scale=scale, depth_trunc=4.0, convert_rgb_to_intensity=True)
        volume.integrate(rgbd, intrinsic, np.linalg.inv(pose))
        if model is None or i % a.refresh == 0:
            model = volume.extract_point_cloud()
            if not model.has_normals():
                model.estimate_normals()
            model = model.voxel_down_sample(0.01)
    seconds = time.perf_counter() - start
    with open(a.out, "w") as f:
        for t, P in poses:
            q = quaternion(P[:3, :3])
            f.write("%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n" % (t, *P[:3, 3], *q))
    print(f"open3d frame-to-model: {len(poses)} frames, {seconds:.1f} s, "
          f"{seconds / len(poses):.3f} s a frame", file=sys.stderr)


if __name__ == "__main__":
    main()
