# Tests of the input monitor (firmware_monitor): synthetic noisy reading streams with injected
# faults, and no allocation per tick.
if(TARGET firmware_monitor)
  balance_add_test(test_input_monitor
    SOURCES test_input_monitor.cpp
    LIBS firmware_monitor alloc_counter
    LABELS unit)
endif()
# False-positive calibration on the healthy closed loop (scenario 1 in the ODE simulation,
# ~30 s wall): label slow, as test_scenario.
if(TARGET firmware_monitor AND TARGET firmware_app)
  balance_add_test(test_input_monitor_sim
    SOURCES test_input_monitor_sim.cpp
    LIBS firmware_monitor firmware_backend firmware_scenario_file
    LABELS unit slow COST 10)
endif()
