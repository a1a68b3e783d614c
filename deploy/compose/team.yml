# wsr compose team: four robots (rx moving, tx2..tx4 static), one container per robot-service,
# replaying the default simulator scenario (or a dataset mounted at /team/sim), DDS over UDP only.
#   docker compose -f deploy/compose/team.yml up --build          # multicast discovery
#   WSR_DISCOVERY=discovery-server COMPOSE_PROFILES=discovery-server \
#     docker compose -f deploy/compose/team.yml up --build        # Fast DDS Discovery Server
# The `bearings` container prints rx's bearing to every neighbour, then the localization.
# Validated without an engine by `docker-compose -f deploy/compose/team.yml config -q` (tests/system), and run
# on a real engine by tests/system/engine_compose_test.py (ctest -L engine; images by build-image.sh).
# The network is link-local (169.254.78.0/24): no routable address space is taken.

x-wsr-image: &wsr-image
  image: wsr:latest
  build:
    context: ../..
    dockerfile: deploy/compose/Dockerfile

x-wsr-env: &wsr-env
  WSR_DDS_DOMAIN: "${WSR_DDS_DOMAIN:-0}"
  # multicast (simple discovery) | discovery-server (every participant a client of `discovery`)
  WSR_DDS_PROFILES_FILE: "/dds/${WSR_DISCOVERY:-multicast}.xml"
  WSR_LOG_LEVEL: "${WSR_LOG_LEVEL:-info}"

x-wsr-service: &wsr-service
  <<: *wsr-image
  environment: *wsr-env
  init: true                 # signals reach the service; SIGTERM stops it within 1 s
  restart: "on-failure:5"    # a crashed service comes back (like systemd's Restart=on-failure, 5 starts)
  stop_grace_period: 5s
  user: "65534:65534"        # nobody: the services need no privilege to replay
  networks: [wsr]
  volumes:
    - team:/team:ro
    - ./dds:/dds:ro
  depends_on:
    setup:
      condition: service_completed_successfully

services:
  # One-shot: simulate the scenario (unless a dataset is mounted) and write the robots' configs.
  setup:
    <<: *wsr-image
    command: ["sh", "/usr/share/wsr/compose/make-team.sh"]   # deploy/compose/make-team.sh, installed
    environment:
      WSR_START_LEAD_S: "${WSR_START_LEAD_S:-20}"
      WSR_SCENARIO: /scenario/${WSR_SCENARIO_FILE:-default.yaml}
    volumes:
      - team:/team
      - ./team:/templates:ro
      - ${WSR_SCENARIO_DIR:-../../config/scenarios}:/scenario:ro
    networks: [wsr]

  # Fast DDS Discovery Server (server id 0, port 11811), only with COMPOSE_PROFILES=discovery-server.
  discovery:
    <<: *wsr-image
    profiles: [discovery-server]
    command: ["fast-discovery-server", "-i", "0", "-l", "169.254.78.2", "-p", "11811"]
    init: true
    networks:
      wsr:
        ipv4_address: 169.254.78.2
  # ---- robot rx ----
  rx-pairing-service:
    <<: *wsr-service
    command: ["wsr-pairing-service", "--config", "/team/rx.yaml"]
  rx-aoa-engine:
    <<: *wsr-service
    command: ["wsr-aoa-engine", "--config", "/team/rx.yaml"]
  rx-localizer:
    <<: *wsr-service
    command: ["wsr-localizer", "--config", "/team/rx.yaml"]
  rx-csi-capture:
    <<: *wsr-service
    command: ["wsr-csi-capture", "--config", "/team/rx.yaml"]
  rx-pose-provider:
    <<: *wsr-service
    command: ["wsr-pose-provider", "--config", "/team/rx.yaml"]
  # ---- robot tx2 ----
  tx2-pairing-service:
    <<: *wsr-service
    command: ["wsr-pairing-service", "--config", "/team/tx2.yaml"]
  tx2-aoa-engine:
    <<: *wsr-service
    command: ["wsr-aoa-engine", "--config", "/team/tx2.yaml"]
  tx2-localizer:
    <<: *wsr-service
    command: ["wsr-localizer", "--config", "/team/tx2.yaml"]
  tx2-csi-capture:
    <<: *wsr-service
    command: ["wsr-csi-capture", "--config", "/team/tx2.yaml"]
  tx2-pose-provider:
    <<: *wsr-service
    command: ["wsr-pose-provider", "--config", "/team/tx2.yaml"]
  # ---- robot tx3 ----
  tx3-pairing-service:
    <<: *wsr-service
    command: ["wsr-pairing-service", "--config", "/team/tx3.yaml"]
  tx3-aoa-engine:
    <<: *wsr-service
    command: ["wsr-aoa-engine", "--config", "/team/tx3.yaml"]
  tx3-localizer:
    <<: *wsr-service
    command: ["wsr-localizer", "--config", "/team/tx3.yaml"]
  tx3-csi-capture:
    <<: *wsr-service
    command: ["wsr-csi-capture", "--config", "/team/tx3.yaml"]
  tx3-pose-provider:
    <<: *wsr-service
    command: ["wsr-pose-provider", "--config", "/team/tx3.yaml"]
  # ---- robot tx4 ----
  tx4-pairing-service:
    <<: *wsr-service
    command: ["wsr-pairing-service", "--config", "/team/tx4.yaml"]
  tx4-aoa-engine:
    <<: *wsr-service
    command: ["wsr-aoa-engine", "--config", "/team/tx4.yaml"]
  tx4-localizer:
    <<: *wsr-service
    command: ["wsr-localizer", "--config", "/team/tx4.yaml"]
  tx4-csi-capture:
    <<: *wsr-service
    command: ["wsr-csi-capture", "--config", "/team/tx4.yaml"]
  tx4-pose-provider:
    <<: *wsr-service
    command: ["wsr-pose-provider", "--config", "/team/tx4.yaml"]
  # Asks rx for its bearing to every neighbour (next motion window) and prints the answers, then the
  # localizer's updates for that window (one per bearing it receives: 1, 2, then 3 rays). One request
  # per neighbour, in parallel: `wsr request` without --neighbour cannot know how many answers to
  # expect and waits out its whole timeout.
  bearings:
    <<: *wsr-service
    command:
      - sh
      - -c
      - >-
        pids=; for n in tx2 tx3 tx4; do wsr request --robot rx --neighbour $$n --mode next --timeout 120 & pids="$$pids $$!"; done;
        rc=0; for p in $$pids; do wait $$p || rc=1; done;
        [ $$rc = 0 ] && wsr echo rt/wsr/rx/localization --count 3 --timeout 30
    restart: "no"

networks:
  wsr:
    ipam:
      config:
        - subnet: 169.254.78.0/24
          gateway: 169.254.78.1
          ip_range: 169.254.78.128/25   # dynamic addresses; .2 (discovery) stays free for its fixed one

volumes:
  team:
