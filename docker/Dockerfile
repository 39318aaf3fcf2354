# One image holds the launcher, the coupler and both solvers (the launcher starts them as
# processes). The packages come from the same list as a host install: ./mpsfem setup.
#   podman --runtime runc build --network=host --build-arg BASE=localhost/debian:bookworm \
#       -t mpsfem -f docker/Dockerfile .
#   podman --runtime runc run --rm --network=host mpsfem run        # the demo
ARG BASE=debian:bookworm-slim
FROM ${BASE}
# Where the package registries sit behind a TLS proxy: mount its CA bundle into the build
# and pass its path here (pip reads PIP_CERT); unset, pip uses its own CA list.
ARG PIP_CERT
RUN apt-get update && apt-get install -y --no-install-recommends python3 python3-venv ca-certificates \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/mpsfem
COPY . .
RUN ./mpsfem setup && rm -rf /var/lib/apt/lists/*
ENTRYPOINT ["./mpsfem"]
CMD ["run"]
