# dds-ping: the transport's own round trip on this machine, through the project's participant,
# QoS and wake-up (no pipeline stage): the floor under the pipeline's per-hop latency.
reloc_executable(dds_ping OUTPUT_NAME dds-ping SOURCES src/main.cpp LIBS reloc::node)
# dds-echo-bare: the same round trip over Fast DDS alone (the profile resolved as every process
# does, nothing else of the project's layer).
reloc_executable(dds_echo_bare OUTPUT_NAME dds-echo-bare SOURCES src/bare_main.cpp LIBS reloc::node)
