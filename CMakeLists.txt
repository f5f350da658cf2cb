cmake_minimum_required(VERSION 3.22)
project(pgaccs VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PGACCS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PGACCS_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(PGACCS_BUILD_PYTHON "Build the Python bindings (pybind11, Debian's /usr/bin/python3)" ON)
option(PGACCS_BUILD_FUZZ "Build the libFuzzer targets (clang; the `fuzz` preset)" OFF)
# Debian's interpreter, which has numpy and matplotlib; not whatever python3 is first on PATH.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the bindings")

find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(pagmo REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(xsimd REQUIRED)    # the batch engine's SIMD lanes (header-only, in /usr/include: its target would pull in xtl)
find_package(TBB REQUIRED)      # the parallel loops (sweeps, optimiser batches)  # SHA-256 of the inputs a result names

# Warnings are errors for our code only; third-party headers come in as SYSTEM.
# Link-time optimisation lets the small per-block functions inline into the step loop (it halves
# the cost of a step). Only the step loop's sources get it: LTO over the JSON, pagmo and pybind11
# code would double the build time for nothing.
option(PGACCS_LTO "Link-time optimisation of the step loop in Release builds" ON)
# Debian's toml++ is a shared library built without sanitizers or coverage: the fuzz and
# sanitizer presets compile its parser from its headers instead, so that both reach it.
option(PGACCS_TOML_HEADER_ONLY "Compile toml++ from its headers (instrumented with the rest)" OFF)
include(CheckIPOSupported)
check_ipo_supported(RESULT PGACCS_IPO_SUPPORTED OUTPUT PGACCS_IPO_MESSAGE)
set(PGACCS_USE_LTO OFF)
if(PGACCS_LTO AND PGACCS_IPO_SUPPORTED AND CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(PGACCS_USE_LTO ON)
endif()

# -Wno-restrict: GCC 12 reports false positives inside libstdc++ string code at -O3 (GCC bug 105329).
set(PGACCS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND PGACCS_WARNINGS -Wno-restrict)
endif()

file(GLOB_RECURSE PGACCS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pgaccs_core STATIC ${PGACCS_SOURCES})
if(PGACCS_USE_LTO)
  file(GLOB_RECURSE PGACCS_HOT_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/src/plant/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/energy/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/src/ctrl/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/sense/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/src/scenario/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/src/opt/igpso.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/opt/search_space.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/src/opt/pulse_glide_problem.cpp)
  set_source_files_properties(${PGACCS_HOT_SOURCES} TARGET_DIRECTORY pgaccs_core PROPERTIES COMPILE_OPTIONS "-flto=auto;-fno-fat-lto-objects")
  # Whatever links the core runs the LTO step over those objects.
  target_link_options(pgaccs_core INTERFACE -flto=auto)
endif()
# The batch engine's lanes: one translation unit per instruction set, chosen at run time
# (sim/batch_simulator.h). No FMA contraction on any path, so that every path, and the
# single-car step built for baseline x86-64, give the same bits. Not in the LTO set: code built
# for AVX must not be merged into code that runs on any x86-64.
# (-Wno-maybe-uninitialized: GCC 12 warns inside its own AVX-512 gather intrinsics.)
set(PGACCS_KERNEL_WARNINGS "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(PGACCS_KERNEL_WARNINGS "-Wno-maybe-uninitialized")
endif()
function(pgaccs_lane_kernel isa)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/sim/batch_kernel_${isa}.cpp TARGET_DIRECTORY pgaccs_core
                              PROPERTIES COMPILE_OPTIONS "${ARGN};-ffp-contract=off;${PGACCS_KERNEL_WARNINGS}")
endfunction()
pgaccs_lane_kernel(avx512 -mavx512f -mavx512cd -mavx512dq -mavx512bw)
pgaccs_lane_kernel(avx2 -mavx2)
pgaccs_lane_kernel(sse2)
configure_file(include/pgaccs/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/pgaccs/version.h @ONLY)
target_include_directories(pgaccs_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
                                              $<INSTALL_INTERFACE:include>)
target_compile_options(pgaccs_core PRIVATE ${PGACCS_WARNINGS})
# The core is also linked into shared objects (the Python extension): without this its functions
# would be interposable there and stop inlining into the step loop (a step costs 20 % more).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(pgaccs_core PRIVATE -fno-semantic-interposition)
endif()
target_link_libraries(pgaccs_core PUBLIC fmt::fmt nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
                                  PRIVATE Threads::Threads OpenSSL::Crypto TBB::tbb)
if(PGACCS_TOML_HEADER_ONLY)
  get_target_property(PGACCS_TOML_INCLUDE tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(pgaccs_core PRIVATE ${PGACCS_TOML_INCLUDE})
  target_compile_definitions(pgaccs_core PRIVATE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(pgaccs_core PRIVATE tomlplusplus::tomlplusplus)
endif()
target_compile_definitions(pgaccs_core PRIVATE PGACCS_BUILD_MODULE_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# pagmo2's algorithms, loaded on first use (include/pgaccs/opt/pagmo_module.h).
add_library(pgaccs_pagmo MODULE modules/pagmo/pagmo_algorithms.cpp)
target_include_directories(pgaccs_pagmo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_compile_options(pgaccs_pagmo PRIVATE ${PGACCS_WARNINGS})
target_link_libraries(pgaccs_pagmo PRIVATE Pagmo::pagmo)
# pagmo's algorithms hold Eigen vectors that the module's inline code (copies, destructors) and
# libpagmo's compiled code both allocate and free: they must agree on Eigen's allocator. libpagmo
# is built without sanitizers, where Eigen takes glibc's malloc as aligned; under AddressSanitizer
# Eigen would switch to its own offset allocator in the module only, and free what libpagmo
# allocated (or the reverse) with the other rule.
target_compile_definitions(pgaccs_pagmo PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
add_dependencies(pgaccs_core pgaccs_pagmo)
set_target_properties(pgaccs_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Where the build tree keeps what an install puts under its prefix (io/paths.h).
include(GNUInstallDirs)
set(PGACCS_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "Debian python3's site directory, under the prefix")
target_compile_definitions(pgaccs_core
  PUBLIC $<BUILD_INTERFACE:PGACCS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}">
  PRIVATE PGACCS_BUILD_PYTHON_DIR="${CMAKE_CURRENT_BINARY_DIR}/python"
          PGACCS_PYTHON_INSTALL_SUBDIR="${PGACCS_PYTHON_INSTALL_DIR}")
set_target_properties(pgaccs_core PROPERTIES EXPORT_NAME core)
add_library(pgaccs::core ALIAS pgaccs_core)

file(GLOB PGACCS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(pgaccs ${PGACCS_CLI_SOURCES})
target_compile_options(pgaccs PRIVATE ${PGACCS_WARNINGS})
target_link_libraries(pgaccs PRIVATE pgaccs_core CLI11::CLI11 nlohmann_json::nlohmann_json)

if(PGACCS_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(PGACCS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PGACCS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(PGACCS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install (docs/install.md): the CLI, the core library and headers with a CMake package
# (find_package(pgaccs) -> pgaccs::core), the pagmo module, the data, and the Python package
# into Debian python's site directory under the prefix. Everything is found relative to the
# prefix, so an install works with the source tree gone.
include(CMakePackageConfigHelpers)
install(TARGETS pgaccs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS pgaccs_core EXPORT pgaccsTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS pgaccs_pagmo LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/pgaccs)
install(DIRECTORY include/pgaccs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/pgaccs/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pgaccs)
install(EXPORT pgaccsTargets NAMESPACE pgaccs:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pgaccs)
configure_package_config_file(cmake/pgaccsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/pgaccsConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pgaccs)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pgaccsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pgaccsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/pgaccsConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pgaccs)
install(DIRECTORY vehicles scenarios experiments data docs DESTINATION ${CMAKE_INSTALL_DATADIR}/pgaccs)
install(FILES LICENSE CITATION.cff README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/pgaccs)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/pgaccs-data-root "pgaccs ${PROJECT_VERSION}: the data of an install\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pgaccs-data-root DESTINATION ${CMAKE_INSTALL_DATADIR}/pgaccs)
if(PGACCS_BUILD_PYTHON)
  install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python/pgaccs DESTINATION ${PGACCS_PYTHON_INSTALL_DIR}
          PATTERN "__pycache__" EXCLUDE)
endif()
