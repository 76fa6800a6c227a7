# SPDX-License-Identifier: GPL-2.0-or-later
"""The lab procedures of formulation §8 on a scene made by `vgcm.build`.

    scene = vgcm.build(asm, mat, model='flexible')
    r = vgcm.protocols.compression(scene)                        # uniaxial
    r = vgcm.protocols.compression(scene, confinement=10e6)      # biaxial
    r = vgcm.protocols.compression(scene, tension=True)          # direct tension
    r = vgcm.protocols.brazilian(disc_scene)                     # Brazilian (adds the platens)
    r = vgcm.protocols.compression(scene, load=Loading(control='bracket'))   # hold tests (vgcm.brackets)

Each takes a `vgcm.loading.Loading` (`load=`: rate, ramp, servo, control, stop rules;
default `Loading()`, Brazilian `Loading(rate=BRAZILIAN_RATE)`) and returns a
`Result`.  The boundary conditions are those of
`vgcm.boundary`; the macro-properties of a Result are `vgcm.macro`'s; a whole
test with its files is `vgcm.lab`.

Sign convention: compression positive for stress and strain (rock
mechanics); lateral strain is negative when the specimen widens; the
"volumetric" strain of a 2D specimen is its areal strain eps_a + eps_l."""

import math
from dataclasses import dataclass

from . import controls, macro
from .boundary import BOTTOM, LEFT, RIGHT, TOP, add_platens, specimen_faces
from .loading import BRAZILIAN_RATE, RATE, Loading, Sampler, peak_skip, run_sampled, stop_after_this_step
from .macro import brazilian_strength
from .parameters import ELASTIC_RANGE


@dataclass
class Result:
    """A finished test: `curves` maps a column name to an array (one row per sample);
    `steps` loading steps, `wall_time_s`, `stop` why it ended, `extra` protocol data.

        res.peak()           (strength, strain at it) by the first-peak rule (vgcm.macro.peak), sought where
                             the control says (an adaptive run: after its rewind); strength: the test's load
                             (uniaxial sigma_a, biaxial the deviator, tension the tensile stress, Brazilian
                             sigma_t), strains compression-positive (tension: extension-positive)
        res.moduli(lo, hi)   (E, nu): the elastic moduli, at rest where the control measured them (its
                             secants), else by regression over lo-hi of the peak load (default
                             vgcm.parameters.ELASTIC_RANGE; nu None for the Brazilian test)"""

    name: str
    curves: dict
    steps: int
    wall_time_s: float
    stop: str
    extra: dict

    def _axes(self):
        """(strain, load, lateral strain or None) of the test, in the signs of vgcm.macro."""
        c = self.curves
        if self.name == "brazilian":
            return c["eps_a"], c["sigma_t"], None
        sign = -1.0 if self.name == "tension" else 1.0
        return sign * c["eps_a"], c["load"], sign * c["eps_l"]

    def cracks(self, start=0):
        """The broken contact points at each sample from row `start` where the peak rule asks for a crack (a
        confined test, vgcm.loading.Sampler.cracked_peak); else None."""
        if not self.extra.get("cracked_peak"):
            return None
        return (self.curves["cracks_tensile"] + self.curves["cracks_shear"])[start:]

    def peak(self):
        strain, load, _ = self._axes()
        k = self.extra.get("peak_from", 0)
        skip = 0 if k else self.extra["peak_skip"]
        return macro.peak(strain[k:], load[k:], drop=self.extra["peak_drop"], skip=skip, cracks=self.cracks(k))

    def regression(self, lo=ELASTIC_RANGE[0], hi=ELASTIC_RANGE[1]):
        """(E, nu) by least squares over lo-hi of the peak load on the curves (vgcm.macro.elastic_moduli)."""
        strain, load, lateral = self._axes()
        skip, drop = self.extra["peak_skip"], self.extra["peak_drop"]
        return macro.elastic_moduli(strain, load, lateral, lo=lo, hi=hi, skip=skip, drop=drop, cracks=self.cracks())

    def moduli(self, lo=ELASTIC_RANGE[0], hi=ELASTIC_RANGE[1]):
        secants = self.extra.get("secants")
        if secants:
            return macro.secant_moduli(secants[0], secants[1], -1.0 if self.name == "tension" else 1.0)
        return self.regression(lo, hi)


def _axial_state(faces, thickness):
    """(height, width, top reaction, bottom reaction, axial stress sigma_a [Pa], compression > 0) now."""
    height = faces.mean(TOP, "y") - faces.mean(BOTTOM, "y")
    width = faces.mean(RIGHT, "x") - faces.mean(LEFT, "x")
    ft, fb = faces.reaction(TOP), faces.reaction(BOTTOM)
    return height, width, ft, fb, 0.5 * (ft[1] - fb[1]) / (width * thickness)


def compression(scene, confinement=0.0, tension=False, load=None, observers=()):
    """Uniaxial (confinement 0), biaxial (confinement p > 0 [Pa]) or direct tension
    (tension=True) test of the rectangular specimen of `scene`.

    Bottom face: y held, x held at one vertex; top face: moves at -rate (compression) or
    +rate (tension) per step.  Biaxial: the isotropic pressure p on the top and lateral faces
    is ramped over load.iso_steps and held until the axial reaction matches p, then the top
    face moves and the lateral faces keep p (re-applied on the current geometry at every
    sample).  Curves: step, eps_a, eps_l, eps_v, sigma_a (axial stress, compression > 0,
    from the mean of the top and bottom reactions over the current width), sigma_l (lateral
    pressure applied), q = sigma_a - p, cracks_tensile, cracks_shear.  observers: vgcm.loading.Observer's
    of the axial loading (vgcm.series.Series: a VTK time series)."""
    from yade.wrapper import Omega

    load = load or Loading()
    asm = scene.assembly
    if not (isinstance(confinement, (int, float)) and math.isfinite(confinement) and confinement >= 0):
        raise ValueError(f"confinement must be a pressure >= 0 [Pa], got {confinement!r}")
    if tension and confinement:
        raise ValueError("confinement applies to compression tests only (tension=True with confinement > 0)")
    if not set(asm.boundary["side"]) >= {BOTTOM, RIGHT, TOP, LEFT}:
        raise ValueError("compression/tension tests need a rectangular specimen (shape='rectangle')")
    O = Omega()
    t = scene.material.thickness
    faces = specimen_faces(scene)
    pressure = float(confinement)
    name = "tension" if tension else ("biaxial" if pressure > 0 else "uniaxial")
    iso_steps = 0
    wall_iso = 0.0
    if pressure > 0:  # isotropic phase: ramp, then hold until the bottom reaction matches p
        iso = _Isotropic(faces, pressure, t, load)
        wall_iso = run_sampled(iso, load.sample_every, 20 * load.iso_steps)
        iso_steps = O.iter - iso.start
        if not iso.stop:
            raise RuntimeError(
                f"biaxial: the isotropic phase (p = {pressure:g} Pa) did not reach equilibrium within "
                f"{iso_steps} steps (axial reaction {iso.sigma:g} Pa)"
            )
    velocity = (1.0 if tension else -1.0) * load.rate / O.dt
    faces.set_pressure({RIGHT: pressure, LEFT: pressure} if pressure > 0 else {})
    faces.prescribe(TOP, "y", 0.0)
    height0 = faces.mean(TOP, "y") - faces.mean(BOTTOM, "y")
    width0 = faces.mean(RIGHT, "x") - faces.mean(LEFT, "x")

    control = controls.make(load, scene)
    control.starting(name, scene)
    speed_set = [0.0]

    def measure():
        s = control.speed()
        if s != speed_set[0]:
            faces.prescribe(TOP, "y", s * velocity)
            speed_set[0] = s
        if pressure > 0:
            faces.set_pressure({RIGHT: pressure, LEFT: pressure})  # follow the current geometry
        height, width, ft, fb, sa = _axial_state(faces, t)
        ea, el = (height0 - height) / height0, (width0 - width) / width0
        sl = (
            0.5 * (faces.applied_force(LEFT)[0] - faces.applied_force(RIGHT)[0]) / (faces.length(RIGHT) * t)
            if pressure > 0
            else 0.0
        )
        row = {
            "eps_a": ea,
            "eps_l": el,
            "eps_v": ea + el,
            "sigma_a": sa,
            "sigma_l": sl,
            "q": sa - pressure,
            "sigma_top": ft[1] / (width * t),
            "sigma_bottom": -fb[1] / (width * t),
        }
        row["load"] = -sa if tension else sa - pressure
        row["speed"], row["unbalanced"] = s, scene.integrator.unbalanced
        return row

    def restore():  # after O.loadTmp (adaptive control): the face velocity is the snapshot's, O.forces lost
        speed_set[0] = None
        if pressure > 0:
            faces.set_pressure({RIGHT: pressure, LEFT: pressure})

    sampler = Sampler(
        name, load, measure, "load", "eps_a", scene, observers, cracked_peak=pressure > 0, loaded_start=pressure > 0
    )
    wall, steps = control.drive(sampler, restore, True)
    sampler.finish(load.max_steps)
    c = sampler.curves()
    return Result(
        name,
        c,
        int(steps),
        wall + wall_iso,
        sampler.stop,
        {
            "confinement": pressure,
            "iso_steps": iso_steps,
            "height0": height0,
            "width0": width0,
            "velocity": velocity,
            "peak_drop": load.peak_drop,
            "peak_skip": peak_skip(load),
            "cracked_peak": sampler.cracked_peak,
            **_control(load, control, RATE),
        },
    )


class _Isotropic:
    """Biaxial, phase 1: pressure p ramped on the top and lateral faces over load.iso_steps,
    then held until the bottom reaction is within load.iso_tolerance of p."""

    def __init__(self, faces, pressure, thickness, load):
        from yade.wrapper import Omega

        self.O, self.faces, self.pressure, self.t, self.load = Omega(), faces, pressure, thickness, load
        self.start, self.stop, self.sigma = self.O.iter, "", 0.0

    def __call__(self):
        f, p = self.faces, self.pressure
        frac = min(1.0, (self.O.iter - self.start) / self.load.iso_steps)
        f.set_pressure({RIGHT: frac * p, TOP: frac * p, LEFT: frac * p})
        width = f.mean(RIGHT, "x") - f.mean(LEFT, "x")
        self.sigma = -f.reaction(BOTTOM)[1] / (width * self.t)
        if frac >= 1 and abs(self.sigma - p) <= self.load.iso_tolerance * p:
            self.stop = "isotropic state reached"
            stop_after_this_step(self.O)


def brazilian(scene, load=None, observers=()):
    """Brazilian test of the disc of `scene`: the top platen moves down at `load.rate` per step, the
    bottom one is fixed (the platens of `vgcm.boundary.add_platens`, added here unless `scene.platens`
    holds them).  P = mean of the two platen reactions; curves: step, delta (platen approach [m]),
    eps_a = delta / D, P [N], sigma_t = 2P/(pi D t) [Pa], cracks_tensile, cracks_shear; observers as compression's.
    extra['cracks']: where and when each contact point broke (`crack_sites`)."""
    from yade.wrapper import Omega

    if scene.platens is None:
        add_platens(scene)
    load = load or Loading(rate=BRAZILIAN_RATE)
    O = Omega()
    top, bottom = scene.platens
    lo, hi = scene.assembly.outline.min(axis=0), scene.assembly.outline.max(axis=0)
    dia, t = float(hi[1] - lo[1]), scene.material.thickness
    velocity = load.rate / O.dt
    O.bodies[top].state.vel = (0, 0, 0)
    O.bodies[bottom].state.vel = (0, 0, 0)
    y0 = O.bodies[top].state.pos[1] - O.bodies[bottom].state.pos[1]
    control = controls.make(load, scene)
    control.starting("brazilian", scene)

    def measure():
        s = control.speed()
        O.bodies[top].state.vel = (0, -velocity * s, 0)
        ft, fb = O.forces.f(top), O.forces.f(bottom)
        P = 0.5 * (ft[1] - fb[1])
        delta = y0 - (O.bodies[top].state.pos[1] - O.bodies[bottom].state.pos[1])
        return {
            "delta": delta,
            "eps_a": delta / dia,
            "P": P,
            "sigma_t": brazilian_strength(P, dia, t),
            "P_top": ft[1],
            "P_bottom": -fb[1],
            "speed": s,
            "unbalanced": scene.integrator.unbalanced,
        }

    sampler = Sampler("brazilian", load, measure, "sigma_t", "eps_a", scene, observers)
    wall, steps = control.drive(sampler, lambda: None, False)  # measure() sets the platen's velocity at every sample
    sampler.finish(load.max_steps)
    return Result(
        "brazilian",
        sampler.curves(),
        int(steps),
        wall,
        sampler.stop,
        {
            "diameter": dia,
            "velocity": velocity,
            "peak_drop": load.peak_drop,
            "peak_skip": peak_skip(load),
            "cracks": crack_sites(scene, 0.5 * (lo + hi), 0.5 * dia, sampler.start),
            **_control(load, control, BRAZILIAN_RATE),
        },
    )


def crack_sites(scene, centre, radius, start):
    """The crack log of `scene` (Law2_VgcmGeom_VgcmPhys_CohesiveFrictional.cracks, in the order the points broke) as
    rows (step, x, y, type, platen): the step from `start` (O.iter when the loading began), the position from the
    disc's `centre` in units of its `radius`, 'tensile' or 'shear', and whether it is a platen contact's point (those
    break only with platen_law='material')."""
    platens = set(scene.platens or ())
    return [
        (
            int(c["iter"]) - start,
            (c["pos"][0] - centre[0]) / radius,
            (c["pos"][1] - centre[1]) / radius,
            c["type"],
            bool(platens & {c["id1"], c["id2"]}),
        )
        for c in scene.law.cracks
    ]


def _control(load, control, default_rate):
    """Result.extra's record of the loading control (vgcm.loading.Control): the Loading's fields, the test's
    default rate, what the control did (`control.record`), the first row where the peak is sought
    (`peak_from`) and the secant rows of E and nu, if the control gives them (`secants`)."""
    return {
        "loading": load.as_dict(),
        "default_rate": default_rate,
        "control": control.record,
        "peak_from": control.peak_from,
        "secants": control.secants,
    }
