# association/: the Association module, sig-association (issue 8; paper 1 §4.3, paper 2 §3.5).
# Each part is a static library sigtrack_association_<part> (alias sigtrack::association_<part>)
# with its headers under association/<part>/include/sigtrack/association/.
#   core       the types the parts hand each other and the settings (header only)
#   intake     short-term memory with the processing delay; body yaw from motor states; world frame
#   formation  streams per type (sound, face, speaker, stereo) from world-frame observations
#   fusion     synchronisation every 100 ms, association, de-association, stream snapshots
#   engine     the parts wired together on proto events; settings from config/association.yaml
#   app        the sig-association executable
sigtrack_add_module(association PARTS intake formation fusion engine CORE_DEPS sigtrack::proto)
