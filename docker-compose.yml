# Word2Wave on containers. Each service runs the same command as under `w2w run`
# (entrypoint `w2w`, command = the service's name) with its settings in W2W_* variables.
# The router is the official Zenoh router image. Point the translator at a shore router by
# setting W2W_TRANSLATOR_CONNECT (e.g. tcp/shore.example:7447) when you bring the stack up.
name: word2wave

x-w2w: &w2w
  build: .
  image: word2wave:latest
  restart: unless-stopped
  depends_on:
    router:
      condition: service_started
  environment: &w2w-env
    W2W_VESSEL: ${W2W_VESSEL:-local}
    W2W_CONNECT: ${W2W_CONNECT:-tcp/router:7447}
  volumes:
    - models:/app/models

services:
  router:
    image: eclipse/zenoh:1.10.2
    restart: unless-stopped
    command: ["--listen", "tcp/0.0.0.0:7447", "--no-multicast-scouting"]
    ports:
      - "7447:7447"

  translator:
    <<: *w2w
    command: ["translator"]
    environment:
      <<: *w2w-env
      W2W_CONNECT: ${W2W_TRANSLATOR_CONNECT:-tcp/router:7447}
      W2W_NAME: default
    healthcheck:
      test: ["CMD", "w2w", "alive", "translator", "default"]
      interval: 10s
      timeout: 5s
      retries: 6

  planner:
    <<: *w2w
    command: ["planner"]
    healthcheck:
      test: ["CMD", "w2w", "alive", "planner", "default"]
      interval: 10s
      timeout: 5s
      retries: 6

  asr:
    <<: *w2w
    command: ["asr"]
    environment:
      <<: *w2w-env
      W2W_VOSK_MODEL: /app/models/vosk-model-small-en-us-0.15
    healthcheck:
      test: ["CMD", "w2w", "alive", "asr", "default"]
      interval: 10s
      timeout: 5s
      retries: 6

  recorder:
    <<: *w2w
    command: ["recorder"]
    environment:
      <<: *w2w-env
      W2W_NAME: recorder
      W2W_DIR: /app/recordings
    volumes:
      - recordings:/app/recordings
    healthcheck:
      test: ["CMD", "w2w", "alive", "recorder", "recorder"]
      interval: 10s
      timeout: 5s
      retries: 6

  ui:
    <<: *w2w
    command: ["ui"]
    environment:
      <<: *w2w-env
      W2W_NAME: ui
      W2W_HOST: 0.0.0.0
      W2W_PORT: "8000"
    ports:
      - "8000:8000"
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/health', timeout=4)"]
      interval: 10s
      timeout: 5s
      retries: 6

volumes:
  recordings: {}
  models: {}
