# attention/: the Focus-of-Attention module, sig-attention (issue 8; paper 1 §4.4, paper 2 §3.6).
# Each part is a static library sigtrack_attention_<part> (alias sigtrack::attention_<part>) with
# its headers under attention/<part>/include/sigtrack/attention/; sigtrack::attention is all of them.
#   core      the settings and the decision types (header only)
#   focus     stream snapshots + motor state in, the focus and a motor command out (the rules)
#   timeline  the focus over time from the commands (batch output, tests)
#   app       the sig-attention executable

sigtrack_add_module(attention PARTS focus timeline CORE_DEPS sigtrack::proto)
