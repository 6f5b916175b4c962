# The behavior architecture of thesis §5.2 (docs/slate.md).
domo_add_layer(slate
  SOURCES arbitrator.cpp fsa.cpp inspection.cpp local_transport.cpp manual_skill.cpp module.cpp process.cpp scheduler.cpp wire.cpp wiring_graph.cpp
  DEPENDS domo::core
  PUBLIC_LIBS Threads::Threads)
