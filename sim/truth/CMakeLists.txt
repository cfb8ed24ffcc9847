# Ground truth sampled every 10 ms and its JSON-lines file.
sigtrack_add_module_part(sim truth SOURCES truth.cpp DEPS sigtrack::sim_scene PRIVATE_DEPS nlohmann_json::nlohmann_json)
