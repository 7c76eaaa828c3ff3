# The stages on several hosts of one LAN, each host running some of the containers on its own
# network (host networking) with the LAN profile: multicast discovery on the one interface
# RELOC_DDS_INTERFACE names, no discovery server (docker/README.md, "Across hosts").
#   host A: RELOC_DDS_INTERFACE=192.168.1.20 docker compose -f docker/docker-compose.yml \
#             -f docker/compose.lan.yml up --no-deps simulator detector seif
#   host B: RELOC_DDS_INTERFACE=192.168.1.21 docker compose -f docker/docker-compose.yml \
#             -f docker/compose.lan.yml up --no-deps relocator-hybrid evaluator
# --no-deps: the discovery service is not used here (it stays in the base file, which the stages
# depend on). The LAN profile uses shared memory between processes of one host: `ipc: host`
# gives the containers of a host one /dev/shm, as the processes of one machine have.
x-lan: &lan
  network_mode: host
  ipc: host
  environment:
    RELOC_DDS_PROFILE: lan
    RELOC_DDS_INTERFACE: ${RELOC_DDS_INTERFACE:?set RELOC_DDS_INTERFACE to this host's LAN address}
    RELOC_DDS_DISCOVERY_SERVER: ""

services:
  simulator: *lan
  detector: *lan
  seif: *lan
  relocator-hybrid: *lan
  relocator-depth-first: *lan
  relocator-breadth-first: *lan
  evaluator: *lan
