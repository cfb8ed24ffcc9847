# One program per group of rules; each test builds its snapshots by hand (tests/attention/support).
foreach(topic priority association_rules turning hysteresis probe config)
  sigtrack_add_test(test_attention_${topic} SOURCES test_${topic}.cpp
    DEPS sigtrack::attention_focus sigtrack::config LABELS unit TIMEOUT 60)
endforeach()
