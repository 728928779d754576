coop_add_test(net_tests SOURCES datagram_test.cpp link_test.cpp stale_observer_test.cpp faults_test.cpp
              LIBS coop::net coop::behaviors)
coop_robot_side(net_tests)
