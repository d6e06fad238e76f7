cs_unit_test(digest_tests cs_digest)
