# node: see common/include/sigtrack/node/
