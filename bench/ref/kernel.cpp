// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — flat-array reference kernel of one flexible VGCM2D step (brittle law), to measure the YADE cost.
//
//   g++ -O3 -fopenmp bench/ref/kernel.cpp -o /tmp/vgcm_ref_kernel
//   OMP_NUM_THREADS=1 /tmp/vgcm_ref_kernel FILE STEPS [BLOCKS]
//
// (the flags YADE compiles the plugin with: -O3 and the compiler's default instruction set).
//
// FILE is written by bench/ref/export_flat.py (layout documented there).  The kernel runs STEPS steps
// as a warm-up on a copy of the state, restores the exported state, then times BLOCKS (default 5)
// blocks of STEPS steps and writes the node positions after those BLOCKS x STEPS steps to FILE.out
// (raw float64, x0 y0 x1 y1 ...), the step's diagnostics to FILE.diag (text) and the triangle stresses
// to FILE.stress (raw float64, sxx syy sxy per triangle).  With BLOCKS = 1 the output can be compared
// with YADE after STEPS steps (bench/ref/check.py, tests/test_ref_kernel.py).
//
// The arithmetic is the plugin's own: the kernel includes its math headers (pkg/vgcm/VgcmContactFrame,
// VgcmPointLaw, VgcmCst, VgcmCellStep, VgcmGuard; VgcmMath gives them YADE's number types without YADE)
// and differs from the YADE step only in data layout: flat arrays indexed by node, triangle, contact and
// point, instead of bodies, states, shapes and interactions.  One step, in the order of the YADE engines
// (ForceResetter; the collider finds no new contact; InteractionLoop; VgcmIntegrator): per contact the
// law's update of the geometry and the point law (VgcmLaw.cpp), then per cell the force gather, the
// inner mesh and the node update (VgcmCellStep.cpp), then the serial sums and the stability guard
// (VgcmIntegrator.cpp, VgcmGuard.cpp).  The masses are the exported ones, as YADE keeps them between
// two contact creations.
//
// The kernel computes what the YADE step computes every step, not only the motion: the diagnostics of
// the stability guard and the unbalanced force (energies, |F| and the spring energy per point, free
// node forces, stresses, finite checks, the energy blow-up test).  -DVGCM_REF_BARE collects none of
// them (what the shared functions compute for them and the compiler cannot drop remains): the
// difference is what those diagnostics cost on flat arrays.
//
// The plugin is compiled for the default x86-64 instruction set, which has no fused multiply-add, and
// so is the kernel: then it reproduces YADE's numbers bit for bit.  An instruction set with FMA
// (-march=native on most hosts) is refused, because GCC fuses some a*b+c even with -ffp-contract=off
// (through its vectorizer), and switching contraction off in the source (#pragma GCC optimize) slows
// the kernel down (docs/studies/implementation-choices.md).  -DVGCM_REF_FMA accepts it: the
// kernel then equals YADE to round-off only, which the damping's sign(v) amplifies.
#if (defined(__FMA__) || defined(__FMA4__) || defined(__AVX512F__)) && !defined(VGCM_REF_FMA)
#error "build the reference kernel without FMA, as the plugin is (g++ -O3 -fopenmp, no -march=native), or define VGCM_REF_FMA"
#endif
#define VGCM_STANDALONE
#include "../../pkg/vgcm/VgcmCellStep.hpp"
#include "../../pkg/vgcm/VgcmContactFrame.hpp"
#include "../../pkg/vgcm/VgcmCst.hpp"
#include "../../pkg/vgcm/VgcmGuard.hpp"
#include "../../pkg/vgcm/VgcmPointLaw.hpp"
#include <algorithm>
#include <chrono>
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
using yade::Real;
using yade::Vector2r;
using yade::Vector3r;
namespace vgcm = yade::vgcm;
using Vd       = std::vector<double>;
using Vi       = std::vector<int32_t>;
using V2s      = std::vector<Vector2r>;

struct Scene {
	int64_t                   C = 0, N = 0, T = 0, K = 0, P = 0, L = 0;
	double                    E = 0, nu = 0, th = 0, alpha = 0, dt = 0;
	long                      blowupWindow = 0; // the guard's settings (VgcmIntegrator's)
	double                    blowupFactor = 0;
	long                      iter         = 0; // O.iter of the step
	Vi                        nodeOff, triOff;  // cells
	Vd                        R;
	V2s                       centerOffset;
	V2s                       x, v, fext; // nodes
	Vd                        m;
	Vi                        blocked;
	Vi                        tn; // triangles: 3 global nodes each
	std::vector<vgcm::CstRef> ref;
	Vi                        ids, triNodes, ptOff, flags; // contacts
	Vd                        dv, eta, mu, sigmaT, tau;
	Vd                        off, kn, parea, fn, fs, gap; // points
	Vi                        broken;
	Vi                        ccOff, cc; // per-cell contact lists
	// work arrays, rebuilt every step
	V2s                   F;              // per point: the force on B (F22)
	std::vector<Vector3r> NA, NB;         // per point: the shape functions in A's and in B's triangle (F13)
	V2s                   f;              // per node: the total undamped force (F6)
	Vi                    alive;          // per contact: 0 once a cohesionless contact has ended
	Vi                    nonFiniteForce; // per contact: its force was not finite
	// what the YADE step also computes every step, for its stability guard and unbalanced force (not with
	// -DVGCM_REF_BARE)
	std::vector<Vector3r>         stress;                                                                 // per triangle (sxx, syy, sxy), rotated frame
	std::vector<vgcm::CellReport> report;                                                                 // per cell
	double                        kinetic = 0, elastic = 0, springs = 0, dampingWork = 0, unbalanced = 0; // as VgcmIntegrator's
	vgcm::EnergyGuard             guard;
};

template <class V> void readArr(FILE* f, V& v, int64_t n)
{
	v.resize(size_t(n));
	if (n && std::fread(v.data(), sizeof(v[0]), size_t(n), f) != size_t(n)) throw std::runtime_error("file too short");
}

// two arrays of n coordinates x[], y[] as n points
void readPoints(FILE* f, V2s& p, int64_t n)
{
	Vd x, y;
	readArr(f, x, n);
	readArr(f, y, n);
	p.resize(size_t(n));
	for (size_t i = 0; i < p.size(); i++)
		p[i] = Vector2r(x[i], y[i]);
}

Scene load(const char* path)
{
	FILE* f = std::fopen(path, "rb");
	if (!f) throw std::runtime_error(std::string("cannot open ") + path);
	char    magic[8];
	int64_t cnt[8];
	double  par[8];
	if (std::fread(magic, 1, 8, f) != 8 || std::memcmp(magic, "VGCMREF2", 8) || std::fread(cnt, 8, 8, f) != 8 || std::fread(par, 8, 8, f) != 8)
		throw std::runtime_error("not a VGCMREF2 file (export it again with bench/ref/export_flat.py)");
	Scene s;
	s.C = cnt[0], s.N = cnt[1], s.T = cnt[2], s.K = cnt[3], s.P = cnt[4], s.L = cnt[5], s.blowupWindow = long(cnt[6]), s.iter = long(cnt[7]);
	s.E = par[0], s.nu = par[1], s.th = par[2], s.alpha = par[3], s.dt = par[4], s.blowupFactor = par[7];
	readArr(f, s.nodeOff, s.C + 1);
	readArr(f, s.triOff, s.C + 1);
	readArr(f, s.R, s.C);
	readPoints(f, s.centerOffset, s.C);
	readPoints(f, s.x, s.N);
	readPoints(f, s.v, s.N);
	readArr(f, s.m, s.N);
	readPoints(f, s.fext, s.N);
	V2s refNodes;
	readPoints(f, refNodes, s.N);
	readArr(f, s.blocked, s.N);
	readArr(f, s.tn, 3 * s.T);
	readArr(f, s.ids, 2 * s.K);
	readArr(f, s.triNodes, 6 * s.K);
	readArr(f, s.ptOff, s.K + 1);
	readArr(f, s.flags, s.K);
	for (Vd* a : { &s.dv, &s.eta, &s.mu, &s.sigmaT, &s.tau })
		readArr(f, *a, s.K);
	for (Vd* a : { &s.off, &s.kn, &s.parea, &s.fn, &s.fs, &s.gap })
		readArr(f, *a, s.P);
	readArr(f, s.broken, s.P);
	readArr(f, s.ccOff, s.C + 1);
	readArr(f, s.cc, s.L);
	char extra;
	if (std::fread(&extra, 1, 1, f) != 0) throw std::runtime_error("trailing bytes: layout mismatch");
	std::fclose(f);
	if (s.nodeOff[s.C] != s.N || s.triOff[s.C] != s.T || s.ptOff[s.K] != s.P || s.ccOff[s.C] != s.L) throw std::runtime_error("inconsistent counts");
	s.ref.resize(size_t(s.T)); // as VgcmCell::triangleRefs, from the reference nodes
	for (int64_t t = 0; t < s.T; t++)
		s.ref[t] = vgcm::cstReference(refNodes[s.tn[3 * t]], refNodes[s.tn[3 * t + 1]], refNodes[s.tn[3 * t + 2]]);
	s.F.assign(s.P, Vector2r::Zero());
	s.NA.assign(s.P, Vector3r::Zero());
	s.NB.assign(s.P, Vector3r::Zero());
	s.f.assign(s.N, Vector2r::Zero());
	s.alive.assign(s.K, 1);
	s.nonFiniteForce.assign(s.K, 0);
	s.stress.assign(s.T, Vector3r::Zero());
	s.report.assign(s.C, vgcm::CellReport());
	return s;
}

// circle centre of cell c: its inner node (the last one) + centerOffset
inline Vector2r circleCenter(const Scene& s, int c) { return s.x[s.nodeOff[c + 1] - 1] + s.centerOffset[c]; }

// the law for contact k (VgcmLaw.cpp): geometry update, relative displacement, point law, point force;
// returns the number of points that broke (cracks, reported only)
int contactStep(Scene& s, int64_t k)
{
	if (!s.alive[k]) return 0;
	const int                a = s.ids[2 * k], b = s.ids[2 * k + 1];
	const int32_t *          nA = &s.triNodes[6 * k], *nB = nA + 3;
	const vgcm::ContactFrame fr = vgcm::contactFrame(circleCenter(s, a), s.R[a], circleCenter(s, b), s.R[b]); // (F7, F8)
	if (!(s.flags[k] & 3) && fr.overlap < 0) { // a cohesionless circle contact ends (YADE resets it); a bonded one stays
		s.alive[k] = 0;
		for (int j = s.ptOff[k]; j < s.ptOff[k + 1]; j++)
			s.F[j] = Vector2r::Zero();
		return 0;
	}
	const Vector2r            x0 = fr.refPoint(s.dv[k]); // (F9)
	const vgcm::TriangleShape tA(s.x[nA[0]], s.x[nA[1]], s.x[nA[2]]), tB(s.x[nB[0]], s.x[nB[1]], s.x[nB[2]]);
	const bool                cohesive = s.flags[k] & 2;
	int                       cracks   = 0;
	for (int j = s.ptOff[k]; j < s.ptOff[k + 1]; j++) {
		const Vector2r X  = fr.point(x0, s.off[j]); // (F10)
		s.NA[j]           = tA.at(X);               // (F13)
		s.NB[j]           = tB.at(X);
		const Vector2r vr = vgcm::interpolate(s.NB[j], s.v[nB[0]], s.v[nB[1]], s.v[nB[2]])
		        - vgcm::interpolate(s.NA[j], s.v[nA[0]], s.v[nA[1]], s.v[nA[2]]); // (F12)
		const Vector2r   dx = vr * s.dt;
		vgcm::PointState st;
		st.fn        = s.fn[j];
		st.fs        = s.fs[j];
		st.broken    = s.broken[j] != 0;
		st.gap       = s.gap[j];
		const auto r = vgcm::pointStep(
		        st,
		        vgcm::brittleParams(s.kn[j], s.parea[j], s.eta[k], s.mu[k], s.sigmaT[k], s.tau[k], cohesive),
		        dx.dot(fr.normal),
		        dx.dot(fr.tangent)); // (F14-F21, F29, F30)
		s.fn[j]     = st.fn;
		s.fs[j]     = st.fs;
		s.broken[j] = st.broken;
		s.gap[j]    = st.gap;
		cracks += r.crack != vgcm::NO_CRACK;
		s.F[j] = vgcm::pointForce(fr.normal, fr.tangent, st.fn, st.fs); // (F22) force on B
#ifndef VGCM_REF_BARE
		if (!std::isfinite(s.F[j][0] + s.F[j][1])) s.nonFiniteForce[k] = 1;
#endif
	}
	return cracks;
}

// the step of flexible cell c (VgcmIntegrator::stepFlexibleCell): (F6) F = F_ext + F_contact (F23, F24) +
// F_internal, then (F1, F3, F4) every node
void cellStep(Scene& s, int64_t c)
{
#ifndef VGCM_REF_BARE
	vgcm::CellReport& report = s.report[c];
#else
	vgcm::CellReport report; // collected, not kept
#endif
	report       = vgcm::CellReport();
	const int n0 = s.nodeOff[c], n1 = s.nodeOff[c + 1];
	for (int i = n0; i < n1; i++)
		s.f[i] = s.fext[i];
	for (int e = s.ccOff[c]; e < s.ccOff[c + 1]; e++) { // contacts in Body::intrs order
		const int k = s.cc[e] >> 1;
		if (!s.alive[k]) continue;
		const bool                   isA  = s.cc[e] & 1;
		const int32_t*               tri  = &s.triNodes[6 * k + (isA ? 0 : 3)];
		const int                    n[3] = { tri[0], tri[1], tri[2] };
		const std::vector<Vector3r>& N    = isA ? s.NA : s.NB;
		for (int j = s.ptOff[k]; j < s.ptOff[k + 1]; j++)
			vgcm::spreadPointForce(s.f, n, N[j].data(), vgcm::sideForce(s.F[j], isA));
#ifndef VGCM_REF_BARE
		if (isA) { // |F| and the spring energy, once per contact, in the cell's order (ContactSide::addSums)
			const Real ie = vgcm::invEta(s.eta[k]);
			for (int j = s.ptOff[k]; j < s.ptOff[k + 1]; j++) {
				report.contactForce += s.F[j].norm();
				report.contactSprings += vgcm::springEnergy(s.fn[j], s.fs[j], s.kn[j], ie);
			}
		}
#endif
	}
	for (int t = s.triOff[c]; t < s.triOff[c + 1]; t++) { // (F6, §6) co-rotational CST internal forces
		const int32_t* n = &s.tn[3 * t];
		const auto     r = vgcm::cstForces(s.x[n[0]], s.x[n[1]], s.x[n[2]], s.ref[t], s.E, s.nu, s.th, s.f[n[0]], s.f[n[1]], s.f[n[2]]);
#ifndef VGCM_REF_BARE
		s.stress[t] = r.stress;
#endif
		report.elastic += r.energy;
	}
	for (int i = n0; i < n1; i++)
		vgcm::stepNode(i - n0, s.x[i], s.v[i], s.f[i], s.m[i], s.blocked[i], s.alpha, s.dt, report);
}

double tContacts = 0, tCells = 0; // accumulated phase times [ms]

long step(Scene& s)
{
	using clk         = std::chrono::steady_clock;
	const auto t0     = clk::now();
	long       cracks = 0;
	// InteractionLoop: geometry then law per contact, from the positions/velocities of the last step
#pragma omp parallel for schedule(static) reduction(+ : cracks)
	for (int64_t k = 0; k < s.K; k++)
		cracks += contactStep(s, k);
	const auto t1 = clk::now();
	// VgcmIntegrator: per cell, its nodes only (no write conflicts)
#pragma omp parallel for schedule(static)
	for (int64_t c = 0; c < s.C; c++)
		cellStep(s, c);
#ifndef VGCM_REF_BARE
	// serial sums (the same for any thread count), the unbalanced force and the stability guard, in
	// VgcmIntegrator's order: a state non-finite before the step, a contact force, a state after it, the energy
	double kin = 0, el = 0, damp = 0, free = 0, contact = 0, springs = 0, halfStepKin = 0;
	for (int64_t c = 0; c < s.C; c++) {
		const vgcm::CellReport& r = s.report[c];
		kin += r.kinetic, el += r.elastic, damp += r.dampingWork, free += r.freeForce, contact += r.contactForce, springs += r.contactSprings;
	}
	s.kinetic = kin, s.elastic = el, s.springs = springs, s.dampingWork += damp;
	s.unbalanced = contact > 0 ? free / contact : 0;
	for (int64_t c = 0; c < s.C; c++)
		if (s.report[c].nonFiniteBefore != -2) throw std::runtime_error("non-finite node at the start of iteration " + std::to_string(s.iter));
	for (int64_t k = 0; k < s.K; k++)
		if (s.nonFiniteForce[k]) throw std::runtime_error("non-finite contact force at iteration " + std::to_string(s.iter));
	for (int64_t c = 0; c < s.C; c++)
		if (s.report[c].nonFiniteAfter != -2) throw std::runtime_error("non-finite node at iteration " + std::to_string(s.iter));
	for (int64_t c = 0; c < s.C; c++)
		halfStepKin += s.report[c].halfStepKinetic;
	Real old;
	if (s.blowupWindow > 0 && s.guard.grew(s.iter, halfStepKin + el + springs, s.blowupWindow, s.blowupFactor, old))
		throw std::runtime_error("energy blow-up at iteration " + std::to_string(s.iter));
#endif
	s.iter++;
	const auto t2 = clk::now();
	tContacts += std::chrono::duration<double, std::milli>(t1 - t0).count();
	tCells += std::chrono::duration<double, std::milli>(t2 - t1).count();
	return cracks;
}

void writeRaw(const std::string& path, const double* data, size_t n)
{
	FILE* f = std::fopen(path.c_str(), "wb");
	if (!f || std::fwrite(data, sizeof(double), n, f) != n) throw std::runtime_error("cannot write " + path);
	std::fclose(f);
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
		for (int i = 0; i < steps; i++)
			step(s);
		s         = s0;
		tContacts = tCells = 0;
		std::vector<double> ms;
		long                cracks = 0;
		for (int b = 0; b < blocks; b++) {
			const auto t0 = std::chrono::steady_clock::now();
			for (int i = 0; i < steps; i++)
				cracks += step(s);
			const auto t1 = std::chrono::steady_clock::now();
			ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count() / steps);
		}
		std::vector<double> sorted = ms;
		std::sort(sorted.begin(), sorted.end());
		const size_t h   = sorted.size() / 2;
		const double med = sorted.size() % 2 ? sorted[h] : 0.5 * (sorted[h - 1] + sorted[h]);
		std::printf(
		        "ref-kernel: threads %d cells %lld nodes %lld contacts %lld  median %.3f ms/step (min %.3f .. max %.3f)\n",
		        threads,
		        (long long)s.C,
		        (long long)s.N,
		        (long long)s.K,
		        med,
		        sorted.front(),
		        sorted.back());
		std::printf(
		        "ref-kernel: split: contacts (Ig2 + Law2) %.3f ms/step, cells (gather + CST + integration) %.3f ms/step\n",
		        tContacts / (double(steps) * blocks),
		        tCells / (double(steps) * blocks));
		long dead = 0;
		for (int v : s.alive)
			dead += !v;
		if (cracks || dead) std::printf("ref-kernel: %ld points broke, %ld circle contacts ended\n", cracks, dead);
		Vd xy;
		for (const Vector2r& p : s.x)
			xy.insert(xy.end(), { p[0], p[1] });
		writeRaw(std::string(argv[1]) + ".out", xy.data(), xy.size());
#ifndef VGCM_REF_BARE
		// the step's diagnostics after the last step, as VgcmIntegrator's attributes (kinetic, elastic,
		// unbalanced; the law's spring energy; the damping work of the timed steps) and the triangle stresses
		FILE* d = std::fopen((std::string(argv[1]) + ".diag").c_str(), "w");
		if (!d) throw std::runtime_error("cannot write " + std::string(argv[1]) + ".diag");
		std::fprintf(
		        d,
		        "kinetic %.17g\nelastic %.17g\nsprings %.17g\nunbalanced %.17g\ndampingWork %.17g\n",
		        s.kinetic,
		        s.elastic,
		        s.springs,
		        s.unbalanced,
		        s.dampingWork);
		std::fclose(d);
		Vd st;
		for (const Vector3r& p : s.stress)
			st.insert(st.end(), { p[0], p[1], p[2] });
		writeRaw(std::string(argv[1]) + ".stress", st.data(), st.size());
#endif
	} catch (const std::exception& e) {
		std::fprintf(stderr, "ref-kernel: %s\n", e.what());
		return 1;
	}
	return 0;
}
