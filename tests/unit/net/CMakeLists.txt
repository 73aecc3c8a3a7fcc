litstream_test(net_unit_test SOURCES origin_policy_test.cpp rate_limiter_test.cpp
               LIBS litstream_net LABELS unit)
