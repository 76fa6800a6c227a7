# SPDX-License-Identifier: GPL-2.0-or-later
"""Why the YADE step costs more than the flat reference kernel: both against the specimen size.

    yade [-j T] -n -x bench/footprint.py kernel=EXE [sizes=0.02x0.04,0.04x0.08,0.08x0.16] [steps=200]
                                         [rounds=7] [out=FILE.json]

For each size (width x height [m], D 2-4 mm as the default specimen) one scene of this process: the
flexible model loaded as in bench/compare.py, the heap it allocates (glibc mallinfo2: bytes in use
after building the scene and after its first step, which creates the contact geometry and springs),
(the interactions with their geometry and springs are made by the build; the first step adds the
collider's boxes and lists and the integrator's per-cell contact lists and triangle data), then that scene exported for the reference kernel (bench/ref/export_flat.py) after 300 steps.  Each
round steps every scene `steps` steps and runs the kernel on each export as many steps; the ratio
YADE / kernel is taken within each round (median, min-max).  A ratio that grows with the size while
both sides do the same work per cell says the difference is memory traffic, not arithmetic: the YADE
data of a scene (bodies, states, shapes, node vectors, interactions) spread over the heap leave the
caches sooner than the kernel's flat arrays."""

import ctypes
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))  # yade -x: the bench folder
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), "ref"))
from compare import block, kernel_block, vgcm_scene  # noqa: E402

from common import parse_args, write_json  # noqa: E402


class _MallInfo2(ctypes.Structure):
    _fields_ = [
        (n, ctypes.c_size_t)
        for n in (
            "arena",
            "ordblks",
            "smblks",
            "hblks",
            "hblkhd",
            "usmblks",
            "fsmblks",
            "uordblks",
            "fordblks",
            "keepcost",
        )
    ]


def heap_in_use():
    """Bytes allocated and not freed (glibc: small chunks + mmapped blocks), after a Python collection."""
    import gc

    gc.collect()
    libc = ctypes.CDLL("libc.so.6")
    libc.mallinfo2.restype = _MallInfo2
    m = libc.mallinfo2()
    return m.uordblks + m.hblkhd


def main():
    from yade import O

    from export_flat import export
    from vgcm import config

    a = parse_args(
        sys.argv[1:],
        dict(kernel="", sizes="0.02x0.04,0.04x0.08,0.08x0.16", steps=200, rounds=7, out=""),
        "bench/footprint.py",
    )
    if not a["kernel"]:
        sys.exit("bench/footprint.py: kernel=EXE (the compiled bench/ref/kernel.cpp) is required")
    try:
        sizes = [tuple(float(x) for x in s.split("x")) for s in str(a["sizes"]).split(",")]
        ok = all(len(s) == 2 and s[0] > 0 and s[1] > 0 for s in sizes)
    except ValueError:
        ok = False
    if not ok:
        sys.exit(
            f"bench/footprint.py: sizes must be WxH[,WxH...] with W, H > 0 in m (e.g. 0.04x0.08), got {a['sizes']!r}"
        )
    rows = []
    for k, (w, h) in enumerate(sizes):
        scene = 0 if k == 0 else O.addScene()
        O.switchToScene(scene)
        asm = config.make_specimen(config.parameters("uniaxial", [f"width={w}", f"height={h}"]))
        u0 = heap_in_use()
        vgcm_scene("flexible", asm)
        u1 = heap_in_use()
        O.step()
        u2 = heap_in_use()
        block(299)
        data = f"/tmp/vgcm_footprint_{k}.bin"
        info = export(data)
        rows.append(
            dict(
                width=w,
                height=h,
                scene=scene,
                data=data,
                cells=info["cells"],
                nodes=info["nodes"],
                contacts=info["contacts"],
                heap_build=u1 - u0,
                heap_first_step=u2 - u1,
                yade=[],
                kernel=[],
            )
        )
    for _ in range(a["rounds"]):
        for r in rows:
            O.switchToScene(r["scene"])
            r["yade"].append(block(a["steps"]))
            r["kernel"].append(kernel_block(a["kernel"], r["data"], a["steps"], O.numThreads))
    out = []
    for r in rows:
        ratio = [y / k for y, k in zip(r["yade"], r["kernel"])]
        y, k = statistics.median(r["yade"]), statistics.median(r["kernel"])
        d = dict(
            width=r["width"],
            height=r["height"],
            cells=r["cells"],
            nodes=r["nodes"],
            contacts=r["contacts"],
            heap_bytes_per_cell=r["heap_build"] / r["cells"],
            heap_first_step_per_cell=r["heap_first_step"] / r["cells"],
            heap_mb=(r["heap_build"] + r["heap_first_step"]) / 1e6,
            yade_ms=y,
            kernel_ms=k,
            yade_ns_per_cell=1e6 * y / r["cells"],
            kernel_ns_per_cell=1e6 * k / r["cells"],
            ratio=(statistics.median(ratio), min(ratio), max(ratio)),
        )
        out.append(d)
        print(
            f"footprint: threads {O.numThreads} {d['width'] * 1e3:g} x {d['height'] * 1e3:g} mm: cells {d['cells']} "
            f"contacts {d['contacts']} heap {d['heap_mb']:.1f} MB ({d['heap_bytes_per_cell']:.0f} B/cell built, "
            f"{d['heap_first_step_per_cell']:.0f} B/cell more at the first step); YADE {y:.3f} ms/step "
            f"({d['yade_ns_per_cell']:.0f} ns/cell), kernel {k:.3f} ({d['kernel_ns_per_cell']:.0f} ns/cell); "
            f"YADE/kernel {d['ratio'][0]:.2f} ({d['ratio'][1]:.2f} .. {d['ratio'][2]:.2f})"
        )
    write_json(a["out"], dict(threads=O.numThreads, steps=a["steps"], rounds=a["rounds"], rows=out))


if __name__ == "__main__":
    main()
    os._exit(0)
