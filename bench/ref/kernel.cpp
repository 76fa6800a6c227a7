// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — flat-array reference kernel of one flexible VGCM2D step (brittle law), to measure the YADE cost.
//
//   g++ -O3 -march=native -fopenmp bench/ref/kernel.cpp -o /tmp/vgcm_ref_kernel
//   OMP_NUM_THREADS=1 /tmp/vgcm_ref_kernel FILE STEPS [BLOCKS]
//
// FILE is written by bench/ref/export_flat.py (layout documented there).  The kernel runs STEPS steps
// as a warm-up on a copy of the state, restores the exported state, then times BLOCKS (default 5)
// blocks of STEPS steps and writes the node positions after those BLOCKS x STEPS steps to FILE.out
// (raw float64, x0 y0 x1 y1 ...), the step's diagnostics to FILE.diag (text) and the triangle stresses
// to FILE.stress (raw float64, sxx syy sxy per triangle).  With BLOCKS = 1 the output can be compared
// with YADE after STEPS steps (bench/ref/check.py, tests/test_ref_kernel.py).
//
// The kernel computes what the YADE step computes every step, not only the motion: the quantities of
// VgcmIntegrator's stability guard and unbalanced force (per point |F| and the spring energy, per node
// the kinetic energies, damping work and free force, per triangle the energy and the stress, finite
// checks, the energy blow-up test; tests/test_ref_kernel.py finds the same numbers as YADE's).
// -DVGCM_REF_BARE leaves them out (the motion alone): the difference is what those diagnostics cost
// on flat arrays (docs/performance.md).
//
// One step, in the order of the YADE engines (ForceResetter, collider skipped: no new contacts,
// InteractionLoop, VgcmIntegrator): pkg/vgcm/VgcmContact.cpp (Ig2) and VgcmLaw.cpp + VgcmPointLaw.hpp
// (Law2) per contact, then VgcmIntegrator.cpp per cell: gather contact forces, VgcmCst.hpp cstForces,
// damped centred differences.  The arithmetic is written operation by operation as Eigen evaluates the
// YADE expressions (pkg_vgcm is built without FMA), and floating-point contraction is switched off here
// so that -march=native does not fuse a*b+c: the kernel reproduces YADE's numbers bit for bit.
// -DVGCM_REF_FMA allows contraction (then equal to YADE to round-off only, and the damping's sign(v)
// amplifies round-off: ~5e-4 of the displacement after 200 steps); -DVGCM_REF_TRIG takes the CST rotation
// through atan2/cos/sin as VgcmCst.hpp did before a8b3529, instead of cos = (F00+F11)/h, sin = (F10-F01)/h.
#ifndef VGCM_REF_FMA
#pragma GCC optimize("fp-contract=off")
#endif
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {
using Vd = std::vector<double>;
using Vi = std::vector<int32_t>;

struct Scene {
	int64_t C = 0, N = 0, T = 0, K = 0, P = 0, L = 0;
	double  E = 0, nu = 0, th = 0, alpha = 0, dt = 0, massSafety = 1;
	bool    massScaling = true;
	Vi      nodeOff, triOff;                     // cells
	Vd      R, cox, coy;
	Vd      x, y, vx, vy, m, fex, fey;           // nodes
	Vi      blocked;
	Vi      tn;                                  // triangles
	Vd      invDm, area;
	Vi      ids, triNodes, ptOff, flags;         // contacts
	Vd      dv, eta, mu, sigT, tau;
	Vd      off, kn, parea, fn, fs, gap;         // points
	Vi      broken;
	Vi      ccOff, cc;                           // per-cell contact lists
	// work arrays, rebuilt every step
	Vd      Fx, Fy, NA, NB;                      // per point: force on B (F22), shape functions (F13)
	Vd      fx, fy;                              // per node: total undamped force (F6)
	Vi      alive;                               // per contact: 0 once a cohesionless contact has ended
	// what the YADE step also computes every step, for its stability guard and unbalanced force (not with
	// -DVGCM_REF_BARE): per triangle the stress, per cell the energies, damping work, free force, finite checks
	Vd      stress;                              // per triangle (sxx, syy, sxy), rotated frame
	Vd      ek, ep, ee, wd, fu, fc, es;          // per cell (fc, es: |F| and spring energy of its contacts as body 1)
	Vi      bad;                                 // per cell: -2 finite, else the first node that is not
	double  kinetic = 0, elastic = 0, springs = 0, dampingWork = 0, unbalanced = 0; // as VgcmIntegrator's
	Vd      energyHistory = Vd(8, -1);               // the guard's last 8 mechanical energies (blowupWindow 8)
	long    iter = 0;
};

template <class V> void readArr(FILE* f, V& v, int64_t n)
{
	v.resize(size_t(n));
	if (n && std::fread(v.data(), sizeof(v[0]), size_t(n), f) != size_t(n)) throw std::runtime_error("file too short");
}

Scene load(const char* path)
{
	FILE* f = std::fopen(path, "rb");
	if (!f) throw std::runtime_error(std::string("cannot open ") + path);
	char    magic[8];
	int64_t cnt[8];
	double  par[8];
	if (std::fread(magic, 1, 8, f) != 8 || std::memcmp(magic, "VGCMREF1", 8) || std::fread(cnt, 8, 8, f) != 8 || std::fread(par, 8, 8, f) != 8)
		throw std::runtime_error("not a VGCMREF1 file");
	Scene s;
	s.C = cnt[0], s.N = cnt[1], s.T = cnt[2], s.K = cnt[3], s.P = cnt[4], s.L = cnt[5];
	s.E = par[0], s.nu = par[1], s.th = par[2], s.alpha = par[3], s.dt = par[4], s.massSafety = par[5], s.massScaling = par[6] != 0;
	readArr(f, s.nodeOff, s.C + 1); readArr(f, s.triOff, s.C + 1); readArr(f, s.R, s.C); readArr(f, s.cox, s.C); readArr(f, s.coy, s.C);
	readArr(f, s.x, s.N); readArr(f, s.y, s.N); readArr(f, s.vx, s.N); readArr(f, s.vy, s.N); readArr(f, s.m, s.N);
	readArr(f, s.fex, s.N); readArr(f, s.fey, s.N); readArr(f, s.blocked, s.N);
	readArr(f, s.tn, 3 * s.T); readArr(f, s.invDm, 4 * s.T); readArr(f, s.area, s.T);
	readArr(f, s.ids, 2 * s.K); readArr(f, s.triNodes, 6 * s.K); readArr(f, s.ptOff, s.K + 1); readArr(f, s.flags, s.K);
	readArr(f, s.dv, s.K); readArr(f, s.eta, s.K); readArr(f, s.mu, s.K); readArr(f, s.sigT, s.K); readArr(f, s.tau, s.K);
	readArr(f, s.off, s.P); readArr(f, s.kn, s.P); readArr(f, s.parea, s.P); readArr(f, s.fn, s.P); readArr(f, s.fs, s.P);
	readArr(f, s.gap, s.P); readArr(f, s.broken, s.P); readArr(f, s.ccOff, s.C + 1); readArr(f, s.cc, s.L);
	char extra;
	if (std::fread(&extra, 1, 1, f) != 0) throw std::runtime_error("trailing bytes: layout mismatch");
	std::fclose(f);
	if (s.nodeOff[s.C] != s.N || s.triOff[s.C] != s.T || s.ptOff[s.K] != s.P || s.ccOff[s.C] != s.L) throw std::runtime_error("inconsistent counts");
	s.Fx.assign(s.P, 0); s.Fy.assign(s.P, 0); s.NA.assign(3 * s.P, 0); s.NB.assign(3 * s.P, 0);
	s.fx.assign(s.N, 0); s.fy.assign(s.N, 0); s.alive.assign(s.K, 1);
	s.stress.assign(3 * s.T, 0);
	for (Vd* v : { &s.ek, &s.ep, &s.ee, &s.wd, &s.fu, &s.fc, &s.es }) v->assign(s.C, 0);
	s.bad.assign(s.C, -2);
	return s;
}

// signed area of (p, q, r), as vgcm::TriangleShape
inline double area3(double px, double py, double qx, double qy, double rx, double ry)
{
	return 0.5 * ((qx - px) * (ry - py) - (qy - py) * (rx - px));
}

// a contact triangle: corner coordinates and the inverse of its signed area (the same for all the points it holds)
struct Tri {
	double ax, ay, bx, by, cx, cy, invA;
	Tri(const Scene& s, const int32_t* n)
	        : ax(s.x[n[0]]), ay(s.y[n[0]]), bx(s.x[n[1]]), by(s.y[n[1]]), cx(s.x[n[2]]), cy(s.y[n[2]]), invA(1 / area3(ax, ay, bx, by, cx, cy))
	{
	}
	// (F13) shape functions of (X, Y), with the [fix] N_k = Area(i,j,x)/Area(i,j,k)
	void shape(double X, double Y, double* N) const
	{
		N[0] = area3(bx, by, cx, cy, X, Y) * invA;
		N[1] = area3(cx, cy, ax, ay, X, Y) * invA;
		N[2] = area3(ax, ay, bx, by, X, Y) * invA;
	}
};

// Ig2 + Law2 for contact k; returns the number of points that broke (cracks, reported only)
int contactStep(Scene& s, int64_t k)
{
	if (!s.alive[k]) return 0;
	const int     a = s.ids[2 * k], b = s.ids[2 * k + 1];
	const int32_t *nA = &s.triNodes[6 * k], *nB = nA + 3;
	const int     ia = s.nodeOff[a + 1] - 1, ib = s.nodeOff[b + 1] - 1; // inner nodes
	const double  xax = s.x[ia] + s.cox[a], xay = s.y[ia] + s.coy[a];  // circle centres (§1)
	const double  xbx = s.x[ib] + s.cox[b], xby = s.y[ib] + s.coy[b];
	const double  ddx = xbx - xax, ddy = xby - xay;
	const double  d = std::sqrt(ddx * ddx + ddy * ddy);
	const double  nx = ddx / d, ny = ddy / d;                           // (F7) normal
	const double  un = s.R[a] + s.R[b] - d;                             // (F8) reference overlap
	const double  tx = -ny, ty = nx;
	if (!(s.flags[k] & 1) && un < 0) {                                  // a circle contact ends (YADE erases it)
		s.alive[k] = 0;
		for (int j = s.ptOff[k]; j < s.ptOff[k + 1]; j++) s.Fx[j] = s.Fy[j] = 0;
		return 0;
	}
	const double sr = s.R[a] - 0.5 * un - s.dv[k];
	const double rx = xax + sr * nx, ry = xay + sr * ny;                // (F9) reference point
	const bool   coh = s.flags[k] & 2;
	const double eta = s.eta[k], mu = s.mu[k], dt = s.dt;
	const double invEta = eta > 0 ? 1 / eta : 0.0;
	int          cracks = 0;
	(void)invEta;
	const Tri    tA(s, nA), tB(s, nB);
	for (int j = s.ptOff[k]; j < s.ptOff[k + 1]; j++) {
		const double X = rx + s.off[j] * tx, Y = ry + s.off[j] * ty;    // (F10) local point
		double*      NA = &s.NA[3 * j];
		double*      NB = &s.NB[3 * j];
		tA.shape(X, Y, NA);                                             // (F13)
		tB.shape(X, Y, NB);
		// (F12) relative velocity from the nodal velocities: B minus A
		const double vbx = NB[0] * s.vx[nB[0]] + NB[1] * s.vx[nB[1]] + NB[2] * s.vx[nB[2]];
		const double vby = NB[0] * s.vy[nB[0]] + NB[1] * s.vy[nB[1]] + NB[2] * s.vy[nB[2]];
		const double vax = NA[0] * s.vx[nA[0]] + NA[1] * s.vx[nA[1]] + NA[2] * s.vx[nA[2]];
		const double vay = NA[0] * s.vy[nA[0]] + NA[1] * s.vy[nA[1]] + NA[2] * s.vy[nA[2]];
		const double dxx = (vbx - vax) * dt, dxy = (vby - vay) * dt;
		const double dxn = dxx * nx + dxy * ny, dxs = dxx * tx + dxy * ty; // (F14, F15)
		const double kn = s.kn[j], ks = eta * kn;                        // (F27, F28)
		const double fnMax = coh ? s.sigT[k] * s.parea[j] : 0;          // (F29)
		const double cMax  = coh ? s.tau[k] * s.parea[j] : 0;           // (F30)
		const double fnTrial = s.fn[j] - kn * dxn;                      // (F17, F20)
		double       fsTrial = s.fs[j] - ks * dxs;                      // (F18, F19, F21)
		bool         done = false;
		if (!s.broken[j]) { // brittle Mohr-Coulomb with tension cut-off
			bool fail = -fnTrial > fnMax;                                // (F29) tension cut-off
			if (!fail) fail = std::abs(fsTrial) > std::max(0.0, cMax + mu * fnTrial); // (F30) Mohr-Coulomb
			if (!fail) {
				s.fn[j] = fnTrial;
				s.fs[j] = fsTrial;
				done    = true;
			} else {
				s.broken[j] = 1;
				cracks++;
			}
		}
		if (!done) { // broken: no tension, pure friction, gap tracking (F16)
			const double U = fnTrial / kn - s.gap[j];
			s.fn[j]        = kn * std::max(0.0, U);
			s.gap[j]       = std::max(0.0, -U);
			const double fsMax = mu * s.fn[j];
			if (std::abs(fsTrial) > fsMax) fsTrial = std::copysign(fsMax, fsTrial);
			s.fs[j] = fsTrial;
		}
		s.Fx[j] = s.fn[j] * nx + s.fs[j] * tx;                          // (F22) force on B
		s.Fy[j] = s.fn[j] * ny + s.fs[j] * ty;
#ifndef VGCM_REF_BARE
		if (!std::isfinite(s.Fx[j] + s.Fy[j])) throw std::runtime_error("non-finite contact force");
#endif
	}
	return cracks;
}

// §6 co-rotational CST: internal forces of triangle t added to fx, fy (VgcmCst.hpp cstForces); returns its energy
inline double cst(Scene& s, int64_t t, double cE)
{
	const int32_t* n = &s.tn[3 * t];
	const double*  iv = &s.invDm[4 * t];
	const double   d00 = s.x[n[1]] - s.x[n[0]], d10 = s.y[n[1]] - s.y[n[0]];
	const double   d01 = s.x[n[2]] - s.x[n[0]], d11 = s.y[n[2]] - s.y[n[0]];
	const double   F00 = d00 * iv[0] + d01 * iv[2], F01 = d00 * iv[1] + d01 * iv[3]; // F = ds invDm
	const double   F10 = d10 * iv[0] + d11 * iv[2], F11 = d10 * iv[1] + d11 * iv[3];
#ifndef VGCM_REF_TRIG // polar rotation R of F = R U: (cos, sin) along (F00 + F11, F10 - F01)
	double       c = F00 + F11, sn = F10 - F01;
	const double h = std::sqrt(c * c + sn * sn);
	if (h > 0) c /= h, sn /= h;
	else c = 1, sn = 0;
#else // before a8b3529: through the angle
	const double ang = std::atan2(F10 - F01, F00 + F11);
	const double c = std::cos(ang), sn = std::sin(ang);
#endif
	const double U00 = c * F00 + sn * F10, U01 = c * F01 + sn * F11;                 // U = R^T F
	const double U10 = -sn * F00 + c * F10, U11 = -sn * F01 + c * F11;
	const double e0 = U00 - 1, e1 = U11 - 1, e2 = U01 + U10;                          // strain, rotated frame
	const double s0 = cE * (e0 + s.nu * e1), s1 = cE * (s.nu * e0 + e1), s2 = cE * 0.5 * (1 - s.nu) * e2; // plane stress
	const double kk = -s.th * s.area[t];                                              // P = (-t A R) sigma
	const double R00 = kk * c, R01 = kk * -sn, R10 = kk * sn, R11 = kk * c;
	const double P00 = R00 * s0 + R01 * s2, P01 = R00 * s2 + R01 * s1;
	const double P10 = R10 * s0 + R11 * s2, P11 = R10 * s2 + R11 * s1;
	const double g[3][2] = { { -(iv[0] + iv[2]), -(iv[1] + iv[3]) }, { iv[0], iv[1] }, { iv[2], iv[3] } };
	for (int i = 0; i < 3; i++) { // f_i += P grad N_i
		s.fx[n[i]] += P00 * g[i][0] + P01 * g[i][1];
		s.fy[n[i]] += P10 * g[i][0] + P11 * g[i][1];
	}
#ifndef VGCM_REF_BARE
	s.stress[3 * t] = s0, s.stress[3 * t + 1] = s1, s.stress[3 * t + 2] = s2;
	return 0.5 * s.th * s.area[t] * (s0 * e0 + s1 * e1 + s2 * e2);
#else
	return 0;
#endif
}

// (F3) local non-viscous damping, v: the velocity predicted at the current time; (F1) centred difference
// returns the damping work
inline double stepVelocity(double& v, double f, double m, double alpha, double dt)
{
	const double vp = v + 0.5 * dt * f / m;
	const double fd = vp == 0 ? 0.0 : -alpha * std::abs(f) * (vp > 0 ? 1 : -1);
	const double v0 = v;
	v += (f + fd) / m * dt;
	return fd * 0.5 * (v0 + v) * dt;
}

// VgcmIntegrator for cell c: (F6) F = F_ext + F_contact (F23, F24) + F_internal, then (F1, F3)
void cellStep(Scene& s, int64_t c, double cE)
{
	const int n0 = s.nodeOff[c], n1 = s.nodeOff[c + 1];
	double    fc = 0, es = 0; // |F| and spring energy of the contacts whose body 1 this cell is
	for (int i = n0; i < n1; i++) s.fx[i] = s.fex[i], s.fy[i] = s.fey[i];
	for (int e = s.ccOff[c]; e < s.ccOff[c + 1]; e++) { // contacts in Body::intrs order
		const int k = s.cc[e] >> 1;
		if (!s.alive[k]) continue;
		const bool     isA = s.cc[e] & 1;
		const int32_t* n   = &s.triNodes[6 * k + (isA ? 0 : 3)];
		const double*  N   = isA ? s.NA.data() : s.NB.data();
		for (int j = s.ptOff[k]; j < s.ptOff[k + 1]; j++) {
			const double Fx = isA ? -s.Fx[j] : s.Fx[j], Fy = isA ? -s.Fy[j] : s.Fy[j]; // (F23) A: -N F, (F24) B: +N F
			for (int a = 0; a < 3; a++) {
				s.fx[n[a]] += N[3 * j + a] * Fx;
				s.fy[n[a]] += N[3 * j + a] * Fy;
			}
		}
#ifndef VGCM_REF_BARE
		if (isA) { // |F| and the spring energy, once per contact, in the cell's order (as VgcmIntegrator)
			const double invEta = s.eta[k] > 0 ? 1 / s.eta[k] : 0.0;
			for (int j = s.ptOff[k]; j < s.ptOff[k + 1]; j++) {
				fc += std::sqrt(s.Fx[j] * s.Fx[j] + s.Fy[j] * s.Fy[j]);
				es += 0.5 * (s.fn[j] * s.fn[j] + s.fs[j] * s.fs[j] * invEta) / s.kn[j];
			}
		}
#endif
	}
	double ee = 0, ek = 0, ep = 0, wd = 0, fu = 0;
	for (int t = s.triOff[c]; t < s.triOff[c + 1]; t++) ee += cst(s, t, cE);
	const double alpha = s.alpha, dt = s.dt;
	int          bad   = -2;
	for (int i = n0; i < n1; i++) {
		const double vx0 = s.vx[i], vy0 = s.vy[i];
		double       ffx = 0, ffy = 0;
		if (!(s.blocked[i] & 1)) wd += stepVelocity(s.vx[i], s.fx[i], s.m[i], alpha, dt), ffx = s.fx[i];
		if (!(s.blocked[i] & 2)) wd += stepVelocity(s.vy[i], s.fy[i], s.m[i], alpha, dt), ffy = s.fy[i];
		s.x[i] += s.vx[i] * dt;
		s.y[i] += s.vy[i] * dt;
#ifndef VGCM_REF_BARE
		fu += std::sqrt(ffx * ffx + ffy * ffy);
		ek += 0.5 * s.m[i] * (vx0 * s.vx[i] + vy0 * s.vy[i]);
		ep += 0.5 * s.m[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
		if (!std::isfinite(s.x[i] + s.y[i] + s.vx[i] + s.vy[i]) && bad == -2) bad = i - n0;
#else
		(void)vx0, (void)vy0, (void)ffx, (void)ffy;
#endif
	}
#ifndef VGCM_REF_BARE
	s.ee[c] = ee, s.ek[c] = ek, s.ep[c] = ep, s.wd[c] = wd, s.fu[c] = fu, s.bad[c] = bad, s.fc[c] = fc, s.es[c] = es;
#else
	(void)ee, (void)ek, (void)ep, (void)wd, (void)fu, (void)bad, (void)fc, (void)es;
#endif
}

double tContacts = 0, tCells = 0; // accumulated phase times [ms]

long step(Scene& s)
{
	using clk   = std::chrono::steady_clock;
	const auto t0 = clk::now();
	long   cracks = 0;
	// InteractionLoop: geometry then law per contact, from the positions/velocities of the last step
#pragma omp parallel for schedule(static) reduction(+ : cracks)
	for (int64_t k = 0; k < s.K; k++) cracks += contactStep(s, k);
	// node masses: as exported (VgcmIntegrator refreshes them only when contacts are created)
	const auto   t1 = clk::now();
	const double cE = s.E / (1 - s.nu * s.nu);
	// VgcmIntegrator: per cell, its nodes only (no write conflicts)
#pragma omp parallel for schedule(static)
	for (int64_t c = 0; c < s.C; c++) cellStep(s, c, cE);
#ifndef VGCM_REF_BARE
	// serial sums (the same for any thread count), the unbalanced force and the energy blow-up guard
	double kin = 0, ekin = 0, el = 0, damp = 0, fr = 0, fsum = 0, esum = 0; // ekin: the guard's 1/2 m |v|^2
	for (int64_t c = 0; c < s.C; c++) {
		kin += s.ek[c], ekin += s.ep[c], el += s.ee[c], damp += s.wd[c], fr += s.fu[c], fsum += s.fc[c], esum += s.es[c];
		if (s.bad[c] != -2) throw std::runtime_error("non-finite node");
	}
	s.kinetic = kin, s.elastic = el, s.springs = esum, s.dampingWork += damp;
	s.unbalanced = fsum > 0 ? fr / fsum : 0;
	const long   it    = s.iter++;
	const double total = ekin + el + esum, quart = std::pow(1e4, 0.25);
	bool         grows = true;
	double       next  = total;
	for (int q = 1; q <= 4 && grows; q++) {
		const double prev = s.energyHistory[size_t((it + 8 - 2 * q) % 8)];
		grows             = prev > 0 && next > quart * prev;
		next              = prev;
	}
	s.energyHistory[size_t(it % 8)] = total;
	if (grows) throw std::runtime_error("energy blow-up");
#endif
	const auto t2 = clk::now();
	tContacts += std::chrono::duration<double, std::milli>(t1 - t0).count();
	tCells += std::chrono::duration<double, std::milli>(t2 - t1).count();
	return cracks;
}
} // namespace

int main(int argc, char** argv)
{
	if (argc < 3) {
		std::fprintf(stderr, "usage: %s FILE STEPS [BLOCKS]\n", argv[0]);
		return 2;
	}
	try {
		Scene     s      = load(argv[1]);
		const int steps  = std::atoi(argv[2]);
		const int blocks = argc > 3 ? std::atoi(argv[3]) : 5;
		if (steps < 1 || blocks < 1) throw std::invalid_argument("STEPS and BLOCKS must be >= 1");
		int threads = 1;
#ifdef _OPENMP
		threads = omp_get_max_threads();
#endif
		const Scene s0 = s; // warm-up on a copy of the state, then back to the exported one
		for (int i = 0; i < steps; i++) step(s);
		s = s0;
		tContacts = tCells = 0;
		std::vector<double> ms;
		long                cracks = 0;
		for (int b = 0; b < blocks; b++) {
			const auto t0 = std::chrono::steady_clock::now();
			for (int i = 0; i < steps; i++) cracks += step(s);
			const auto t1 = std::chrono::steady_clock::now();
			ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count() / steps);
		}
		std::vector<double> sorted = ms;
		std::sort(sorted.begin(), sorted.end());
		const size_t h   = sorted.size() / 2;
		const double med = sorted.size() % 2 ? sorted[h] : 0.5 * (sorted[h - 1] + sorted[h]);
		std::printf("ref-kernel: threads %d cells %lld nodes %lld contacts %lld  median %.3f ms/step (min %.3f .. max %.3f)\n", threads,
		            (long long)s.C, (long long)s.N, (long long)s.K, med, sorted.front(), sorted.back());
		std::printf("ref-kernel: split: contacts (Ig2 + Law2) %.3f ms/step, cells (gather + CST + integration) %.3f ms/step\n",
		            tContacts / (double(steps) * blocks), tCells / (double(steps) * blocks));
		long dead = 0;
		for (int v : s.alive) dead += !v;
		if (cracks || dead) std::printf("ref-kernel: %ld points broke, %ld circle contacts ended\n", cracks, dead);
		const std::string out = std::string(argv[1]) + ".out";
		FILE*             f   = std::fopen(out.c_str(), "wb");
		if (!f) throw std::runtime_error("cannot write " + out);
		for (int64_t i = 0; i < s.N; i++) {
			const double p[2] = { s.x[i], s.y[i] };
			std::fwrite(p, sizeof(double), 2, f);
		}
		std::fclose(f);
#ifndef VGCM_REF_BARE
		// the step's diagnostics after the last step, as VgcmIntegrator's attributes (kinetic, elastic,
		// unbalanced; the law's spring energy; the damping work of the timed steps) and the triangle stresses
		FILE* d = std::fopen((std::string(argv[1]) + ".diag").c_str(), "w");
		if (!d) throw std::runtime_error("cannot write " + std::string(argv[1]) + ".diag");
		std::fprintf(d, "kinetic %.17g\nelastic %.17g\nsprings %.17g\nunbalanced %.17g\ndampingWork %.17g\n", s.kinetic, s.elastic,
		             s.springs, s.unbalanced, s.dampingWork);
		std::fclose(d);
		FILE* st = std::fopen((std::string(argv[1]) + ".stress").c_str(), "wb");
		if (!st || std::fwrite(s.stress.data(), sizeof(double), s.stress.size(), st) != s.stress.size())
			throw std::runtime_error("cannot write " + std::string(argv[1]) + ".stress");
		std::fclose(st);
#endif
	} catch (const std::exception& e) {
		std::fprintf(stderr, "ref-kernel: %s\n", e.what());
		return 1;
	}
	return 0;
}
