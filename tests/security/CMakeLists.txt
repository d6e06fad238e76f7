# DDS Security: the run's PKI and signed documents checked with openssl, and the policy enforced by Fast DDS
# between in-process participants (SHM, domains 105-107).
cs_unit_test(security_tests cs_security cs_dds cs_topics)
