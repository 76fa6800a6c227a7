// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — a sum over OpenMP threads that does not depend on which thread added which term.
//
// YADE's InteractionLoop hands the contacts to the threads with a guided schedule, so the
// split of the terms between threads changes from step to step and from run to run; a sum
// of per-thread double partial sums (OpenMPAccumulator<Real>) then rounds differently each
// time.  Here each thread adds into its own 128-bit fixed-point slot, in units of 2^-80
// (8.3e-25; terms are truncated to that), so the slots and their total are exact integers:
// the same total for any order and split while |total| < 2^46 (7e13).  A term outside that
// range (a run going unstable: inf, NaN) is kept aside as a double and added to the total, so
// that it shows there as it would in a plain sum; nothing here throws (it runs inside the
// parallel loop of the law, where an exception would abort the process).
#pragma once
#include <lib/base/Math.hpp>
#include <cmath>
#include <vector>
#ifdef YADE_OPENMP
#include <omp.h>
#endif

namespace yade {

class VgcmExactSum {
public:
	static constexpr int SHIFT = 80; // the unit 2^-SHIFT (the literals 0x1p80, 0x1p-80 below)
	VgcmExactSum()
	        : slots(size_t(maxThreads()))
	{
	}
	//! add x (from any thread of the team the sum was made for)
	void add(Real x)
	{
		Slot& sl = slots[size_t(thread()) % slots.size()];
		if (std::abs(x) < LIMIT) sl.units += static_cast<__int128>(double(x) * 0x1p80); // exact scaling by 2^SHIFT
		else
			sl.odd += x; // out of range or not finite
	}
	VgcmExactSum& operator+=(Real x)
	{
		add(x);
		return *this;
	}
	//! the total (serial)
	Real get() const
	{
		__int128 s   = 0;
		Real     odd = 0;
		for (const auto& sl : slots) {
			s += sl.units;
			odd += sl.odd;
		}
		return Real(static_cast<double>(s) * 0x1p-80) + odd;
	}
	void reset()
	{
		for (auto& sl : slots)
			sl = Slot();
	}
	//! the total becomes x (after O.load)
	void set(Real x)
	{
		reset();
		add(x);
	}

private:
	static constexpr double LIMIT = 70368744177664.0; // 2^46
	struct alignas(64) Slot {                         // one cache line per thread
		__int128 units = 0;                       // the terms in range, in units of 2^-SHIFT
		Real     odd   = 0;                       // the terms out of range, or not finite
	};
	std::vector<Slot> slots;
#ifdef YADE_OPENMP
	static int maxThreads() { return omp_get_max_threads(); }
	static int thread() { return omp_get_thread_num(); }
#else
	static int maxThreads() { return 1; }
	static int thread() { return 0; }
#endif
};

} // namespace yade
