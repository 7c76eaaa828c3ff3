# dds-ping: the transport's own round trip on this machine, through the project's participant,
# QoS and wake-up (no pipeline stage): the floor under the pipeline's per-hop latency.
reloc_executable(dds_ping OUTPUT_NAME dds-ping SOURCES src/main.cpp LIBS reloc::node)
