# The classroom image: the web app, the REST API and the docs on one port.
#   docker build -t cartpole-ftc .
#   docker run --rm -p 8000:8000 cartpole-ftc
FROM python:3.11-slim-bookworm

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    NUMBA_CACHE_DIR=/var/cache/cartpole-ftc/numba \
    CARTPOLE_FTC_PAGE_PROCESSES=0

RUN useradd --create-home --uid 10001 app \
 && mkdir -p "$NUMBA_CACHE_DIR" \
 && chown app "$NUMBA_CACHE_DIR"

WORKDIR /opt/cartpole-ftc
COPY pyproject.toml README.md ./
COPY server ./server
COPY web ./web
RUN pip install . && rm -rf /opt/cartpole-ftc/server /opt/cartpole-ftc/web

USER app
# Compile the simulation loop once, now, so that the first request is as fast as later ones.
RUN python -c "from cartpole_ftc import simulate; simulate({'preset': 'scenario-2'}); simulate({'preset': 'lqr-baseline'})"

EXPOSE 8000
# The page processes (one per core) load the app before the server answers.
HEALTHCHECK --interval=10s --timeout=3s --start-period=30s --retries=3 \
  CMD ["python", "-c", "import urllib.request, sys; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/api/health', timeout=2).status != 200)"]
CMD ["cartpole-ftc", "serve", "--host", "0.0.0.0", "--port", "8000"]
