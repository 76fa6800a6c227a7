# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — included by YADE's CMake right after project(Yade) (through
# CMAKE_PROJECT_Yade_INCLUDE), so YADE's own files stay untouched.  The
# deferred call runs once YADE has defined all its targets.
set(_VGCM_INJECT_DIR "${CMAKE_CURRENT_LIST_DIR}")
cmake_language(DEFER CALL _vgcm_after_yade)
function(_vgcm_after_yade)
  if(NOT TARGET pkg_vgcm)
    message(FATAL_ERROR "vgcm: pkg/vgcm was not picked up by YADE's package scan")
  endif()
  # one plugin file changed -> one object recompiled, not a whole unity batch
  set_target_properties(pkg_vgcm PROPERTIES UNITY_BUILD OFF)
  # CGAL's exact predicates (Regular_triangulation_2) need GMP
  target_link_libraries(pkg_vgcm ${GMP_LIBRARIES} ${GMPXX_LIBRARIES})
  install(DIRECTORY "${VGCM_PY_DIR}/vgcm" DESTINATION "${YADE_PY_PATH}"
          PATTERN "__pycache__" EXCLUDE)
  install(FILES "${_VGCM_INJECT_DIR}/yade_vgcm_alias.py" DESTINATION "${YADE_PY_PATH}/yade" RENAME vgcm.py)
endfunction()
