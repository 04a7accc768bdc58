# slosh on Debian 12 with the same packages and install script as README.md.
FROM debian:12
WORKDIR /opt/slosh
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN bash scripts/build.sh && install -m 0755 build/cli/slosh /usr/local/bin/slosh
RUN useradd --system --create-home --home-dir /var/lib/slosh slosh
USER slosh
WORKDIR /var/lib/slosh
VOLUME ["/var/lib/slosh"]
# The service (sloshd) will listen here; until then the image runs the command-line runner.
EXPOSE 8080
ENTRYPOINT ["slosh"]
CMD ["run", "--default", "-o", "/var/lib/slosh/result.h5", "--json", "/var/lib/slosh/result.json"]
