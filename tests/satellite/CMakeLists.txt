# The satellite process's plain-C++ parts: the checkpoint journal of --restart-on-failure.
cs_unit_test(satellite_tests cs_step_journal)
