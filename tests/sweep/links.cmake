set(TEST_EXTRA_LIBS staygo_policies staygo_sim)
