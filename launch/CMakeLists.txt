# launch/: sig-launch, the launcher of the eight nodes (issue 11, "Launch").
#   core        the settings and process description the parts hand each other (header only)
#   plan        deployment file + launch file -> what runs where (file:line errors)
#   remote      the command line of each node: local, or over ssh with a stop-on-EOF wrapper
#   supervisor  fork/exec, logs per node, restarts with exponential back-off, clean stop
#   app         the sig-launch executable (`up`, `plan`)
# No node's code is used: the launcher knows the nodes by their executable names only.
sigtrack_add_module(launch PARTS plan remote supervisor CORE_DEPS sigtrack::config)
