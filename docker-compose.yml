# Word2Wave on containers. GENERATED from shared/manifest.py by `w2w compose -o docker-compose.yml`:
# edit the manifest, not this file (a test checks that they agree).
#
# Each service runs the same command as under `w2w run` (entrypoint `w2w`, command = the service's
# name) with its settings in W2W_* variables. The router is the official Zenoh router image,
# configured by deploy/generated/router-<profile>.json5.
#
# One variable picks the deployment profile (deploy/profiles/): which services start, and the
# settings they share (deploy/compose/<profile>.env):
#   docker compose up                          local: everything here, plain TCP
#   COMPOSE_PROFILES=shore docker compose up   router + translator, TLS
#   COMPOSE_PROFILES=vessel docker compose up  router + planner, vehicle, ui, asr, recorder, TLS to shore
# The vehicle service dials W2W_VEHICLE_URL (e.g. W2W_VEHICLE_URL=udp:0.0.0.0:14550 for ArduSub).
# The secure profiles need, once: `w2w certs init deploy/certs --host <shore address>` and
# `W2W_ROUTER_LISTEN=tls/0.0.0.0:7447 w2w profile <profile> --router-config --certs-at /certs \
#    > deploy/generated/router-<profile>.json5` (and W2W_SHORE=tls/<shore address>:7447 for the
# vessel). See the README, "Shore and vessel".

name: "word2wave"

services:
  router:
    image: "eclipse/zenoh:1.10.2"
    restart: "on-failure:5"
    command: ["-c", "/etc/w2w/router.json5"]
    volumes:
      - "./deploy/generated/router-${COMPOSE_PROFILES:-local}.json5:/etc/w2w/router.json5:ro"
      - "./deploy/certs:/certs:ro"
    ports:
      - "7447:7447"

  recorder:
    build: "."
    image: "word2wave:latest"
    restart: "on-failure:5"
    depends_on:
      router:
        condition: "service_started"
    profiles: ["local", "vessel"]
    command: ["recorder"]
    env_file: "deploy/compose/${COMPOSE_PROFILES:-local}.env"
    environment:
      W2W_VESSEL: "${W2W_VESSEL:-local}"
      W2W_NAME: "recorder"
      W2W_DIR: "/app/recordings"
    volumes:
      - "models:/app/models"
      - "./deploy/certs:/certs:ro"
      - "recordings:/app/recordings"
    healthcheck:
      test: ["CMD", "w2w", "alive", "recorder", "recorder"]
      interval: "10s"
      timeout: "5s"
      retries: 6

  translator:
    build: "."
    image: "word2wave:latest"
    restart: "on-failure:5"
    depends_on:
      router:
        condition: "service_started"
    profiles: ["local", "shore"]
    command: ["translator"]
    env_file: "deploy/compose/${COMPOSE_PROFILES:-local}.env"
    environment:
      W2W_VESSEL: "${W2W_VESSEL:-local}"
      W2W_NAME: "default"
    volumes:
      - "models:/app/models"
      - "./deploy/certs:/certs:ro"
    healthcheck:
      test: ["CMD", "w2w", "alive", "translator", "default"]
      interval: "10s"
      timeout: "5s"
      retries: 6

  planner:
    build: "."
    image: "word2wave:latest"
    restart: "on-failure:5"
    depends_on:
      router:
        condition: "service_started"
    profiles: ["local", "vessel"]
    command: ["planner"]
    env_file: "deploy/compose/${COMPOSE_PROFILES:-local}.env"
    environment:
      W2W_VESSEL: "${W2W_VESSEL:-local}"
      W2W_NAME: "default"
      W2W_STATE_DIR: "/app/state"
    volumes:
      - "models:/app/models"
      - "./deploy/certs:/certs:ro"
      - "state:/app/state"
    healthcheck:
      test: ["CMD", "w2w", "alive", "planner", "default"]
      interval: "10s"
      timeout: "5s"
      retries: 6

  vehicle:
    build: "."
    image: "word2wave:latest"
    restart: "on-failure:5"
    depends_on:
      router:
        condition: "service_started"
    profiles: ["local", "vessel"]
    command: ["vehicle", "serve"]
    env_file: "deploy/compose/${COMPOSE_PROFILES:-local}.env"
    environment:
      W2W_VESSEL: "${W2W_VESSEL:-local}"
      W2W_NAME: "default"
      W2W_VEHICLE_URL: "${W2W_VEHICLE_URL:-}"
    volumes:
      - "models:/app/models"
      - "./deploy/certs:/certs:ro"
    healthcheck:
      test: ["CMD", "w2w", "alive", "vehicle", "default"]
      interval: "10s"
      timeout: "5s"
      retries: 6

  asr:
    build: "."
    image: "word2wave:latest"
    restart: "on-failure:5"
    depends_on:
      router:
        condition: "service_started"
    profiles: ["local", "vessel"]
    command: ["asr"]
    env_file: "deploy/compose/${COMPOSE_PROFILES:-local}.env"
    environment:
      W2W_VESSEL: "${W2W_VESSEL:-local}"
      W2W_NAME: "default"
      W2W_VOSK_MODEL: "/app/models/vosk-model-small-en-us-0.15"
    volumes:
      - "models:/app/models"
      - "./deploy/certs:/certs:ro"
    healthcheck:
      test: ["CMD", "w2w", "alive", "asr", "default"]
      interval: "10s"
      timeout: "5s"
      retries: 6

  ui:
    build: "."
    image: "word2wave:latest"
    restart: "on-failure:5"
    depends_on:
      router:
        condition: "service_started"
    profiles: ["local", "vessel"]
    command: ["ui"]
    env_file: "deploy/compose/${COMPOSE_PROFILES:-local}.env"
    environment:
      W2W_VESSEL: "${W2W_VESSEL:-local}"
      W2W_NAME: "ui"
      W2W_HOST: "0.0.0.0"
      W2W_PORT: "8000"
    volumes:
      - "models:/app/models"
      - "./deploy/certs:/certs:ro"
    ports:
      - "8000:8000"
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/health', timeout=4)"]
      interval: "10s"
      timeout: "5s"
      retries: 6

volumes:
  recordings: {}
  models: {}
  state: {}
