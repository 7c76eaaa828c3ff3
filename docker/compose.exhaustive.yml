# A fourth relocator beside the three (docker/README.md, "Scale it, swap a stage"):
#   RELOC_SCHEMES=hybrid,depth-first,breadth-first,exhaustive \
#     docker compose -f docker/docker-compose.yml -f docker/compose.exhaustive.yml up
# Written out in full: compose v1 cannot `extends` a service that has depends_on.
services:
  relocator-exhaustive:
    image: ${RELOC_IMAGE:-reloc:latest}
    restart: on-failure
    environment:
      RELOC_DDS_PROFILE: discovery-server
      RELOC_DDS_DISCOVERY_SERVER: discovery:11811
      RELOC_HEALTH_FILE: /tmp/reloc-health
    healthcheck:
      test: ["CMD-SHELL", "find /tmp/reloc-health -newermt '-10 seconds' | grep -q ."]
      interval: 5s
      timeout: 3s
      retries: 3
      start_period: 10s
    depends_on:
      discovery:
        condition: service_healthy
    command:
      - ransac-relocator
      - --scenario
      - /opt/reloc/share/reloc/scenarios/${RELOC_SCENARIO:-paper}.textproto
      - --scheme
      - exhaustive
      - --exit-when-done
      - --members
      - ${RELOC_RELOCATOR_REPLICAS:-1}
    deploy:
      replicas: ${RELOC_RELOCATOR_REPLICAS:-1}
