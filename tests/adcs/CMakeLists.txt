cs_unit_test(adcs_tests cs_adcs cs_sim)
