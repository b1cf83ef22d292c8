# End-to-end runs of the headway binary on real and generated data; each script skips (exit 77)
# when the real data it needs is absent. Metrics are compared with baseline.json by
# headway_baseline (table printed, failure on regression).
# Seconds each script may take: 300 in a release build; the sanitizer build runs about ten times
# slower and scripts/sanitize.sh raises it.
# A guard against hangs, not a benchmark: run_cli takes about 4 min on 2 busy cores.
set(HEADWAY_REGRESSION_TIMEOUT 600 CACHE STRING "Timeout of each regression script, seconds")
add_executable(headway_baseline baseline_compare.cpp)
target_link_libraries(headway_baseline PRIVATE yaml-cpp headway_settings)
foreach(script evaluate_cli options_cli simulate_cli frontend_cli backend_cli maps_cli grid_cli navigation_cli run_cli survey_cli import_cli)
  add_test(NAME regression.${script}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh $<TARGET_FILE:headway>
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE:headway_baseline>)
  set_tests_properties(regression.${script} PROPERTIES SKIP_RETURN_CODE 77
                                                    TIMEOUT ${HEADWAY_REGRESSION_TIMEOUT})
endforeach()
