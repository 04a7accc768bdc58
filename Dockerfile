# sloshd, the sloshing simulation service, on Debian 12 with the same packages and install script
# as README.md (scripts/install-deps.sh, shared with .ci/run, so that they cannot drift).
#
#   docker build -t slosh .
#   docker run -p 8080:8080 -v slosh-data:/var/lib/slosh slosh
#   curl http://127.0.0.1:8080/healthz
FROM debian:12
WORKDIR /opt/slosh
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# the README's build (scripts/build.sh, Release, with the test suite), then the two programs
RUN bash scripts/build.sh \
    && install -m 0755 build/server/sloshd /usr/local/bin/sloshd \
    && install -m 0755 build/cli/slosh /usr/local/bin/slosh
# a non-root user owning the data directory; records, jobs and results live in the volume
RUN useradd --system --user-group --home-dir /var/lib/slosh --create-home --shell /usr/sbin/nologin slosh
USER slosh
WORKDIR /var/lib/slosh
VOLUME ["/var/lib/slosh"]
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
# SIGTERM (docker stop) stops sloshd cleanly: running jobs are queued again for the next start
CMD ["sloshd", "--host", "0.0.0.0", "--port", "8080", "--data-dir", "/var/lib/slosh"]
