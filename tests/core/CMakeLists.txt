famvr_add_test(test_actuator test_actuator.cpp LIBS famvr_core)
famvr_add_test(test_recruitment test_recruitment.cpp LIBS famvr_core)
famvr_add_test(test_simulator test_simulator.cpp LIBS famvr_core)
famvr_add_test(test_simulator_alloc test_simulator_alloc.cpp LIBS famvr_core)
