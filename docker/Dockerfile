# One image for the API and the workers: `droplab serve` or `droplab worker` (see compose.yaml and docs/service.md).
FROM python:3.11-slim
ENV PYTHONUNBUFFERED=1 \
    DROPLAB_DATA=/data \
    NUMBA_CACHE_DIR=/data/numba-cache
WORKDIR /src
COPY pyproject.toml README.md ./
COPY engine engine
COPY jobs jobs
COPY server server
COPY web web
COPY materials materials
COPY cases cases
RUN pip install --no-cache-dir . && useradd --create-home --uid 1000 droplab && mkdir -p /data && chown droplab /data
USER droplab
VOLUME /data
EXPOSE 8000
CMD ["droplab", "serve", "--host", "0.0.0.0", "--port", "8000"]
