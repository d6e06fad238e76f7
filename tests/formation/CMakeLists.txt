if(TARGET cs_formation)
  cs_unit_test(formation_tests cs_formation)
endif()
