# The SocketCAN bus layer: one non-blocking CAN_RAW / CAN FD socket per bus, frame
# conversions, error-frame decoding and the fixed-capacity frame queues. Depends on nothing of
# ours and links nothing but libc.
# batch_io: sendmmsg / recvmmsg, one system call per bus and direction (~80 us each under
# User-Mode Linux), for the master and the emulated drives.
add_library(hal_socketcan src/can/socketcan_bus.cpp
                          src/can/batch_io.cpp)
target_include_directories(hal_socketcan PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
rt_target_options(hal_socketcan)
