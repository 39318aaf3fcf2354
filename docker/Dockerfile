# One image holds the launcher, the coupler and both solvers (the launcher starts them as
# processes). The packages come from the same list as a host install: ./mpsfem setup.
#   podman --runtime runc build --network=host --ulimit nofile=1024:1024 --ulimit nproc=4096:4096 \
#       --build-arg BASE=localhost/debian:bookworm -t mpsfem -f docker/Dockerfile .
#   podman --runtime runc run --rm --network=host --ulimit nofile=1024:1024 --ulimit nproc=4096:4096 \
#       localhost/mpsfem run                    # the default case (cases/small_wave_plate.toml), about 2.5 min
# (runc, host networking and the raised ulimits are what rootless podman needs on a small shared VM; behind a
# TLS proxy add
#  --volume /etc/ssl/certs/ca-certificates.crt:/etc/ssl/certs/host-ca.crt:ro --build-arg PIP_CERT=/etc/ssl/certs/host-ca.crt)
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
