cs_unit_test(models_tests cs_models)
