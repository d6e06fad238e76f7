# The supervisor's failure schedule: validation of failure requests and failures per grant, without DDS.
cs_unit_test(supervisor_tests cs_failure_schedule cs_scenario)
