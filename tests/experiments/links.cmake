# The independent implementation of the paper setup (Python + scikit-learn's own tree), checked day by
# day against `staygo run`.
add_test(NAME independent_spec_check
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/experiments/independent_check.py
                 $<TARGET_FILE:staygo> 2)
set_tests_properties(independent_spec_check PROPERTIES TIMEOUT 600)
# reproduce_test compares two reproductions through their summary.json (staygo_report).
set(TEST_EXTRA_LIBS staygo_report)
