# Tests mirror the source tree: tests/<module>/<area>/test_<topic>.cpp.
add_subdirectory(common)
add_subdirectory(sim)
