famvr_add_test(test_fitting test_fitting.cpp LIBS famvr_fitting famvr_io)
