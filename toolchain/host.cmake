# Host toolchain: the system g++.
set(CMAKE_C_COMPILER gcc)
set(CMAKE_CXX_COMPILER g++)
