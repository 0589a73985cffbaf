famvr_add_test(test_gsa_estimators test_gsa_estimators.cpp LIBS famvr_gsa)
famvr_add_test(test_gsa_run test_gsa_run.cpp CLI LIBS famvr_gsa)
famvr_add_test(test_gsa_fit_factor test_gsa_fit_factor.cpp CLI LIBS famvr_gsa)
famvr_add_test(test_gsa_tables test_gsa_tables.cpp LIBS famvr_gsa)
