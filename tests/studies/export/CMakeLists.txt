famvr_add_test(test_csv_table test_csv_table.cpp LIBS famvr_export)
