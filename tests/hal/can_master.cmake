# The CAN master's pure parts (freshness, heartbeat consumer, SDO client and plan, SI <-> wire
# conversions, configure()'s name checks) on the host, no CAN kernel needed. The master on real
# SocketCAN is tests/vcan/test_can_master_vcan.cpp.
balance_add_test(test_can_master SOURCES test_can_master.cpp
  LIBS hal_can_master LABELS unit)
