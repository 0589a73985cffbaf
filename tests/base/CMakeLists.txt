famvr_add_test(test_csv test_csv.cpp LIBS famvr_base)
