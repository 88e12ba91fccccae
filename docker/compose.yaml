# The scale-out set-up on one host: the API, RQ workers and Redis, sharing the data folder on a volume.
#   docker compose -f docker/compose.yaml up --build --scale worker=2
# The API answers on http://localhost:8000 (docs at /docs). Set DROPLAB_TOKEN to guard POST and DELETE.
services:
  redis:
    image: redis:7
    command: ["redis-server", "--appendonly", "yes"]
    volumes: ["redis:/data"]
  api:
    build: {context: .., dockerfile: docker/Dockerfile}
    command: ["droplab", "serve", "--host", "0.0.0.0", "--port", "8000", "--queue", "redis://redis:6379/0"]
    environment:
      DROPLAB_TOKEN: ${DROPLAB_TOKEN:-}
    ports: ["8000:8000"]
    volumes: ["data:/data"]
    depends_on: [redis]
  worker:
    build: {context: .., dockerfile: docker/Dockerfile}
    command: ["droplab", "worker", "--queue", "redis://redis:6379/0"]
    environment:
      NUMBA_NUM_THREADS: ${DROPLAB_WORKER_THREADS:-2}
    volumes: ["data:/data"]
    depends_on: [redis, api]
    stop_grace_period: 60s
volumes:
  data:
  redis:
