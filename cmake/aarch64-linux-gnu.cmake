# Cross-build for 64-bit ARM Linux (Raspberry Pi 5, Jetson, ...) with Debian's
# g++-aarch64-linux-gnu; ctest runs the test binaries under qemu-user.
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake \
#         -DHRI_INTENT_BUILD_PYTHON=OFF -DHRI_INTENT_BUILD_TESTS=ON
# (tools/run_aarch64_tests.sh does this in CI.)
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen is headers only, the same for every architecture: the host's
# libeigen3-dev (/usr/share/eigen3/cmake) serves the target too.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# The target's C++ runtime lives under /usr/aarch64-linux-gnu.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
