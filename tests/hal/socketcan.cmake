# The SocketCAN bus layer on a host without a CAN kernel: conversions against hand-written
# kernel structs, the frame queue, and open()'s status (CAN unsupported / interface not found).
balance_add_test(test_socketcan_host SOURCES test_socketcan_host.cpp
  LIBS hal_socketcan LABELS unit)
