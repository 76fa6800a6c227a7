# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — superbuild: YADE 2025.2.0 from Debian's source archive, with the
# project's pkg/vgcm/ compiled in as a YADE package and py/vgcm installed next
# to YADE's Python modules.
#
#   cmake -S . -B build && cmake --build build      ->  build/bin/yade
#
# Options:
#   -DYADE_SOURCE_DIR=/path/to/yade   use your own YADE checkout (non-Debian
#                                     route); pkg/vgcm is linked into its pkg/.
#   -DVGCM_CACHE_DIR=...              where the tarball, the unpacked source and
#                                     YADE's build tree are kept across clones
#                                     (default $XDG_CACHE_HOME/vgcm or ~/.cache/vgcm).
#   -DVGCM_JOBS=N                     parallel compile jobs (default: all cores).
cmake_minimum_required(VERSION 3.19)
project(vgcm VERSION 0.1.0 LANGUAGES NONE)

set(VGCM_YADE_VERSION 2025.2.0)
set(VGCM_YADE_SHA256 42702372251bf5e8f07a364bdf30533a1318947e4db90435b1f89293dc029156)

if(DEFINED ENV{XDG_CACHE_HOME})
  set(_cache_default "$ENV{XDG_CACHE_HOME}/vgcm")
else()
  set(_cache_default "$ENV{HOME}/.cache/vgcm")
endif()
set(VGCM_CACHE_DIR "${_cache_default}" CACHE PATH "build cache kept outside the repository")
set(YADE_SOURCE_DIR "" CACHE PATH "YADE source tree to use instead of Debian's ${VGCM_YADE_VERSION}")
cmake_host_system_information(RESULT _ncores QUERY NUMBER_OF_LOGICAL_CORES)
set(VGCM_JOBS "${_ncores}" CACHE STRING "parallel compile jobs")

# The trimmed YADE: OpenMP, CGAL, logger on; GUI, VTK, MPI, FEM, PFV, LBM,
# potential, levelSet, openfoam, image off (polyhedra stays: preprocessing/dem
# links against it when CGAL is on).  Unity batches make the cold build ~2.5x
# faster; pkg_vgcm itself is compiled file by file (see cmake/yade-inject.cmake).
set(VGCM_YADE_OPTIONS
  -DCMAKE_BUILD_TYPE=Release
  -DDISABLE_ALL=ON -DENABLE_OPENMP=ON -DENABLE_CGAL=ON -DENABLE_LOGGER=ON
  -DDISABLE_PKGS=openfoam,image
  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=18
  -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# the build tree is keyed by version + options, not by clone, so clones share it
string(SHA1 _cfg "${VGCM_YADE_VERSION};${YADE_SOURCE_DIR};${VGCM_YADE_OPTIONS}")
string(SUBSTRING "${_cfg}" 0 10 _cfg)
list(APPEND VGCM_YADE_OPTIONS
  -DCMAKE_PROJECT_Yade_INCLUDE=${CMAKE_SOURCE_DIR}/cmake/yade-inject.cmake
  -DVGCM_PY_DIR=${CMAKE_SOURCE_DIR}/py)

if(YADE_SOURCE_DIR)
  set(_yade_src "${YADE_SOURCE_DIR}")
  set(_yade_bin "${CMAKE_BINARY_DIR}/yade-build")
else()
  set(_yade_src "${VGCM_CACHE_DIR}/yade-${VGCM_YADE_VERSION}/src")
  set(_yade_bin "${VGCM_CACHE_DIR}/yade-${VGCM_YADE_VERSION}/build-${_cfg}")
  execute_process(
    COMMAND ${CMAKE_SOURCE_DIR}/tools/fetch-yade.sh ${VGCM_YADE_VERSION} ${VGCM_YADE_SHA256}
            ${VGCM_CACHE_DIR}/download ${_yade_src}
    RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "could not obtain YADE ${VGCM_YADE_VERSION} source (see above)")
  endif()
endif()
# a changed or new patch to YADE (tools/patches, applied by tools/fetch-yade.sh) re-runs this configure step
file(GLOB _vgcm_patches CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tools/patches/*.patch")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_vgcm_patches} "${CMAKE_SOURCE_DIR}/tools/fetch-yade.sh")
if(NOT EXISTS "${_yade_src}/core/Omega.hpp")
  message(FATAL_ERROR "YADE_SOURCE_DIR=${_yade_src} is not a YADE source tree (no core/Omega.hpp)")
endif()

set(VGCM_PREFIX "${CMAKE_BINARY_DIR}/prefix")
add_custom_target(yade ALL
  COMMAND ${CMAKE_SOURCE_DIR}/tools/build-yade.sh
          "${_yade_src}" "${_yade_bin}" "${VGCM_PREFIX}" "${CMAKE_SOURCE_DIR}"
          "${CMAKE_BINARY_DIR}" "${VGCM_JOBS}" ${VGCM_YADE_OPTIONS}
  USES_TERMINAL
  COMMENT "YADE ${VGCM_YADE_VERSION} + vgcm -> ${CMAKE_BINARY_DIR}/bin/yade")
