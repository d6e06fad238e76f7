# The DDS helpers: transport profiles (code against deploy/profiles/*.xml), without starting a run.
cs_unit_test(dds_tests cs_dds)
