# Reproduction of the report's Table 6a-6c (data, accuracy measure and thresholds
# in table6.yaml): fails when any set is outside its tolerance.
add_test(NAME validation.table6 COMMAND antservo validate --data ${CMAKE_CURRENT_SOURCE_DIR}/table6.yaml)
add_test(NAME validation.table6_builtin COMMAND antservo validate --quiet)
