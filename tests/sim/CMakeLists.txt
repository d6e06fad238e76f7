cs_unit_test(sim_tests cs_sim)
