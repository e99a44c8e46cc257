# ICEDEM - discrete-element glacial ice for LAMMPS (GPL-2.0-or-later)
#
# Builds the LAMMPS plugin icedemplugin.so from src/ICEDEM.
#   Default: the LAMMPS of the active Python environment (PyPI lammps[mpi]).
#   Other LAMMPS installs with the PLUGIN package:
#     cmake -S . -B build -DLAMMPS_DIR=/path/to/lib/cmake/LAMMPS
cmake_minimum_required(VERSION 3.20)
project(icedem VERSION 0.3.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ICEDEM_BUILD_TESTS "Build the C++ unit tests of the force kernel (needs GoogleTest)" OFF)
option(ICEDEM_BUILD_PLUGIN "Build the LAMMPS plugin" ON)

find_package(Python3 COMPONENTS Interpreter)

# --- Eigen: Debian libeigen3-dev or PyPI cmeel-eigen --------------------------
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Eigen3_FOUND AND Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import cmeel, sys; print(cmeel.__path__[0] + '.prefix')"
    OUTPUT_VARIABLE _cmeel_prefix OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_paths()['purelib'] + '/cmeel.prefix')"
    OUTPUT_VARIABLE _cmeel_prefix2 OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  find_package(Eigen3 3.3 NO_MODULE PATHS ${_cmeel_prefix} ${_cmeel_prefix2} PATH_SUFFIXES share/eigen3/cmake)
endif()
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "Eigen3 not found: pip install cmeel-eigen or apt-get install libeigen3-dev")
endif()

add_library(icedem_kernel INTERFACE)
target_include_directories(icedem_kernel INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src/ICEDEM)
target_link_libraries(icedem_kernel INTERFACE Eigen3::Eigen)
# no contraction of a*b+c into FMA: the SIMD block kernel (bond icedem/beam,
# built also for AVX2/AVX-512) and the scalar law then give bit-identical
# results whichever lane or code path a beam takes, so 1 and N ranks agree
# to the last bit; sqrt without errno so that it vectorises
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(icedem_kernel INTERFACE -ffp-contract=off -fno-math-errno)
endif()

if(ICEDEM_BUILD_PLUGIN)
  # --- LAMMPS: from LAMMPS_DIR (any install with the PLUGIN package), else the
  # lammps Python package.  The wheel's CMake files compute their prefix one
  # folder too high (targets point to site-packages/lmp), so for the wheel we
  # take only the version from them and the headers from the package folder.
  if(LAMMPS_DIR)
    find_package(LAMMPS REQUIRED)
    get_target_property(_lmp_inc LAMMPS::lammps INTERFACE_INCLUDE_DIRECTORIES)
    get_target_property(_lmp_defs LAMMPS::lammps INTERFACE_COMPILE_DEFINITIONS)
  else()
    if(NOT Python3_Interpreter_FOUND)
      message(FATAL_ERROR "No Python found to locate the lammps package; set LAMMPS_DIR")
    endif()
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import importlib.util, os; s = importlib.util.find_spec('lammps'); print(os.path.dirname(s.origin))"
      OUTPUT_VARIABLE _lmp_pkg OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT EXISTS "${_lmp_pkg}/cmake/LAMMPS/LAMMPSConfigVersion.cmake")
      message(FATAL_ERROR "The Python package lammps (pip install 'lammps[mpi]') was not found by ${Python3_EXECUTABLE}; or set LAMMPS_DIR to another LAMMPS install")
    endif()
    set(PACKAGE_FIND_VERSION 0)
    include("${_lmp_pkg}/cmake/LAMMPS/LAMMPSConfigVersion.cmake")
    set(LAMMPS_VERSION "${PACKAGE_VERSION}")
    set(LAMMPS_DIR "${_lmp_pkg}")
    set(_lmp_inc "${_lmp_pkg}/include")
    set(_lmp_defs LAMMPS_SMALLBIG)
    # the wheel's MPI (PyPI mpich) lives in the environment's bin/
    get_filename_component(_env_bin "${Python3_EXECUTABLE}" DIRECTORY)
    if(NOT MPI_CXX_COMPILER AND EXISTS "${_env_bin}/mpicxx")
      set(MPI_CXX_COMPILER "${_env_bin}/mpicxx" CACHE FILEPATH "MPI C++ wrapper")
    endif()
  endif()
  find_package(MPI REQUIRED COMPONENTS CXX)

  # plugin version string = the host's lmp->version, e.g. "22 Jul 2025"
  set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
  string(REGEX MATCH "^([0-9]+)\\.([0-9]+)\\.([0-9]+)" _v "${LAMMPS_VERSION}")
  math(EXPR _mi "${CMAKE_MATCH_2} - 1")
  list(GET _months ${_mi} _mon)
  set(ICEDEM_LAMMPS_VERSION "${CMAKE_MATCH_3} ${_mon} ${CMAKE_MATCH_1}")
  message(STATUS "ICEDEM: building against LAMMPS ${LAMMPS_VERSION} (\"${ICEDEM_LAMMPS_VERSION}\") from ${LAMMPS_DIR}")

  file(GLOB ICEDEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ICEDEM/*.cpp)
  add_library(icedemplugin MODULE ${ICEDEM_SOURCES})
  set_target_properties(icedemplugin PROPERTIES PREFIX "" SUFFIX ".so")
  # headers only: symbols of LAMMPS and MPI resolve from the host at dlopen
  foreach(_d IN LISTS _lmp_inc)
    target_include_directories(icedemplugin PRIVATE ${_d} ${_d}/lammps)
  endforeach()
  target_include_directories(icedemplugin PRIVATE ${MPI_CXX_INCLUDE_DIRS})
  target_compile_definitions(icedemplugin PRIVATE ${_lmp_defs} LAMMPS_SMALLBIG
    ICEDEM_LAMMPS_VERSION="${ICEDEM_LAMMPS_VERSION}" ICEDEM_VERSION="${PROJECT_VERSION}")
  target_link_libraries(icedemplugin PRIVATE icedem_kernel)
  target_compile_options(icedemplugin PRIVATE -Wall -Wextra -Wno-unused-parameter)
  # bond icedem/beam's block kernel in AVX-512/AVX2/baseline versions chosen
  # at load time (GCC on x86-64); OFF: one version for the compiler's target
  option(ICEDEM_SIMD_CLONES "Build the beam block kernel for several x86-64 SIMD levels" ON)
  if(NOT ICEDEM_SIMD_CLONES)
    target_compile_definitions(icedemplugin PRIVATE ICEDEM_NO_CLONES)
  endif()
  # test-only environment switches (tests/python: rank-disagreement repair,
  # creep energy cache); never in an installed plugin
  option(ICEDEM_TEST_KNOBS "Build the plugin with the test-only environment switches" OFF)
  if(ICEDEM_TEST_KNOBS)
    target_compile_definitions(icedemplugin PRIVATE ICEDEM_TEST_KNOBS)
  endif()

  if(SKBUILD)
    install(TARGETS icedemplugin LIBRARY DESTINATION icedem/lib)
  else()
    include(GNUInstallDirs)
    install(TARGETS icedemplugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/lammps/plugins)
  endif()
endif()

if(ICEDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(test_kernel tests/cpp/test_kernel.cpp)
  target_link_libraries(test_kernel PRIVATE icedem_kernel GTest::gtest GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(test_kernel)
endif()
