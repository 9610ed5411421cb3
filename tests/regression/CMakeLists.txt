# Regression tests that run the dem executable on shipped configs.

# Bad input (DESIGN.md invariant 5): every case in bad_inputs/ must exit 2 with a precise message
# and leave its output folder untouched; a good control case must exit 0.
add_test(NAME regression_bad_inputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_inputs.sh $<TARGET_FILE:dem>)
set_tests_properties(regression_bad_inputs PROPERTIES
  LABELS regression
  TIMEOUT 300
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
