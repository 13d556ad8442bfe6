# simd_eval: a stand-alone micro-benchmark of the rate sums of pair sphfrac with the package's SIMD
# layer, Google Highway and xsimd.  Not part of the package build or its tests:
#   cmake -S bench/simd_eval -B build-simd-eval && cmake --build build-simd-eval && build-simd-eval/simd_eval
# Highway (libhwy-dev) and xsimd (libxsimd-dev) are optional: a missing one is skipped (its rows
# are absent), the package's layer is always measured.
cmake_minimum_required(VERSION 3.16)
project(simd_eval CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(PKG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../src/USER-SPHFRAC)
find_path(HWY_INCLUDE hwy/highway.h)
find_library(HWY_LIBRARY hwy)
find_path(XSIMD_INCLUDE xsimd/xsimd.hpp)

set(libs "")
set(defs "")
if(HWY_INCLUDE AND HWY_LIBRARY)
  list(APPEND defs SIMD_EVAL_HWY)
  list(APPEND libs ${HWY_LIBRARY})
  message(STATUS "simd_eval: Highway from ${HWY_INCLUDE}")
else()
  message(STATUS "simd_eval: Highway not found (libhwy-dev): its rows are skipped")
endif()
if(XSIMD_INCLUDE)
  list(APPEND defs SIMD_EVAL_XSIMD)
  message(STATUS "simd_eval: xsimd from ${XSIMD_INCLUDE}")
else()
  message(STATUS "simd_eval: xsimd not found (libxsimd-dev): its rows are skipped")
endif()

# one object library per target: the same source, the flags of the target (x86-64 only; elsewhere
# the three units compile the default target).  Highway's static AVX2 target needs the Haswell
# set (BMI2, F16C, ...), not only AVX2 and FMA.
set(flags_baseline "")
set(flags_avx2 "")
set(flags_avx512 "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(flags_avx2 -mavx2 -mfma -mbmi -mbmi2 -mf16c -mlzcnt -mpclmul -maes -msse4.2 -mpopcnt)
  set(flags_avx512 ${flags_avx2} -mavx512f -mavx512vl -mavx512dq -mavx512bw)
endif()
set(units "")
foreach(unit baseline avx2 avx512)
  add_library(rate_${unit} OBJECT rate_units.cpp)
  target_include_directories(rate_${unit} PRIVATE ${PKG_DIR} ${HWY_INCLUDE} ${XSIMD_INCLUDE})
  target_compile_definitions(rate_${unit} PRIVATE SIMD_EVAL_UNIT=${unit} ${defs})
  target_compile_options(rate_${unit} PRIVATE ${flags_${unit}})
  list(APPEND units $<TARGET_OBJECTS:rate_${unit}>)
endforeach()
target_compile_definitions(rate_baseline PRIVATE SIMD_EVAL_WIDE=0)
target_compile_definitions(rate_avx2 PRIVATE SIMD_EVAL_WIDE=4)
target_compile_definitions(rate_avx512 PRIVATE SIMD_EVAL_WIDE=8)

add_executable(simd_eval main.cpp ${units})
target_include_directories(simd_eval PRIVATE ${PKG_DIR})
target_link_libraries(simd_eval PRIVATE ${libs})
