# SPDX-License-Identifier: GPL-2.0-or-later
"""PNG frames (and an MP4 where ffmpeg is installed) of a VTK time series (vgcm.series, written with vtk_every=N),
rendered off screen by VTK (vgcm.render):

    python3 scripts/render_series.py out/uniaxial.pvd                   # out/uniaxial_frames/frame_*.png (+ .mp4)
    python3 scripts/render_series.py out/uniaxial.pvd --strip 4 --frames 8,17,23,25 --png docs/img/uniaxial_series.png
    python3 scripts/render_series.py out/uniaxial.pvd --field von_mises --warp 20

Plain python3 with VTK (python3-vtk9), from anywhere; without DISPLAY it starts its own Xvfb."""

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "py"))
from vgcm import render  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("pvd", help="the series' .pvd (OUT/<test>.pvd)")
ap.add_argument("--out", help="folder of the PNG frames (default: beside the .pvd, <test>_frames)")
ap.add_argument("--strip", type=int, metavar="N", help="instead: N frames, first to last, side by side in one PNG")
ap.add_argument("--png", help="with --strip: the PNG (default OUT/<test>_strip.png)")
ap.add_argument("--frames", help="with --strip: the frame numbers instead, e.g. 8,17,23,-1 (negative: from the end)")
ap.add_argument("--field", choices=("von_mises", "displacement"), help="colour the cells by it (default: plain)")
ap.add_argument("--warp", type=float, default=1.0, help="displacement scale (1: as it is)")
ap.add_argument("--height", type=int, default=900, help="picture height [px]")
ap.add_argument("--fps", type=int, default=8, help="MP4 frames per second")
args = ap.parse_args()
stem = os.path.splitext(args.pvd)[0]
if args.strip or args.frames:
    picks = [int(k) for k in args.frames.split(",")] if args.frames else None
    png = render.render_strip(
        args.pvd, args.png or stem + "_strip.png", args.strip, args.height, args.warp, args.field, picks
    )
    print(f"wrote {png}")
else:
    folder = args.out or stem + "_frames"
    pngs = render.render_frames(args.pvd, folder, args.height, args.warp, args.field)
    print(f"wrote {len(pngs)} frames: {folder}/frame_*.png")
    mp4 = render.to_mp4(folder, stem + ".mp4", args.fps)
    print(f"wrote {mp4}" if mp4 else "no ffmpeg: no MP4")
