cs_unit_test(math_tests cs_math)
