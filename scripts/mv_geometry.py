#!/usr/bin/env python3
"""What the multi-view net's cost volume can see on a dataset of 4-view chunks (diagnostic).

For every chunk (views 0..2 are the sources, view 3 the reference) and every reference column,
the wall point at the ground-truth depth is projected into each source view, with the cost
volume's own projection (F3Loc's: column w looks along atan(((W-1)/2 - w) / (W F_W))). It
prints, per set:

- the baseline (distance from each source to the reference, metres);
- the parallax: the column shift of that point against a point at infinity on the same ray (what
  only the translation produces; pure rotation gives 0), in image pixels at the dataset's width
  and in feature columns at each column count of --columns;
- the depth resolution: the column shift in a source when the depth changes by 10 %, in feature
  columns. A cost volume whose views shift by much less than one feature column for a 10 % change
  cannot tell those depths apart, whatever its features;
- an upper bound of the cost volume with perfect, view-invariant features: each source column's
  feature is the world point its ray hits (linearly interpolated between feature columns), each
  depth hypothesis is scored by the distance between the reference's true point and the source
  feature sampled where the hypothesis projects, the best hypothesis wins; its L1 depth error
  and the share of reference columns that no source view sees.

Reads poses.txt and depth160.txt of each scene of the split (Gibson layout, as `floc synth`
writes it). numpy only.
"""
import argparse
import json
import pathlib
import sys

import numpy as np


def fail(msg):
    print(f"mv_geometry.py: {msg}", file=sys.stderr)
    sys.exit(1)


def read_matrix(path, cols):
    try:
        rows = [line.split() for line in path.read_text().splitlines() if line.strip()]
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    for i, r in enumerate(rows):
        if cols is not None and len(r) != cols:
            fail(f"{path}:{i + 1}: {len(r)} values, expected {cols}")
    try:
        m = np.array(rows, dtype=np.float64)
    except ValueError:
        fail(f"{path}: a value is not a number")
    if not np.all(np.isfinite(m)):
        fail(f"{path}: NaN or infinite value")
    return m


def read_yaml_scalar(path, key):
    for line in path.read_text().splitlines():
        if line.split(":")[0].strip() == key:
            return float(line.split(":", 1)[1])
    fail(f"{path}: no key {key}")


def read_split(path, split):
    names, cur = [], None
    for line in path.read_text().splitlines():
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        if s.endswith(":"):
            cur = s[:-1]
        elif s.startswith("- ") and cur == split:
            names.append(s[2:].strip())
    if not names:
        fail(f"{path}: no scenes in split {split}")
    return names


def column_angles(n, f_w):
    return np.arctan(((n - 1) / 2 - np.arange(n)) / (n * f_w))


def resample(depth, n_out, f_w):
    """Planar depth at n_out columns from the depth at depth.shape[-1] columns (the ray of each
    output column intersected with the polyline of the input columns' wall points)."""
    n_in = depth.shape[-1]
    if n_in == n_out:
        return depth
    # Output column j at image x = (j + 0.5) W / n_out - 0.5, as a stride-s feature column; in
    # units of the input grid. Linear interpolation of the lateral slope keeps points on walls.
    x = (np.arange(n_out) + 0.5) * n_in / n_out - 0.5
    slope_in = ((n_in - 1) / 2 - np.arange(n_in)) / (n_in * f_w)
    slope_out = ((n_in - 1) / 2 - x) / (n_in * f_w)
    out = np.empty(depth.shape[:-1] + (n_out,))
    for idx in np.ndindex(depth.shape[:-1]):
        # the wall point of each input column, (forward, left)
        fwd = depth[idx]
        left = fwd * slope_in
        # interpolate the wall polyline at the output ray: parameter along the input columns
        pos = np.clip(x, 0, n_in - 1)
        i0 = np.floor(pos).astype(int).clip(0, n_in - 2)
        t = pos - i0
        f0, f1, l0, l1 = fwd[i0], fwd[i0 + 1], left[i0], left[i0 + 1]
        # ray: left = slope_out * fwd; segment: (f0 + u (f1 - f0), l0 + u (l1 - l0))
        num = l0 - slope_out * f0
        den = slope_out * (f1 - f0) - (l1 - l0)
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.where(np.abs(den) > 1e-12, num / den, t)
        u = np.clip(u, 0, 1)
        out[idx] = f0 + u * (f1 - f0)
    return out


def world_points(pose, depth, f_w):
    """Wall points [..., n, 2] of every column of a view at pose (x, y, yaw)."""
    n = depth.shape[-1]
    slope = ((n - 1) / 2 - np.arange(n)) / (n * f_w)
    fwd, left = depth, depth * slope
    c, s = np.cos(pose[..., 2:3]), np.sin(pose[..., 2:3])
    return np.stack([pose[..., 0:1] + c * fwd - s * left, pose[..., 1:2] + s * fwd + c * left], -1)


def project(pose, pts, n, f_w):
    """Column coordinate (continuous, 0 = leftmost of n) and forward distance of world points."""
    dx, dy = pts[..., 0] - pose[..., 0:1], pts[..., 1] - pose[..., 1:2]
    c, s = np.cos(pose[..., 2:3]), np.sin(pose[..., 2:3])
    fwd, left = c * dx + s * dy, -s * dx + c * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        w = (n - 1) / 2 - left / fwd * n * f_w
    return w, fwd


def pct(a, qs=(10, 50, 90)):
    a = np.asarray(a)
    a = a[np.isfinite(a)]
    return " / ".join(f"{np.percentile(a, q):.2f}" for q in qs) if a.size else "n/a"


def analyse(set_dir, split, columns, views, hyp):
    """Prints the figures of one set and returns them as a dict (for --json)."""
    fig = {"set": f"{set_dir.parent.name}/{set_dir.name}", "split": split}
    f_w = read_yaml_scalar(set_dir / "camera.yaml", "F_W")
    width = int(read_yaml_scalar(set_dir / "camera.yaml", "width"))
    scenes = read_split(set_dir / "split.yaml", split)
    poses, depths = [], []
    for sc in scenes:
        p = read_matrix(set_dir / sc / "poses.txt", 3)
        d = read_matrix(set_dir / sc / "depth160.txt", None)
        if len(p) % views or len(p) != len(d):
            fail(f"{set_dir / sc}: {len(p)} poses and {len(d)} depth lines, not chunks of {views}")
        poses.append(p.reshape(-1, views, 3))
        depths.append(d.reshape(-1, views, d.shape[1]))
    poses, depths = np.concatenate(poses), np.concatenate(depths)
    n_chunks, n160 = len(poses), depths.shape[-1]
    ref, src = poses[:, -1], poses[:, :-1]  # [N, 3], [N, L, 3]
    L = src.shape[1]
    base = np.linalg.norm(src[..., :2] - ref[:, None, :2], axis=-1)
    fig.update(chunks=n_chunks, floors=len(scenes), width=width,
               baseline_median_m=[float(np.median(base[:, v])) for v in range(L)])
    print(f"{set_dir.parent.name}/{set_dir.name} ({split}): {n_chunks} chunks of {views} views over {len(scenes)} floors, "
          f"images {width} px wide, F_W {f_w}")
    print(f"  baseline source->reference, m (p10 / median / p90): "
          + ", ".join(f"view {v}: {pct(base[:, v])}" for v in range(L)))

    # Parallax and depth resolution at the image's own columns (depth160 resampled to width).
    d_img = resample(depths[:, -1], width, f_w)  # [N, W]
    p_true = world_points(ref, d_img, f_w)  # [N, W, 2]
    rows = []
    for v in range(L):
        s = src[:, v]
        w_d, fwd_d = project(s, p_true, width, f_w)
        far = world_points(ref, d_img * 1e6, f_w)
        w_inf, _ = project(s, far, width, f_w)
        near = world_points(ref, d_img * 1.1, f_w)
        w_10, _ = project(s, near, width, f_w)
        ok = (fwd_d > 0.1) & (w_d > -0.5) & (w_d < width - 0.5)
        rows.append((v, np.abs(w_d - w_inf)[ok], np.abs(w_10 - w_d)[ok], ok.mean(),
                     np.where(ok, np.abs(w_10 - w_d), np.nan)))
    print(f"  reference columns seen by the source (share), parallax in px at {width} wide and "
          f"shift for +10 % depth in px (p10 / median / p90):")
    for v, par, res, seen, _ in rows:
        print(f"    view {v}: seen {seen:.2f}; parallax {pct(par)}; +10 % depth {pct(res)}")
    allres = np.concatenate([r[2] for r in rows])
    fig["parallax_median_px"] = [float(np.median(r[1])) for r in rows]
    # By position in the image (fifths of the width, left to right): forward motion leaves the
    # centre, near the direction of travel, with the least parallax.
    by_col = np.concatenate([r[4] for r in rows], 0)  # [N L, W]
    fifth = np.minimum(4, np.arange(width) * 5 // width)
    fig["shift_10pct_median_px_by_fifth"] = [float(np.nanmedian(by_col[:, fifth == q]))
                                             for q in range(5)]
    print("    +10 % depth, median px by fifth of the width (left to right): " +
          " / ".join(f"{x:.2f}" for x in fig["shift_10pct_median_px_by_fifth"]))
    fig["per_columns"] = {}
    for n in columns:
        scale = n / width
        fig["per_columns"][n] = {"shift_10pct_median_columns": float(np.median(allres * scale)),
                                 "share_under_half_column": float((allres * scale < 0.5).mean())}
        print(f"    at {n} feature columns: +10 % depth moves {pct(allres * scale)} columns; "
              f"share of (column, view) pairs under 0.5 columns: {(allres * scale < 0.5).mean():.2f}")

    # Perfect-feature cost volume at each column count.
    d_min, d_max, h, D = hyp
    d_vals = np.linspace(d_min ** h, d_max ** h, D) ** (1 / h)
    print(f"  perfect-feature cost volume ({D} hypotheses {d_min}-{d_max} m); over the reference "
          f"columns some source sees: mean and median |error|, the share within 10 % of the true "
          f"depth; the share of columns no source sees:")
    for n in columns:
        d_ref = resample(depths[:, -1], n, f_w)  # [N, n]
        d_src = resample(depths[:, :-1], n, f_w)  # [N, L, n]
        q_src = world_points(src, d_src, f_w)  # [N, L, n, 2]
        p_ref = world_points(ref, d_ref, f_w)  # [N, n, 2]
        slope = ((n - 1) / 2 - np.arange(n)) / (n * f_w)
        cost = np.zeros((n_chunks, n, D))
        count = np.zeros((n_chunks, n, D))
        for k, d in enumerate(d_vals):
            hyp_pts = world_points(ref, np.full((n_chunks, n), d), f_w)
            for v in range(L):
                w, fwd = project(src[:, v], hyp_pts, n, f_w)
                g = w / n * 2 - 1  # the net's normalization (F3Loc's)
                ok = (g > -1) & (g < 1) & (fwd > 0.05)
                wc = np.clip(w, 0, n - 1)
                i0 = np.floor(wc).astype(int).clip(0, n - 2)
                t = (wc - i0)[..., None]
                qv = q_src[:, v]
                q = (np.take_along_axis(qv, i0[..., None].repeat(2, -1), 1) * (1 - t)
                     + np.take_along_axis(qv, (i0 + 1)[..., None].repeat(2, -1), 1) * t)
                dist = np.linalg.norm(q - p_ref, axis=-1)
                cost[:, :, k] += np.where(ok, dist, 0)
                count[:, :, k] += ok
        seen = count.max(-1) > 0
        mean_cost = np.where(count > 0, cost / np.maximum(count, 1), np.inf)
        est = d_vals[np.argmin(mean_cost, -1)]
        err = np.abs(est - d_ref)
        within = (err <= 0.1 * d_ref)[seen].mean()
        fig["per_columns"][n].update(perfect_l1_m=float(err[seen].mean()),
                                     perfect_median_m=float(np.median(err[seen])),
                                     perfect_within_10pct=float(within),
                                     unseen=float(1 - seen.mean()))
        print(f"    {n} columns: L1 {err[seen].mean():.3f} m, median {np.median(err[seen]):.3f} m, "
              f"within 10 % {within:.2f}, unseen {1 - seen.mean():.2f}")
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sets", nargs="+", type=pathlib.Path, help="set folders (synth_f, synth_g)")
    ap.add_argument("--split", default="test")
    ap.add_argument("--columns", default="20,40,160", help="feature column counts")
    ap.add_argument("--views", type=int, default=4)
    ap.add_argument("--json", type=pathlib.Path, help="also write the figures here")
    args = ap.parse_args()
    cols = [int(c) for c in args.columns.split(",")]
    results = []
    for s in args.sets:
        if not (s / "camera.yaml").is_file():
            fail(f"{s}: no camera.yaml (not a set folder)")
        results.append(analyse(s, args.split, cols, args.views, (0.1, 15.0, -0.2, 128)))
    if args.json:
        tmp = args.json.with_suffix(".tmp")
        tmp.write_text(json.dumps(results, indent=1) + "\n")
        tmp.replace(args.json)


if __name__ == "__main__":
    main()
