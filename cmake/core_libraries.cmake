# The ROS-free layers: embedded_stereo_core (algorithms) and embedded_stereo_backends (the
# backend interface and the CPU backend). Shared by the catkin build and the core-only build.

# Every .cpp under src/core/ (by concept: matching/, confidence/, evaluation/, ...), except the
# SIMD kernels, compiled once per instruction set (baseline; on x86-64 also AVX2) and chosen at
# run time from the CPU's features; the build never targets the build machine's own CPU.
# (An AVX-512BW build through OpenCV's intrinsics measured slower than AVX2, so there is none.)
file(GLOB_RECURSE CORE_SOURCES ${PROJECT_SOURCE_DIR}/src/core/*.cpp)
list(FILTER CORE_SOURCES EXCLUDE REGEX "/simd/")
set(CORE_SIMD_SOURCES ${PROJECT_SOURCE_DIR}/src/core/simd/sad_kernel_baseline.cpp)
set(CORE_SIMD_DEFINITIONS "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(AVX2_KERNEL ${PROJECT_SOURCE_DIR}/src/core/simd/sad_kernel_avx2.cpp)
  list(APPEND CORE_SIMD_SOURCES ${AVX2_KERNEL})
  # Only this translation unit is compiled for AVX2; its intrinsics live in OpenCV's
  # cv::hal_AVX2 namespace so nothing clashes with the baseline build.
  set_source_files_properties(${AVX2_KERNEL} PROPERTIES COMPILE_FLAGS
    "-mavx2 -mfma -mpopcnt -msse4.2 -DCV_CPU_DISPATCH_MODE=AVX2 -DCV_AVX2=1 -DCV_AVX=1 -DCV_SSE4_1=1 -DCV_SSE4_2=1 -DCV_SSSE3=1 -DCV_SSE3=1 -DCV_POPCNT=1 -DCV_FMA3=1")
  set(CORE_SIMD_DEFINITIONS EMBEDDED_STEREO_HAVE_AVX2_KERNEL=1)
endif()
add_library(embedded_stereo_core ${CORE_SOURCES} ${CORE_SIMD_SOURCES})
target_include_directories(embedded_stereo_core PUBLIC ${PROJECT_SOURCE_DIR}/include ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_compile_definitions(embedded_stereo_core PRIVATE ${CORE_SIMD_DEFINITIONS})
target_link_libraries(embedded_stereo_core ${OpenCV_LIBRARIES} yaml-cpp)

file(GLOB_RECURSE BACKEND_SOURCES ${PROJECT_SOURCE_DIR}/src/backends/*.cpp)
list(FILTER BACKEND_SOURCES EXCLUDE REGEX "/plugins/")
add_library(embedded_stereo_backends ${BACKEND_SOURCES})
target_link_libraries(embedded_stereo_backends embedded_stereo_core)
