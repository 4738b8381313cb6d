#!/usr/bin/python3
"""Stills and animations of a flapbody viewer folder with matplotlib (mplot3d).

    view_animation.py DIR/motion.js --still first_frame.png [--motion K] [--time T_OVER_PERIOD]
    view_animation.py DIR/motion.js --gif hover.gif [--motion K] [--fps 20] [--wingbeat-seconds 2]
    view_animation.py DIR/motion.js --mp4 hover.mp4 ...   (needs ffmpeg)

Reads the geometry and motions `flapbody view` writes (docs/VIEW.md) and draws what the
browser viewer draws, from the same numbers: each link posed by its frame's position and
quaternion, the wings as their planforms (leading edge red), the bodies as their ellipsoids or
visual boxes / cylinders / spheres / STL meshes, the hinge axes, the wing-tip trails and each wing's lift.
Frames are resampled uniformly in time, slow motion as in the viewer (one wingbeat in
--wingbeat-seconds of the animation); the links' poses are interpolated linearly between the
recorded frames (orientation by normalized linear blending of the quaternions, fine at the
frame spacing). Use Debian's /usr/bin/python3 (numpy, matplotlib, Pillow).
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def read_motion(path):
    text = open(path, encoding="utf-8").read().strip()
    prefix = "window.FLAPBODY_MOTION = "
    if not text.startswith(prefix):
        sys.exit(f"{path}: not a flapbody motion.js (expected '{prefix}...')")
    return json.loads(text[len(prefix):].rstrip(";"))


def rotation(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def pose_at(motion, t):
    """Per link (p, R) at time t, and the frame index i, fraction f."""
    ts = np.asarray(motion["frames"]["time"])
    i = int(np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(ts) - 2))
    dt = ts[i + 1] - ts[i]
    f = float(np.clip((t - ts[i]) / dt, 0, 1)) if dt > 0 else 0.0
    a = np.asarray(motion["frames"]["poses"][i]).reshape(-1, 7)
    b = np.asarray(motion["frames"]["poses"][i + 1]).reshape(-1, 7)
    qb = np.where((np.sum(a[:, 3:] * b[:, 3:], axis=1) < 0)[:, None], -b[:, 3:], b[:, 3:])
    poses = [(a[k, :3] + f * (b[k, :3] - a[k, :3]), rotation(a[k, 3:] + f * (qb[k] - a[k, 3:])))
             for k in range(len(a))]
    return poses, i, f


def interpolate(rows, i, f, k):
    a, b = np.asarray(rows[i][3 * k:3 * k + 3]), np.asarray(rows[i + 1][3 * k:3 * k + 3])
    return a + f * (b - a)


def shape_surface(shape):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
    s = np.asarray(shape["size"])
    if shape["kind"] in ("ellipsoid", "sphere"):
        pts = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], -1) * s
    elif shape["kind"] == "cylinder":
        h = np.linspace(-0.5, 0.5, 12)[:, None] * np.ones_like(u)
        pts = np.stack([s[0] * np.cos(u), s[1] * np.sin(u), s[2] * h], -1)
    else:  # box: a cube mapped onto the sphere grid's directions, scaled to the edges
        d = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], -1)
        pts = d / np.max(np.abs(d), axis=-1, keepdims=True) * s / 2
    o = shape["origin"]
    return pts @ rotation(np.asarray(o[3:])).T + np.asarray(o[:3])


def draw(ax, data, motion, t):
    g, L = data["geometry"], data["geometry"]["length_scale"]
    ax.cla()
    poses, i, f = pose_at(motion, t)
    for shape in g["shapes"]:
        p, R = poses[shape["link"]]
        o = shape["origin"]
        if shape["kind"] == "mesh":
            tri = np.asarray(shape["triangles"]).reshape(-1, 3, 3)
            tri = (tri @ rotation(np.asarray(o[3:])).T + np.asarray(o[:3])) @ R.T + p
            ax.add_collection3d(Poly3DCollection(tri, facecolor="#8a6d4b", edgecolor="none"))
            continue
        pts = shape_surface(shape) @ R.T + p
        ax.plot_surface(pts[..., 0], pts[..., 1], pts[..., 2], color="#8a6d4b", linewidth=0,
                        shade=True)
    for k, w in enumerate(g["wings"]):
        p, R = poses[w["link"]]
        outline = np.array(w["leading"] + w["trailing"][::-1])
        pts = np.c_[outline, np.zeros(len(outline))] @ R.T + p
        ax.add_collection3d(Poly3DCollection([pts], facecolor=("#3b7dd8", "#d8893b")[k % 2],
                                             edgecolor="#223344", alpha=0.8, linewidth=0.5))
        le = np.c_[np.asarray(w["leading"]), np.zeros(len(w["leading"]))] @ R.T + p
        ax.plot(le[:, 0], le[:, 1], le[:, 2], color="#c0392b", linewidth=1.5)
        times = np.linspace(max(motion["frames"]["time"][0], t - motion["period"]), t, 60)
        trail = np.array([interpolate(motion["frames"]["tips"], *pose_at(motion, s)[1:], k)
                          for s in times])
        ax.plot(trail[:, 0], trail[:, 1], trail[:, 2], color="#2a5db0", linewidth=1)
        at = interpolate(motion["frames"]["force_at"], i, f, k)
        lift = interpolate(motion["frames"]["force"], i, f, k)[2]
        ax.quiver(*at, 0, 0, lift / (0.5 * data["weight"]) * 0.4 * L, color="#c0392b")
    for a in g["axes"]:
        p, R = poses[a["link"]]
        d = R @ np.asarray(a["direction"]) * (0.3 if a["translation"] else 0.6) * L
        c = R @ np.asarray(a["point"]) + p
        ax.plot(*zip(c - d, c + d), color="#777777", linewidth=0.8)
    # Centred on the first drawn body, which a growing mode may carry away from the origin.
    c = poses[g["shapes"][0]["link"]][0] if g["shapes"] else np.zeros(3)
    ax.set_xlim(c[0] - 0.8 * L, c[0] + 0.8 * L)
    ax.set_ylim(c[1] - 0.8 * L, c[1] + 0.8 * L)
    ax.set_zlim(c[2] - 0.8 * L, c[2] + 0.8 * L)
    ax.set_box_aspect((1, 1, 1), zoom=1.3)
    ax.view_init(elev=32, azim=-56)
    ax.set_axis_off()
    n = (t - motion["frames"]["time"][0]) / motion["period"]
    ax.set_title(f"{g['model']}: {motion['name']}, wingbeat {int(n) + 1}, t/T = {n % 1:.2f}",
                 fontsize=9)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("motion_js")
    out = ap.add_mutually_exclusive_group(required=True)
    out.add_argument("--still")
    out.add_argument("--gif")
    out.add_argument("--mp4")
    ap.add_argument("--motion", type=int, default=0)
    ap.add_argument("--time", type=float, default=0.0, help="--still: time in periods")
    ap.add_argument("--fps", type=float, default=20)
    ap.add_argument("--wingbeat-seconds", type=float, default=2.0)
    ap.add_argument("--dpi", type=int, default=100)
    args = ap.parse_args()
    data = read_motion(args.motion_js)
    if not 0 <= args.motion < len(data["motions"]):
        sys.exit(f"--motion {args.motion}: the file has {len(data['motions'])} motions")
    motion = data["motions"][args.motion]
    fig = plt.figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot(projection="3d")
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.94)
    t0, t1 = motion["frames"]["time"][0], motion["frames"]["time"][-1]
    if args.still:
        draw(ax, data, motion, t0 + args.time * motion["period"])
        fig.savefig(args.still, dpi=args.dpi)
        return
    frames = max(2, int(round((t1 - t0) / motion["period"] * args.wingbeat_seconds * args.fps)))
    times = np.linspace(t0, t1, frames)
    anim = animation.FuncAnimation(fig, lambda k: draw(ax, data, motion, times[k]), frames=frames)
    if args.gif:
        anim.save(args.gif, writer=animation.PillowWriter(fps=args.fps), dpi=args.dpi)
    else:
        if not animation.FFMpegWriter.isAvailable():
            sys.exit("--mp4 needs ffmpeg (apt-get install ffmpeg); --gif needs only Pillow")
        anim.save(args.mp4, writer=animation.FFMpegWriter(fps=args.fps), dpi=args.dpi)


if __name__ == "__main__":
    main()
