# The CAN protocol library (hal/can: CANopen services, CiA 402, PDOs, bus layout, budget).
# Oracles: byte layouts written by hand from hal/can/PROTOCOL.md, the CiA 402 tables, and an
# independent bit-level frame builder (real CRCs, bit-by-bit stuffing) for the budget.
balance_add_test(test_can_canopen SOURCES test_can_canopen.cpp LIBS hal_can_protocol LABELS unit)
balance_add_test(test_can_cia402 SOURCES test_can_cia402.cpp LIBS hal_can_protocol LABELS unit)
balance_add_test(test_can_pdo SOURCES test_can_pdo.cpp LIBS hal_can_protocol alloc_counter
  LABELS unit)
balance_add_test(test_can_bus_layout SOURCES test_can_bus_layout.cpp LIBS hal_can_protocol
  LABELS unit)
balance_add_test(test_can_bus_budget SOURCES test_can_bus_budget.cpp LIBS hal_can_protocol
  alloc_counter LABELS unit)
