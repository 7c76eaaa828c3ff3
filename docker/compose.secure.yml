# Every stage with DDS Security (docs/security.md): authenticated, access-checked, encrypted.
#   scripts/make-keystore keystore/       # on a workstation: the CA keys stay there
#   RELOC_KEYSTORE=$PWD/keystore docker compose -f docker/docker-compose.yml \
#     -f docker/compose.secure.yml up
# RELOC_KEYSTORE (required: the file does not resolve without it) is the keystore on the host.
# Each stage mounts, read-only, only what its own identity needs, at the keystore's layout under
# /etc/reloc/keystore: the two CA certificates, the signed governance and its own identity's
# folder (certificate, private key, signed permissions). No CA key (ca/*.key) and no other
# identity's key reaches a container. The identity is named (RELOC_DDS_IDENTITY) beside the
# folder it is given. The files must be readable by the container's user (root in this image;
# make-keystore makes them readable by their owner only).
#
# Discovery: Fast DDS 2.9 cannot run a discovery server in a secure domain (secure discovery
# through a server came with 2.10; secure stages as clients of the plain server never matched,
# docker/README.md). So the stages use the peers profile instead: the standard participant
# discovery, sent by unicast to the other services by name on the compose network, no server,
# nothing multicast. The base file's discovery service still starts (the stages depend on it)
# but carries nothing.
x-secure: &secure
  RELOC_DDS_PROFILE: peers
  RELOC_DDS_DISCOVERY_SERVER: ""
  RELOC_DDS_PEERS: simulator,detector,seif,relocator-hybrid,relocator-depth-first,relocator-breadth-first,evaluator
  RELOC_DDS_SECURITY: /etc/reloc/keystore

services:
  simulator:
    environment:
      <<: *secure
      RELOC_DDS_IDENTITY: source
    volumes:
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/identity_ca.pem:/etc/reloc/keystore/ca/identity_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/permissions_ca.pem:/etc/reloc/keystore/ca/permissions_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/governance.p7s:/etc/reloc/keystore/governance.p7s:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/source:/etc/reloc/keystore/source:ro

  detector:
    environment:
      <<: *secure
      RELOC_DDS_IDENTITY: landmark-detector
    volumes:
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/identity_ca.pem:/etc/reloc/keystore/ca/identity_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/permissions_ca.pem:/etc/reloc/keystore/ca/permissions_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/governance.p7s:/etc/reloc/keystore/governance.p7s:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/landmark-detector:/etc/reloc/keystore/landmark-detector:ro

  seif:
    environment:
      <<: *secure
      RELOC_DDS_IDENTITY: seif
    volumes:
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/identity_ca.pem:/etc/reloc/keystore/ca/identity_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/permissions_ca.pem:/etc/reloc/keystore/ca/permissions_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/governance.p7s:/etc/reloc/keystore/governance.p7s:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/seif:/etc/reloc/keystore/seif:ro

  relocator-hybrid:
    environment:
      <<: *secure
      RELOC_DDS_IDENTITY: ransac-relocator
    volumes:
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/identity_ca.pem:/etc/reloc/keystore/ca/identity_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/permissions_ca.pem:/etc/reloc/keystore/ca/permissions_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/governance.p7s:/etc/reloc/keystore/governance.p7s:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ransac-relocator:/etc/reloc/keystore/ransac-relocator:ro

  relocator-depth-first:
    environment:
      <<: *secure
      RELOC_DDS_IDENTITY: ransac-relocator
    volumes:
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/identity_ca.pem:/etc/reloc/keystore/ca/identity_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/permissions_ca.pem:/etc/reloc/keystore/ca/permissions_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/governance.p7s:/etc/reloc/keystore/governance.p7s:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ransac-relocator:/etc/reloc/keystore/ransac-relocator:ro

  relocator-breadth-first:
    environment:
      <<: *secure
      RELOC_DDS_IDENTITY: ransac-relocator
    volumes:
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/identity_ca.pem:/etc/reloc/keystore/ca/identity_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/permissions_ca.pem:/etc/reloc/keystore/ca/permissions_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/governance.p7s:/etc/reloc/keystore/governance.p7s:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ransac-relocator:/etc/reloc/keystore/ransac-relocator:ro

  evaluator:
    environment:
      <<: *secure
      RELOC_DDS_IDENTITY: evaluator
    volumes:
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/identity_ca.pem:/etc/reloc/keystore/ca/identity_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/ca/permissions_ca.pem:/etc/reloc/keystore/ca/permissions_ca.pem:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/governance.p7s:/etc/reloc/keystore/governance.p7s:ro
      - ${RELOC_KEYSTORE:?set RELOC_KEYSTORE to the keystore folder}/evaluator:/etc/reloc/keystore/evaluator:ro
