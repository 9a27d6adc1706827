# The ROS-free layers: embedded_stereo_core (algorithms) and embedded_stereo_backends (the
# backend interface and the CPU backend). Shared by the catkin build and the core-only build.

# Every .cpp under src/core/ (by concept: matching/, confidence/, evaluation/, ...), except the
# SIMD kernels, compiled once per instruction set (baseline; on x86-64 also AVX2) and chosen at
# run time from the CPU's features; the build never targets the build machine's own CPU.
# (An AVX-512BW build through OpenCV's intrinsics measured slower than AVX2, so there is none.)
file(GLOB_RECURSE CORE_SOURCES ${PROJECT_SOURCE_DIR}/src/core/*.cpp)
list(FILTER CORE_SOURCES EXCLUDE REGEX "/simd/")
set(CORE_SIMD_SOURCES ${PROJECT_SOURCE_DIR}/src/core/simd/sad_kernel_baseline.cpp
                      ${PROJECT_SOURCE_DIR}/src/core/simd/cost_volume_kernel_baseline.cpp)
set(CORE_SIMD_DEFINITIONS "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(AVX2_KERNEL ${PROJECT_SOURCE_DIR}/src/core/simd/sad_kernel_avx2.cpp
                  ${PROJECT_SOURCE_DIR}/src/core/simd/cost_volume_kernel_avx2.cpp)
  list(APPEND CORE_SIMD_SOURCES ${AVX2_KERNEL})
  # Only these translation units are compiled for AVX2; its intrinsics live in OpenCV's
  # cv::hal_AVX2 namespace so nothing clashes with the baseline build.
  set_source_files_properties(${AVX2_KERNEL} PROPERTIES COMPILE_FLAGS
    "-mavx2 -mfma -mpopcnt -msse4.2 -DCV_CPU_DISPATCH_MODE=AVX2 -DCV_AVX2=1 -DCV_AVX=1 -DCV_SSE4_1=1 -DCV_SSE4_2=1 -DCV_SSSE3=1 -DCV_SSE3=1 -DCV_POPCNT=1 -DCV_FMA3=1")
  set(CORE_SIMD_DEFINITIONS EMBEDDED_STEREO_HAVE_AVX2_KERNEL=1)
endif()
add_library(embedded_stereo_core ${CORE_SOURCES} ${CORE_SIMD_SOURCES})
target_include_directories(embedded_stereo_core PUBLIC ${PROJECT_SOURCE_DIR}/include ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_compile_definitions(embedded_stereo_core PRIVATE ${CORE_SIMD_DEFINITIONS})
target_link_libraries(embedded_stereo_core ${OpenCV_LIBRARIES} yaml-cpp)

# The FPGA device interface, generated from its one description (hw/registers.yaml) at build
# time: the C++ header of the driver and the device model, and the RTL core's Verilog include.
# Debian's python3 (PyYAML) runs the generator, not whatever python3 comes first on PATH.
set(EMBEDDED_STEREO_GENERATED_DIR ${CMAKE_BINARY_DIR}/embedded_stereo_generated)
set(FPGA_INTERFACE_HEADER ${EMBEDDED_STEREO_GENERATED_DIR}/include/embedded_stereo/hw/fpga_interface.h)
set(FPGA_INTERFACE_VERILOG ${EMBEDDED_STEREO_GENERATED_DIR}/hw/fpga_interface.vh)
add_custom_command(
  OUTPUT ${FPGA_INTERFACE_HEADER} ${FPGA_INTERFACE_VERILOG}
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/hw/generate_interface.py
          --spec ${PROJECT_SOURCE_DIR}/hw/registers.yaml
          --cpp ${FPGA_INTERFACE_HEADER} --verilog ${FPGA_INTERFACE_VERILOG}
  DEPENDS ${PROJECT_SOURCE_DIR}/hw/registers.yaml ${PROJECT_SOURCE_DIR}/hw/generate_interface.py
  COMMENT "Generating the FPGA interface from hw/registers.yaml")
add_custom_target(embedded_stereo_fpga_interface DEPENDS ${FPGA_INTERFACE_HEADER} ${FPGA_INTERFACE_VERILOG})

# The RTL core (hw/rtl/, top stereo_sad_core) under Verilator: Debian's verilator turns it into
# C++ and builds that into a static library at build time (lint warnings are errors: the core
# stays clean under -Wall). The FPGA backend's `verilator` device and fpga_emulator --core
# verilator run it; Verilator's own runtime is compiled into the backends library below.
file(GLOB RTL_SOURCES ${PROJECT_SOURCE_DIR}/hw/rtl/*.v)
set(VERILATOR_ROOT /usr/share/verilator)
# A cross build (scripts/test_arm64.sh) compiles the Verilated C++ with its own compiler and
# sysroot: verilator (a build-machine program) only writes it.
set(VERILATOR_CROSS_ARGS "")
if(CMAKE_CROSSCOMPILING)
  set(VERILATOR_CROSS_ARGS -MAKEFLAGS "CXX=${CMAKE_CXX_COMPILER} LINK=${CMAKE_CXX_COMPILER} AR=${CMAKE_AR}")
  if(CMAKE_SYSROOT)
    list(APPEND VERILATOR_CROSS_ARGS -CFLAGS "--sysroot=${CMAKE_SYSROOT}")
  endif()
endif()
# verilate_core(PREFIX WHAT [-GPARAM=VALUE ...]): one configuration of the same RTL, Verilated
# under class prefix PREFIX into its own folder and library; adds them to VERILATED_DIRS and
# VERILATED_LIBRARIES.
set(VERILATED_DIRS "")
set(VERILATED_LIBRARIES "")
function(verilate_core prefix what)
  set(dir ${EMBEDDED_STEREO_GENERATED_DIR}/${prefix})
  set(library ${dir}/${prefix}__ALL.a)
  add_custom_command(
    OUTPUT ${library} ${dir}/${prefix}.h
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${dir}
    COMMAND /usr/bin/verilator --cc --build -j 2 -O3 -Wall --top-module stereo_sad_core ${ARGN}
            --prefix ${prefix} --Mdir ${dir} -I${PROJECT_SOURCE_DIR}/hw/rtl
            -I${EMBEDDED_STEREO_GENERATED_DIR}/hw -CFLAGS "-fPIC -O2" ${VERILATOR_CROSS_ARGS} ${RTL_SOURCES} > ${dir}.log
    DEPENDS ${RTL_SOURCES} ${FPGA_INTERFACE_VERILOG} ${PROJECT_SOURCE_DIR}/hw/registers.yaml
    COMMENT "Verilating hw/rtl/stereo_sad_core.v: ${what}")
  set(VERILATED_DIRS ${VERILATED_DIRS} ${dir} PARENT_SCOPE)
  set(VERILATED_LIBRARIES ${VERILATED_LIBRARIES} ${library} PARENT_SCOPE)
endfunction()
# The device's configuration (hw/registers.yaml's limits and first part).
verilate_core(Vstereo_sad_core "the device")
# The modern part's configuration (hw/registers.yaml's second part: the same RTL with more
# lanes), for its co-simulation and frame rates.
execute_process(COMMAND /usr/bin/python3 -c
                "import yaml; print(yaml.safe_load(open('${PROJECT_SOURCE_DIR}/hw/registers.yaml'))['parts'][1]['lanes'])"
                OUTPUT_VARIABLE MODERN_PART_LANES OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _lanes_status)
if(NOT _lanes_status EQUAL 0)
  message(FATAL_ERROR "cannot read the modern part's lanes from hw/registers.yaml")
endif()
verilate_core(Vstereo_sad_core_modern "${MODERN_PART_LANES} lanes (the modern part)" -GLANES=${MODERN_PART_LANES})
# The device's configuration for a part without multipliers (MULTIPLIERS 0: an iCE40; its
# products by shift and add, the uniqueness product over three stages), for its co-simulation:
# the logic hw/pnr.sh places and routes is the logic these tests check.
verilate_core(Vstereo_sad_core_no_multipliers "without multipliers (an iCE40's configuration)" -GMULTIPLIERS=0)
add_custom_target(embedded_stereo_verilated DEPENDS ${VERILATED_LIBRARIES})
add_dependencies(embedded_stereo_verilated embedded_stereo_fpga_interface)

# Backends: the interface, the CPU backend and the FPGA backend with its driver, links and
# device model (src/backends/fpga/); *_main.cpp files are programs, not library code.
file(GLOB_RECURSE BACKEND_SOURCES ${PROJECT_SOURCE_DIR}/src/backends/*.cpp)
list(FILTER BACKEND_SOURCES EXCLUDE REGEX "/plugins/|_main\\.cpp$")
set(VERILATOR_RUNTIME ${VERILATOR_ROOT}/include/verilated.cpp ${VERILATOR_ROOT}/include/verilated_threads.cpp)
# Verilator's own runtime is not this project's code: no warnings, and no sanitizers (scripts/sanitize.sh).
set_source_files_properties(${VERILATOR_RUNTIME} PROPERTIES COMPILE_FLAGS "-w -fno-sanitize=all")
add_library(embedded_stereo_backends ${BACKEND_SOURCES} ${VERILATOR_RUNTIME})
add_dependencies(embedded_stereo_backends embedded_stereo_fpga_interface embedded_stereo_verilated)
target_include_directories(embedded_stereo_backends PUBLIC ${EMBEDDED_STEREO_GENERATED_DIR}/include)
target_include_directories(embedded_stereo_backends PRIVATE ${VERILATED_DIRS}
                           ${VERILATOR_ROOT}/include ${VERILATOR_ROOT}/include/vltstd)
find_package(Threads REQUIRED)
target_link_libraries(embedded_stereo_backends embedded_stereo_core rt ${VERILATED_LIBRARIES}
                      Threads::Threads)
# Float results are the same bytes on every CPU (test/backends/cross_architecture_digest_test):
# GCC fuses a * b + c into one FMA instruction (-ffp-contract=fast, one rounding instead of two)
# wherever the target has one, as aarch64 always does and the x86-64 baseline does not. (x86-64
# keeps its flags: the committed digests were written there, by its baseline and AVX2 builds.)
if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_compile_options(embedded_stereo_core PRIVATE -ffp-contract=off)
  target_compile_options(embedded_stereo_backends PRIVATE -ffp-contract=off)
endif()

# fpga_emulator: the device served on a shared-memory file (shm:NAME).
add_executable(fpga_emulator ${PROJECT_SOURCE_DIR}/src/backends/fpga/fpga_emulator_main.cpp)
target_link_libraries(fpga_emulator embedded_stereo_backends)
# The fpga_emulator that the tests start (EMBEDDED_STEREO_FPGA_EMULATOR): the program itself or,
# in a cross build whose programs run through an emulator here (CMAKE_CROSSCOMPILING_EMULATOR:
# qemu-aarch64, cmake/toolchain_aarch64.cmake), a script that starts it through the emulator
# (a test running under qemu-user cannot exec an aarch64 program itself without binfmt_misc).
set(FPGA_EMULATOR_COMMAND "$<TARGET_FILE:fpga_emulator>")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  set(FPGA_EMULATOR_COMMAND ${EMBEDDED_STEREO_GENERATED_DIR}/fpga_emulator_under_emulator.sh)
  string(REPLACE ";" "' '" _emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
  file(GENERATE OUTPUT ${FPGA_EMULATOR_COMMAND}
       CONTENT "#!/bin/sh\nexec '${_emulator}' '$<TARGET_FILE:fpga_emulator>' \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endif()

# capture: camera sources without ROS (V4L2 devices, side-by-side frames, image files and
# video, the FPGA's camera interfaces), their decoding and the pairing of left and right
# frames by timestamp (src/capture/).
file(GLOB_RECURSE CAPTURE_SOURCES ${PROJECT_SOURCE_DIR}/src/capture/*.cpp)
add_library(embedded_stereo_capture ${CAPTURE_SOURCES})
target_link_libraries(embedded_stereo_capture embedded_stereo_backends ${OpenCV_LIBRARIES})
