# The foxglove-bridge beside the pipeline (services/foxglove-bridge): open ws://127.0.0.1:8765 in
# Foxglove to watch the run live.
#   docker compose -f docker/docker-compose.yml -f docker/compose.foxglove.yml up
# Inside its container it listens on every interface of the container's own network namespace;
# the host publishes the port on 127.0.0.1 only (RELOC_FOXGLOVE_PORT, 8765): serving other hosts
# is a choice made here, not a default. Not a lockstep consumer: the run never waits for it, and
# it keeps serving the run's last state after the run (until `docker compose down`).
services:
  foxglove-bridge:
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
      - foxglove-bridge
      - --bind
      - 0.0.0.0
      - --port
      - "8765"
    ports:
      - "127.0.0.1:${RELOC_FOXGLOVE_PORT:-8765}:8765"
