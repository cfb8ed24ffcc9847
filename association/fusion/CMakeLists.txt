# Synchronisation, association and de-association of streams; stream snapshots.
sigtrack_add_module_part(association fusion
  SOURCES src/associator.cpp src/snapshot.cpp
  DEPS sigtrack::association_formation sigtrack::proto)
