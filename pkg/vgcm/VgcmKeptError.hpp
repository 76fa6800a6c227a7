// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — an engine's error message kept for vgcm.run.
//
// YADE's O.run(n, True) starts the engine thread and then waits; its wait() returns at once,
// without looking at the worker's exception, when the run has already stopped — as a run that
// fails in its first steps may have.  An engine that keeps the message of what it throws lets
// vgcm.run raise it anyway (tests/test_extremes.py::test_an_error_yade_loses_is_still_raised).
#pragma once
#include <exception>
#include <string>

namespace yade {
namespace vgcm {

	//! run f(); if it throws, keep the message in `last`, then rethrow the same exception
	template <class F> void keepingError(std::string& last, F&& f)
	{
		try {
			f();
		} catch (const std::exception& e) {
			last = e.what();
			throw;
		}
	}

} // namespace vgcm
} // namespace yade
