# The whole pipeline, one container per stage (docker/README.md).
#   docker compose -f docker/docker-compose.yml up --build
#   RELOC_CHANGE_RATIO=0.7 RELOC_SEED=3 docker compose -f docker/docker-compose.yml up
# Results: $RELOC_RESULTS (default docker/results/) gets viewpoints.csv and summary.json.
#
# Transport: shared memory does not cross containers, so every stage uses the discovery-server
# profile: UDP on the compose network, discovery through the `discovery` service (fastdds
# discovery from fastdds-tools), no multicast. Each stage refreshes /tmp/reloc-health while its
# loop runs (--health-file); the healthcheck tests that the file is fresh. A stage that fails is
# restarted (restart: on-failure) and rejoins: a relocator resumes from the latched map and the
# next local map; the simulator (--resume) continues the run after the last finished viewpoint.
# Stages exit 0 at the run's end (--exit-when-done) and stay down.
#
# A fleet, stages scaled out (docs/operations.md, "Several robots, a stage scaled out"):
#   RELOC_ROBOTS=16 RELOC_SEIF_REPLICAS=2 RELOC_RELOCATOR_REPLICAS=2 docker compose -f ... up
# RELOC_DETECTOR_REPLICAS, RELOC_SEIF_REPLICAS, RELOC_RELOCATOR_REPLICAS (each relocator): the
# replicas of a stage (deploy.replicas; docker-compose 1.x honours it with --compatibility). Each
# replica is told --members K and names itself HOSTNAME-PID (its container's host name), so that
# the replicas share the robots; K = 1 is a stage alone.

x-stage: &stage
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

services:
  discovery:
    image: ${RELOC_IMAGE:-reloc:latest}
    build:
      context: ..
      dockerfile: docker/Dockerfile
    restart: unless-stopped
    # `fastdds discovery` without its Python wrapper (which does not pass signals on); it
    # shuts down cleanly on SIGINT only.
    command: ["fast-discovery-server", "-i", "0", "-l", "0.0.0.0", "-p", "11811"]
    stop_signal: SIGINT
    healthcheck:
      # UDP port 11811 (hex 2E23) is bound.
      test: ["CMD-SHELL", "grep -qi ':2E23 ' /proc/net/udp"]
      interval: 2s
      timeout: 2s
      retries: 5

  simulator:
    <<: *stage
    command:
      - sensor-simulator
      - --scenario
      - /opt/reloc/share/reloc/scenarios/${RELOC_SCENARIO:-paper}.textproto
      - --change-ratio
      - ${RELOC_CHANGE_RATIO:-0.5}
      - --seed
      - ${RELOC_SEED:-1}
      - --expect
      - landmark-detector,seif,evaluator,${RELOC_SCHEMES:-hybrid,depth-first,breadth-first}
      # A restarted simulator continues the run its consumers are on instead of a new one.
      - --resume
      # A fleet: this many robots in one run (each robot's record in results/robot-N).
      - --robots
      - ${RELOC_ROBOTS:-1}

  detector:
    <<: *stage
    command:
      - landmark-detector
      - --scenario
      - /opt/reloc/share/reloc/scenarios/${RELOC_SCENARIO:-paper}.textproto
      - --exit-when-done
      - --members
      - ${RELOC_DETECTOR_REPLICAS:-1}
    deploy:
      replicas: ${RELOC_DETECTOR_REPLICAS:-1}

  seif:
    <<: *stage
    command:
      - seif
      - --scenario
      - /opt/reloc/share/reloc/scenarios/${RELOC_SCENARIO:-paper}.textproto
      - --exit-when-done
      - --members
      - ${RELOC_SEIF_REPLICAS:-1}
    deploy:
      replicas: ${RELOC_SEIF_REPLICAS:-1}

  relocator-hybrid:
    <<: *stage
    command:
      - ransac-relocator
      - --scenario
      - /opt/reloc/share/reloc/scenarios/${RELOC_SCENARIO:-paper}.textproto
      - --scheme
      - hybrid
      - --exit-when-done
      - --members
      - ${RELOC_RELOCATOR_REPLICAS:-1}
    deploy:
      replicas: ${RELOC_RELOCATOR_REPLICAS:-1}

  relocator-depth-first:
    <<: *stage
    command:
      - ransac-relocator
      - --scenario
      - /opt/reloc/share/reloc/scenarios/${RELOC_SCENARIO:-paper}.textproto
      - --scheme
      - depth-first
      - --exit-when-done
      - --members
      - ${RELOC_RELOCATOR_REPLICAS:-1}
    deploy:
      replicas: ${RELOC_RELOCATOR_REPLICAS:-1}

  relocator-breadth-first:
    <<: *stage
    command:
      - ransac-relocator
      - --scenario
      - /opt/reloc/share/reloc/scenarios/${RELOC_SCENARIO:-paper}.textproto
      - --scheme
      - breadth-first
      - --exit-when-done
      - --members
      - ${RELOC_RELOCATOR_REPLICAS:-1}
    deploy:
      replicas: ${RELOC_RELOCATOR_REPLICAS:-1}

  evaluator:
    <<: *stage
    command:
      - evaluator
      - --schemes
      - ${RELOC_SCHEMES:-hybrid,depth-first,breadth-first}
      - --out
      - /results
      - --timeout-s
      - "900"
    volumes:
      - ${RELOC_RESULTS:-./results}:/results
