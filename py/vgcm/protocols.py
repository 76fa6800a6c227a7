# SPDX-License-Identifier: GPL-2.0-or-later
"""The lab tests of formulation §8 on a scene made by `vgcm.build`.

    h = vgcm.build(asm, mat, model='flexible')
    r = vgcm.protocols.compression(asm, h, mat)                    # uniaxial
    r = vgcm.protocols.compression(asm, h, mat, confinement=10e6)  # biaxial
    r = vgcm.protocols.compression(asm, h, mat, tension=True)      # direct tension
    plat = vgcm.protocols.add_platens(disc, mat); r = vgcm.protocols.brazilian(disc, h, mat, plat)

Loading is by prescribed velocity: `Loading.rate` metres per step (the
velocity is rate/O.dt); the defaults are 1/64 (RATE: compression, tension) and
1/256 (BRAZILIAN_RATE) of the source's 6.25e-7 m with O.dt = 1, whose rate is not
quasi-static (docs/protocols.md, "Quasi-static check").
Sign convention: compression positive for stress and strain (rock
mechanics); lateral strain is negative when the specimen widens; the
"volumetric" strain of a 2D specimen is its areal strain eps_a + eps_l.

The curves are sampled inside YADE's engine loop (a PyRunner every
`Loading.sample_every` steps), which also stops the run: after the peak,
once the load has fallen below `Loading.stop_fraction` of it, or at
`Loading.max_strain`, or after `Loading.max_steps` steps."""
from dataclasses import dataclass, asdict
import math
import time

import numpy as np

from .boundary import Faces, BOTTOM, RIGHT, TOP, LEFT
from .macro import FirstPeak
from .scene import run

SOURCE_RATE = 6.25e-7   # m per step with O.dt = 1: the source's rate (formulation §8)
#: default loading rate of the compression and tension tests: 1/64 of the source's.  The source's rate
#: is not quasi-static here: halving it lowers sigma_c by 17 % (flexible) and 12 % (rigid).  From 1/64
#: to 1/128 the flexible sigma_c falls by 1.6 % (mean of seeds 1-3; the rigid one is converged from
#: 1/16); docs/protocols.md, "Quasi-static check".
RATE = SOURCE_RATE / 64
#: default loading rate of the Brazilian test: 1/256 of the source's.  sigma_t,ind falls by 8.7 % from
#: 1/64 to 1/128, 3.0 % to 1/256 and 0.4 % to 1/512 (flexible, mean of seeds 1-3); the disc is small,
#: 84 000 steps at 1/256.
BRAZILIAN_RATE = SOURCE_RATE / 256


@dataclass
class Loading:
    """How a test is driven and when it stops.

    rate           platen (face) displacement per step [m]; velocity = rate / O.dt
    ramp_steps     the velocity grows linearly from 0 to rate/O.dt over this many steps (a
                   sudden start sends a stress wave of about E v/c through the specimen and
                   cracks it near the loaded face; measured: 30 MPa on the default rigid
                   specimen), >= 1
    peak_drop      the peak is the first maximum after which the load falls by more than this
                   fraction of it (a Brazilian disc splits, then the platens compact the halves
                   and the load rises again: the first peak is the strength), in (0, 1); no
                   peak is sought during the velocity ramp
    stop_fraction  stop after the peak once the load is below this fraction of it, in (0, 1)
    post_peak_strain  ... or once the strain exceeds this multiple of the strain at the peak, > 1
    max_strain     stop at this axial strain (Brazilian: platen displacement / D), > 0
    max_steps      step budget of the loading phase, >= 1
    sample_every   steps between two points of the curves, >= 1
    iso_steps      biaxial: steps of the linear ramp of the isotropic pressure, >= 1
    iso_tolerance  biaxial: the isotropic phase ends when the axial reaction is within this
                   relative tolerance of p (and at least after iso_steps), in (0, 1)
    servo          quasi-static servo: 0 = constant rate; > 0: at every sample the loading
                   speed is rate x clip(2 - u/servo, 0, 1), u = VgcmIntegrator.unbalanced (the
                   unbalanced force ratio): full speed while u <= servo, held while u >= 2 servo
                   (after a crack burst the specimen relaxes before it is loaded further); it acts
                   after the start-up ramp, and the speed changes by at most
                   rate x sample_every/ramp_steps per sample, >= 0
    progress       seconds of wall time between progress lines on stdout; 0: silent"""
    rate: float = RATE
    ramp_steps: int = 1000
    peak_drop: float = 0.05
    stop_fraction: float = 0.7
    post_peak_strain: float = 1.5
    max_strain: float = 0.02
    max_steps: int = 400000
    sample_every: int = 20
    iso_steps: int = 2000
    iso_tolerance: float = 0.005
    servo: float = 0.0
    progress: float = 10.0

    def __post_init__(self):
        checks = (("rate", self.rate > 0, "> 0 [m per step]"),
                  ("ramp_steps", self.ramp_steps >= 1, ">= 1"),
                  ("peak_drop", 0 < self.peak_drop < 1, "in (0, 1)"),
                  ("stop_fraction", 0 < self.stop_fraction < 1, "in (0, 1)"),
                  ("post_peak_strain", self.post_peak_strain > 1, "> 1"),
                  ("max_strain", self.max_strain > 0, "> 0"),
                  ("max_steps", self.max_steps >= 1, ">= 1"),
                  ("sample_every", self.sample_every >= 1, ">= 1"),
                  ("iso_steps", self.iso_steps >= 1, ">= 1"),
                  ("iso_tolerance", 0 < self.iso_tolerance < 1, "in (0, 1)"),
                  ("servo", self.servo >= 0, ">= 0 (0: constant rate)"),
                  ("progress", self.progress >= 0, ">= 0 [s]"))
        for name, ok, allowed in checks:
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or not ok:
                raise ValueError(f"{name} must be {allowed}, got {v!r}")

    def as_dict(self):
        return asdict(self)


@dataclass
class Result:
    """A finished test: `curves` maps a column name to an array (one row per sample);
    `steps` loading steps, `wall_time_s`, `stop` why it ended, `extra` protocol data."""
    name: str
    curves: dict
    steps: int
    wall_time_s: float
    stop: str
    extra: dict


_ACTIVE = None   # the sampler the PyRunner calls


class _Speed:
    """The loading speed factor in [0, 1] at each sample: the start-up ramp, then (Loading.servo)
    the unbalanced-force servo; it changes by at most sample_every/ramp_steps per sample."""

    def __init__(self, load, integrator):
        from yade.wrapper import Omega
        self.O, self.load, self.integrator = Omega(), load, integrator
        self.start, self.s = self.O.iter, 0.0

    def __call__(self):
        L = self.load
        ramp = min(1.0, (self.O.iter - self.start) / L.ramp_steps)
        target = 1.0
        if L.servo > 0 and ramp >= 1:     # from rest the ratio means nothing: the servo acts after the ramp
            target = min(1.0, max(0.0, 2.0 - self.integrator.unbalanced / L.servo))
        step = L.sample_every / L.ramp_steps
        self.s = min(ramp, self.s + step, max(self.s - step, target))
        return self.s


class _Sampler:
    """Collects rows, watches the peak, prints progress, pauses O when a stop rule fires."""

    def __init__(self, name, load, measure, key, strain_key, law):
        from yade.wrapper import Omega
        self.O, self.name, self.load, self.measure, self.key, self.strain_key = Omega(), name, load, measure, key, strain_key
        self.law = law
        self.rows, self.stop, self.start = [], "", self.O.iter
        self.peak = FirstPeak(load.peak_drop, peak_skip(load))
        self.t0 = self.tlast = time.time()

    def __call__(self):
        row = self.measure()
        row["step"] = self.O.iter - self.start
        row["cracks_tensile"], row["cracks_shear"] = self.law.crackCounts()
        self.rows.append(row)
        v, eps = row[self.key], row[self.strain_key]
        if not np.isfinite(v):
            self.stop = "non-finite load"
            self.O.pause()
            return
        first = self.peak.add(v, abs(eps))        # (load, |strain|) at the peak, once confirmed
        if first is not None and v < self.load.stop_fraction * first[0]:
            self.stop = f"load below {self.load.stop_fraction:g} x peak"
        elif first is not None and abs(eps) >= self.load.post_peak_strain * first[1]:
            self.stop = f"strain {self.load.post_peak_strain:g} x the strain at the peak"
        elif abs(eps) >= self.load.max_strain:
            self.stop = f"strain limit {self.load.max_strain:g}"
        if self.load.progress and (time.time() - self.tlast >= self.load.progress or self.stop):
            self.tlast = time.time()
            rate = abs(eps) / max(time.time() - self.t0, 1e-9)
            eta = (self.load.max_strain - abs(eps)) / rate if rate > 0 else float("inf")
            print(f"[{self.name}] step {row['step']:7d}  strain {eps:.4e}  load {v / 1e6:9.3f} MPa  "
                  f"(peak {self.peak.max / 1e6:.3f})  cracks {row['cracks_tensile']} tensile, {row['cracks_shear']} shear  "
                  f"ETA <= {eta:.0f} s", flush=True)
        if self.stop:
            self.O.pause()

    def curves(self):
        return {k: np.array([r[k] for r in self.rows]) for k in self.rows[0]} if self.rows else {}


def peak_skip(load):
    """Samples at the start of a curve where no peak is sought: the velocity ramp, and at least 5.
    (Start-up wobbles pass for a peak otherwise: measured, a 0.13 MPa 'peak' of the deviator after
    200 steps of a rigid biaxial test at 30 MPa.)"""
    return max(5, int(math.ceil(load.ramp_steps / load.sample_every)))


def _run(sampler, every, max_steps):
    """Run O with `sampler` (a callable with .O and .stop) in the engine loop every `every`
    steps, until it pauses O or max_steps pass."""
    global _ACTIVE
    from yade.wrapper import PyRunner
    O = sampler.O
    runner = PyRunner(iterPeriod=int(every), command="import vgcm.protocols as _p; _p._ACTIVE()", label="vgcmSampler")
    O.engines = [e for e in O.engines if e.label != "vgcmSampler"] + [runner]
    _ACTIVE = sampler
    t0 = time.time()
    try:
        run(int(max_steps), intended_stop=lambda: bool(sampler.stop))   # the sampler pauses O when a stop rule fires
    finally:
        _ACTIVE = None
        O.engines = [e for e in O.engines if e.label != "vgcmSampler"]
    return time.time() - t0


def _specimen_faces(asm, thickness):
    """The faces of a rectangular specimen with the bottom held: y on the whole face, x at one vertex."""
    faces = Faces(asm, thickness)
    faces.prescribe(BOTTOM, "y", 0.0)
    faces.prescribe(BOTTOM, "x", 0.0, vertices=_bottom_anchor(faces))
    return faces


def _axial(faces, thickness):
    """(height, width, top reaction, bottom reaction, axial stress sigma_a [Pa], compression > 0) now."""
    h = faces.mean(TOP, "y") - faces.mean(BOTTOM, "y")
    w = faces.mean(RIGHT, "x") - faces.mean(LEFT, "x")
    ft, fb = faces.reaction(TOP), faces.reaction(BOTTOM)
    return h, w, ft, fb, 0.5 * (ft[1] - fb[1]) / (w * thickness)


def _bottom_anchor(faces):
    """The bottom vertex nearest the bottom face's middle: its x is held to remove the rigid drift."""
    pos = faces.positions(BOTTOM)
    mid = 0.5 * (pos[:, 0].min() + pos[:, 0].max())
    return [faces.vertices[BOTTOM][int(np.argmin(abs(pos[:, 0] - mid)))]]


def compression(asm, handles, material, confinement=0.0, tension=False, load=None):
    """Uniaxial (confinement 0), biaxial (confinement p > 0 [Pa]) or direct tension
    (tension=True) test of a rectangular specimen, on the scene `handles` = vgcm.build(asm, ...).

    Bottom face: y held, x held at one vertex; top face: moves at -rate (compression) or
    +rate (tension) per step.  Biaxial: the isotropic pressure p on the top and lateral faces
    is ramped over load.iso_steps and held until the axial reaction matches p, then the top
    face moves and the lateral faces keep p (re-applied on the current geometry at every
    sample).  Curves: step, eps_a, eps_l, eps_v, sigma_a (axial stress, compression > 0,
    from the mean of the top and bottom reactions over the current width), sigma_l (lateral
    pressure applied), q = sigma_a - p, cracks_tensile, cracks_shear."""
    from yade.wrapper import Omega
    load = load or Loading()
    if not (isinstance(confinement, (int, float)) and math.isfinite(confinement) and confinement >= 0):
        raise ValueError(f"confinement must be a pressure >= 0 [Pa], got {confinement!r}")
    if tension and confinement:
        raise ValueError("confinement applies to compression tests only (tension=True with confinement > 0)")
    if not set(asm.boundary["side"]) >= {BOTTOM, RIGHT, TOP, LEFT}:
        raise ValueError("compression/tension tests need a rectangular specimen (shape='rectangle')")
    O = Omega()
    t = material.thickness
    faces = _specimen_faces(asm, t)
    p = float(confinement)
    name = "tension" if tension else ("biaxial" if p > 0 else "uniaxial")
    law = handles["law"]
    iso_steps = 0
    wall_iso = 0.0
    if p > 0:   # isotropic phase: ramp, then hold until the bottom reaction matches p
        iso = _Isotropic(faces, p, t, load)
        wall_iso = _run(iso, load.sample_every, 20 * load.iso_steps)
        iso_steps = O.iter - iso.start
        if not iso.stop:
            raise RuntimeError(f"biaxial: the isotropic phase (p = {p:g} Pa) did not reach equilibrium within "
                               f"{iso_steps} steps (axial reaction {iso.sigma:g} Pa)")
    v = (1.0 if tension else -1.0) * load.rate / O.dt
    faces.set_pressure({RIGHT: p, LEFT: p} if p > 0 else {})
    faces.prescribe(TOP, "y", 0.0)
    h0 = faces.mean(TOP, "y") - faces.mean(BOTTOM, "y")
    w0 = faces.mean(RIGHT, "x") - faces.mean(LEFT, "x")

    start = O.iter
    speed = _Speed(load, handles["integrator"])

    def measure():
        s = speed()
        if s != speed_set[0]:
            faces.prescribe(TOP, "y", s * v)
            speed_set[0] = s
        if p > 0:
            faces.set_pressure({RIGHT: p, LEFT: p})   # follow the current geometry
        h, w, ft, fb, sa = _axial(faces, t)
        ea, el = (h0 - h) / h0, (w0 - w) / w0
        sl = 0.5 * (faces.applied_force(LEFT)[0] - faces.applied_force(RIGHT)[0]) / (faces.length(RIGHT) * t) if p > 0 else 0.0
        row = {"eps_a": ea, "eps_l": el, "eps_v": ea + el, "sigma_a": sa, "sigma_l": sl, "q": sa - p,
               "sigma_top": ft[1] / (w * t), "sigma_bottom": -fb[1] / (w * t)}
        row["load"] = -sa if tension else sa - p
        row["speed"], row["unbalanced"] = s, handles["integrator"].unbalanced
        return row
    speed_set = [0.0]
    sampler = _Sampler(name, load, measure, "load", "eps_a", law)
    wall = _run(sampler, load.sample_every, load.max_steps)
    sampler.stop = sampler.stop or f"step budget {load.max_steps}"
    c = sampler.curves()
    return Result(name, c, int(O.iter - sampler.start), wall + wall_iso, sampler.stop,
                  {"confinement": p, "iso_steps": iso_steps, "height0": h0, "width0": w0, "velocity": v,
                   "peak_drop": load.peak_drop, "peak_skip": peak_skip(load)})


class _Isotropic:
    """Biaxial, phase 1: pressure p ramped on the top and lateral faces over load.iso_steps,
    then held until the bottom reaction is within load.iso_tolerance of p."""

    def __init__(self, faces, p, thickness, load):
        from yade.wrapper import Omega
        self.O, self.faces, self.p, self.t, self.load = Omega(), faces, p, thickness, load
        self.start, self.stop, self.sigma = self.O.iter, "", 0.0

    def __call__(self):
        f = self.faces
        frac = min(1.0, (self.O.iter - self.start) / self.load.iso_steps)
        f.set_pressure({RIGHT: frac * self.p, TOP: frac * self.p, LEFT: frac * self.p})
        width = f.mean(RIGHT, "x") - f.mean(LEFT, "x")
        self.sigma = -f.reaction(BOTTOM)[1] / (width * self.t)
        if frac >= 1 and abs(self.sigma - self.p) <= self.load.iso_tolerance * self.p:
            self.stop = "isotropic state reached"
            self.O.pause()


def add_platens(asm, material, radius_factor=1e4):
    """Two rigid loading platens on the disc `asm` (Brazilian test, formulation §8), appended
    after the cells of the current scene: returns (top id, bottom id).

    A platen is a non-dynamic rigid VgcmCell whose generating circle has radius
    R_p = radius_factor x D: platen-cell contacts are then the model's cohesionless
    one-point (PCM) circle contacts, created as the disc flattens.  Over a contact zone of
    half-width a the platen departs from a plane by a^2/(2 R_p) (1.6e-8 m at a = 5 mm for the
    default D = 80 mm).  Each platen starts touching the outermost circle (zero overlap)."""
    from yade.wrapper import Omega, Body, State, VgcmCell
    if not radius_factor >= 100:
        raise ValueError(f"radius_factor must be >= 100 (a flat platen), got {radius_factor!r}")
    O = Omega()
    n = len(asm.cells)
    if len(O.bodies) != n:
        raise ValueError("add_platens: call it right after vgcm.build (the scene must hold the cells only)")
    c, r = asm.cells["center"], asm.cells["radius"]
    lo, hi = asm.outline.min(axis=0), asm.outline.max(axis=0)
    d = float(hi[1] - lo[1])
    rp = radius_factor * d
    half = 0.6 * float(hi[0] - lo[0])
    ids = []
    for sign, y in ((1, float((c[:, 1] + r).max())), (-1, float((c[:, 1] - r).min()))):
        b = Body()
        b.shape = VgcmCell(radius=rp, flexible=False,
                           vertices=[(-half, -sign * rp), (half, -sign * rp), (half, -sign * (rp - 0.05 * d)),
                                     (-half, -sign * (rp - 0.05 * d))][::sign])
        b.material = material
        b.state = State()
        b.state.pos = (0.5 * float(lo[0] + hi[0]), y + sign * rp, 0.0)
        b.state.mass = 1.0
        b.state.inertia = (1.0, 1.0, 1.0)
        b.state.blockedDOFs = "xyzXYZ"
        ids.append(O.bodies.append(b))
    return tuple(ids)


def brazilian(asm, handles, material, platens, load=None):
    """Brazilian test: the top platen moves down at `load.rate` per step, the bottom one is
    fixed.  P = mean of the two platen reactions; curves: step, delta (platen approach [m]),
    eps_a = delta / D, P [N], sigma_t = 2P/(pi D t) [Pa], cracks_tensile, cracks_shear."""
    from yade.wrapper import Omega
    load = load or Loading(rate=BRAZILIAN_RATE)
    O = Omega()
    top, bottom = platens
    lo, hi = asm.outline.min(axis=0), asm.outline.max(axis=0)
    dia, t = float(hi[1] - lo[1]), material.thickness
    v = load.rate / O.dt
    O.bodies[top].state.vel = (0, 0, 0)
    O.bodies[bottom].state.vel = (0, 0, 0)
    y0 = O.bodies[top].state.pos[1] - O.bodies[bottom].state.pos[1]
    speed = _Speed(load, handles["integrator"])

    def measure():
        s = speed()
        O.bodies[top].state.vel = (0, -v * s, 0)
        ft, fb = O.forces.f(top), O.forces.f(bottom)
        P = 0.5 * (ft[1] - fb[1])
        delta = y0 - (O.bodies[top].state.pos[1] - O.bodies[bottom].state.pos[1])
        return {"delta": delta, "eps_a": delta / dia, "P": P, "sigma_t": 2 * P / (math.pi * dia * t),
                "P_top": ft[1], "P_bottom": -fb[1], "speed": s, "unbalanced": handles["integrator"].unbalanced}
    sampler = _Sampler("brazilian", load, measure, "sigma_t", "eps_a", handles["law"])
    wall = _run(sampler, load.sample_every, load.max_steps)
    sampler.stop = sampler.stop or f"step budget {load.max_steps}"
    return Result("brazilian", sampler.curves(), int(O.iter - sampler.start), wall, sampler.stop,
                  {"diameter": dia, "velocity": v, "peak_drop": load.peak_drop, "peak_skip": peak_skip(load)})


def check_holds(levels, hold):
    """The strain levels as a list of floats; ValueError unless they increase from > 0 and hold >= 1."""
    try:
        levels = [float(e) for e in levels]
    except (TypeError, ValueError):
        levels = None
    if not levels or any(not (math.isfinite(e) and e > 0) for e in levels) or levels != sorted(levels):
        raise ValueError(f"levels must be increasing axial strains > 0 (e.g. levels=5.3e-3,5.4e-3), got {levels!r}")
    if not (isinstance(hold, int) and not isinstance(hold, bool) and hold >= 1):
        raise ValueError(f"hold must be a number of steps >= 1, got {hold!r}")
    return levels


def hold_tests(asm, handles, material, levels, hold, load=None):
    """Hold tests of a uniaxial compression: load at `load.rate` (after the usual velocity ramp)
    to each axial strain in `levels` (increasing), stop the top face and run `hold` steps, record
    the load before and after, then put the scene back at that strain and load on to the next.
    A hold is stable when the load keeps (1 - load.peak_drop) of its value; the quasi-static
    strength lies between the relaxed load of the highest stable level and the load of the
    lowest failed one (docs/protocols.md, "Quasi-static check").  Returns a list of dicts:
    strain, step, before, after, cracks_before, cracks_after, stable (loads in Pa)."""
    from yade.wrapper import Omega
    load = load or Loading()
    levels = check_holds(levels, hold)
    O = Omega()
    t = material.thickness
    faces = _specimen_faces(asm, t)
    faces.prescribe(TOP, "y", 0.0)
    h0 = _axial(faces, t)[0]
    v, start, out = -load.rate / O.dt, O.iter, []

    def state():
        h, _, _, _, sa = _axial(faces, t)
        return (h0 - h) / h0, sa, sum(_engines(O)["law"].crackCounts())   # engines: new ones after O.loadTmp
    for level in levels:
        while True:
            faces.prescribe(TOP, "y", min(1.0, (O.iter - start) / load.ramp_steps) * v)
            run(int(load.sample_every))
            eps, before, c0 = state()
            if eps >= level or O.iter - start >= load.max_steps:
                break
        if eps < level:
            raise RuntimeError(f"hold_tests: strain {level:g} not reached within max_steps = {load.max_steps}")
        O.saveTmp("vgcmHold")
        faces.prescribe(TOP, "y", 0.0)
        run(int(hold))
        _, after, c1 = state()
        out.append({"strain": eps, "step": O.iter - hold - start, "before": before, "after": after, "cracks_before": c0,
                    "cracks_after": c1, "stable": bool(after >= (1 - load.peak_drop) * before)})
        O.loadTmp("vgcmHold")          # YADE does not save O.forces: the reactions of rigid cells are back after a step
    handles.update(_engines(O))
    return out


def _engines(O):
    """The VGCM engines of the current scene by label (after O.loadTmp the old handles are stale)."""
    from yade.wrapper import InteractionLoop
    loop = next(e for e in O.engines if isinstance(e, InteractionLoop))
    return {"loop": loop, "law": next(f for f in loop.lawDispatcher.functors if f.label == "vgcmLaw"),
            "integrator": next(e for e in O.engines if e.label == "vgcmIntegrator")}
