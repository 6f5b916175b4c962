domo_add_test(NAME slate LABEL slate
  SOURCES wire_test.cpp arbitrator_test.cpp fsa_test.cpp monostable_test.cpp scheduler_test.cpp
          declaration_test.cpp braitenberg_test.cpp manual_skill_test.cpp determinism_test.cpp
          allocation_test.cpp port_test.cpp inspection_test.cpp raise_test.cpp
  LIBS domo::slate nlohmann_json::nlohmann_json)
