coop_add_test(net_tests SOURCES datagram_test.cpp link_test.cpp LIBS coop::net)
coop_robot_side(net_tests)
