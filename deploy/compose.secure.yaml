# The secure profile (DDS Security) in containers, on top of compose.yaml:
#
#   ./quadmpc secure init ~/quadmpc-secure              # on the host, once
#   QUADMPC_SECURE_DIR=~/quadmpc-secure QUADMPC_UID=$(id -u) QUADMPC_GID=$(id -g) \
#     docker compose -f deploy/compose.yaml -f deploy/compose.secure.yaml up \
#     --abort-on-container-exit --exit-code-from mission
#
# Each container gets, read-only under /run/quadmpc/secure, only what its role needs:
# the CA certificate, the signed governance and permissions, and its own certificate and
# key; never the CA's private key (which can mint identities) nor another role's key. Its
# entry point (deploy/entrypoint.sh) checks the files before the program starts and names
# a missing one; compose itself refuses to start without QUADMPC_SECURE_DIR.
# The keys secure init makes are readable by their owner only, so the containers run as
# the host user who made them (QUADMPC_UID, QUADMPC_GID; default 10001, the image's
# user, which then needs the files made readable to it).
# The service's healthcheck cannot probe under this profile: its probe is the Cyclone DDS
# C client, which has no identity (README, Security); it reports unhealthy with that
# reason (docker inspect), and the c-client tool refuses to run.
x-secure: &secure
  user: "${QUADMPC_UID:-10001}:${QUADMPC_GID:-10001}"

services:
  sim:
    <<: *secure
    environment:
      QUADMPC_PROFILE: secure
      QUADMPC_ROLE: sim
      QUADMPC_SECURE_DIR: /run/quadmpc/secure
    volumes:
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/ca_cert.pem:/run/quadmpc/secure/ca_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/governance.p7s:/run/quadmpc/secure/governance.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/permissions.p7s:/run/quadmpc/secure/permissions.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/sim_cert.pem:/run/quadmpc/secure/sim_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/sim_key.pem:/run/quadmpc/secure/sim_key.pem:ro

  service:
    <<: *secure
    environment:
      QUADMPC_PROFILE: secure
      QUADMPC_ROLE: service
      QUADMPC_SECURE_DIR: /run/quadmpc/secure
    volumes:
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/ca_cert.pem:/run/quadmpc/secure/ca_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/governance.p7s:/run/quadmpc/secure/governance.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/permissions.p7s:/run/quadmpc/secure/permissions.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/service_cert.pem:/run/quadmpc/secure/service_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/service_key.pem:/run/quadmpc/secure/service_key.pem:ro

  mission:
    <<: *secure
    environment:
      QUADMPC_PROFILE: secure
      QUADMPC_ROLE: mission
      QUADMPC_SECURE_DIR: /run/quadmpc/secure
    volumes:
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/ca_cert.pem:/run/quadmpc/secure/ca_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/governance.p7s:/run/quadmpc/secure/governance.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/permissions.p7s:/run/quadmpc/secure/permissions.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/mission_cert.pem:/run/quadmpc/secure/mission_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/mission_key.pem:/run/quadmpc/secure/mission_key.pem:ro

  teleop:
    <<: *secure
    environment:
      QUADMPC_PROFILE: secure
      QUADMPC_ROLE: teleop
      QUADMPC_SECURE_DIR: /run/quadmpc/secure
    volumes:
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/ca_cert.pem:/run/quadmpc/secure/ca_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/governance.p7s:/run/quadmpc/secure/governance.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/permissions.p7s:/run/quadmpc/secure/permissions.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/teleop_cert.pem:/run/quadmpc/secure/teleop_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/teleop_key.pem:/run/quadmpc/secure/teleop_key.pem:ro

  bridge:
    <<: *secure
    environment:
      QUADMPC_PROFILE: secure
      QUADMPC_ROLE: bridge
      QUADMPC_SECURE_DIR: /run/quadmpc/secure
    volumes:
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/ca_cert.pem:/run/quadmpc/secure/ca_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/governance.p7s:/run/quadmpc/secure/governance.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/permissions.p7s:/run/quadmpc/secure/permissions.p7s:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/bridge_cert.pem:/run/quadmpc/secure/bridge_cert.pem:ro
      - ${QUADMPC_SECURE_DIR:?name the directory ./quadmpc secure init made}/bridge_key.pem:/run/quadmpc/secure/bridge_key.pem:ro
