# meaning_test also opens stores through the advisor (staygo_advisor) to check what it refuses.
set(TEST_EXTRA_LIBS staygo_advisor)
