# One image holds the launcher, the coupler and both solvers (the launcher starts them as
# processes). The packages come from the same list as a host install: ./mpsfem setup.
#   podman --runtime runc build --network=host --build-arg BASE=localhost/debian:bookworm \
#       -t mpsfem -f docker/Dockerfile .
#   podman --runtime runc run --rm --network=host mpsfem run        # the demo
ARG BASE=debian:bookworm-slim
FROM ${BASE}
RUN apt-get update && apt-get install -y --no-install-recommends python3 python3-venv ca-certificates \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/mpsfem
COPY . .
RUN ./mpsfem setup && rm -rf /var/lib/apt/lists/*
ENTRYPOINT ["./mpsfem"]
CMD ["run"]
