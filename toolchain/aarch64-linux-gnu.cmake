# Cross toolchain for 64-bit ARM targets (Debian g++-aarch64-linux-gnu). Test binaries run under
# qemu-user (binfmt_misc is not assumed to be registered, so the emulator is named explicitly).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# No fused multiply-add contraction by default: the same rounding as the x86-64 build (GCC
# contracts a*b+c into fma on aarch64 by default), so that both give the same numbers. The code
# does not depend on it: -DBALANCE_FP_CONTRACT=fast builds with contraction
# (scripts/test-hardening.sh runs the unit tests so).
set(BALANCE_FP_CONTRACT off CACHE STRING "GCC -ffp-contract= of the aarch64 cross build")
set(CMAKE_C_FLAGS_INIT "-ffp-contract=${BALANCE_FP_CONTRACT}")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=${BALANCE_FP_CONTRACT}")
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static;-L;/usr/aarch64-linux-gnu)
# Eigen is header-only: use the host's headers.
set(EIGEN3_INCLUDE_DIR /usr/include/eigen3)
# GoogleTest is built from Debian's sources with the cross compiler.
set(BALANCE_GTEST_FROM_SOURCE /usr/src/googletest)
