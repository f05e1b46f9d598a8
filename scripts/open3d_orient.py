#!/usr/bin/python3
"""open3d_orient.py IN.xyz OUT.normals [--k K]

Open3D's normal orientation, as users run it (`onering bench orient` compares against it):
  pcd.estimate_normals(KDTreeSearchParamKNN(K))
  pcd.orient_normals_consistent_tangent_plane(K)
Prints "TIMING load_s=.. compute_s=.. write_s=.. estimate_s=.. orient_s=.." (compute = both steps).
A benchmark tool only: OneRing never depends on Open3D."""
import argparse
import sys
import time

import numpy as np
import open3d as o3d


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--k", type=int, default=18)
    a = ap.parse_args()
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    t0 = time.perf_counter()
    pcd = o3d.io.read_point_cloud(a.inp, format="xyz")
    load_s = time.perf_counter() - t0
    if len(pcd.points) == 0:
        print(f"open3d_orient: no points read from {a.inp}", file=sys.stderr)
        return 1
    t0 = time.perf_counter()
    pcd.estimate_normals(search_param=o3d.geometry.KDTreeSearchParamKNN(knn=a.k))
    estimate_s = time.perf_counter() - t0
    t1 = time.perf_counter()
    pcd.orient_normals_consistent_tangent_plane(a.k)
    orient_s = time.perf_counter() - t1
    t0 = time.perf_counter()
    np.savetxt(a.out, np.asarray(pcd.normals), fmt="%.9g")
    write_s = time.perf_counter() - t0
    print(f"TIMING load_s={load_s:.6f} compute_s={estimate_s + orient_s:.6f} write_s={write_s:.6f} "
          f"estimate_s={estimate_s:.6f} orient_s={orient_s:.6f} n={len(pcd.points)} peer=open3d_orient k={a.k}",
          flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
