famvr_add_test(test_io test_io.cpp LIBS famvr_io)
famvr_add_test(test_study_file test_study_file.cpp LIBS famvr_io)
famvr_add_test(test_input_hardening test_input_hardening.cpp LIBS famvr_io CLI)
famvr_add_test(test_json_file_cache test_json_file_cache.cpp LIBS famvr_io)
