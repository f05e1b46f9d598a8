#!/usr/bin/python3
"""open3d_poisson.py IN.xyz OUT.ply [--depth 8] [--k 18]

Open3D's screened Poisson reconstruction as users run it on xyz-only points (`onering bench
reconstruct` times and scores it beside the spherical embedding):
  pcd.estimate_normals(KDTreeSearchParamKNN(K))
  pcd.orient_normals_consistent_tangent_plane(K)      # the MST orientation
  TriangleMesh.create_from_point_cloud_poisson(pcd, depth=DEPTH)
Prints "TIMING load_s=.. compute_s=.. write_s=.. estimate_s=.. orient_s=.. poisson_s=.."
(compute = the three steps). A benchmark tool only: OneRing never depends on Open3D."""
import argparse
import sys
import time

import open3d as o3d


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--depth", type=int, default=8)
    ap.add_argument("--k", type=int, default=18)
    a = ap.parse_args()
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    t0 = time.perf_counter()
    pcd = o3d.io.read_point_cloud(a.inp, format="xyz")
    load_s = time.perf_counter() - t0
    if len(pcd.points) == 0:
        print(f"open3d_poisson: no points read from {a.inp}", file=sys.stderr)
        return 1
    t0 = time.perf_counter()
    pcd.estimate_normals(search_param=o3d.geometry.KDTreeSearchParamKNN(knn=a.k))
    t1 = time.perf_counter()
    pcd.orient_normals_consistent_tangent_plane(a.k)
    t2 = time.perf_counter()
    mesh, _ = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(pcd, depth=a.depth)
    t3 = time.perf_counter()
    o3d.io.write_triangle_mesh(a.out, mesh, write_ascii=False)
    write_s = time.perf_counter() - t3
    print(f"TIMING load_s={load_s:.6f} compute_s={t3 - t0:.6f} write_s={write_s:.6f} estimate_s={t1 - t0:.6f} "
          f"orient_s={t2 - t1:.6f} poisson_s={t3 - t2:.6f} n={len(pcd.points)} depth={a.depth} k={a.k}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
