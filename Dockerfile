# The `shutter` binary with its assets and lavapipe (Mesa's CPU Vulkan) on Debian 12, for
# the farm (docs/farm.md): `docker build -t shutter:0.1.0 .`
FROM rust:1.95-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked -p shutter-cli

FROM debian:bookworm-slim
RUN apt-get update \
    && apt-get install -y --no-install-recommends libvulkan1 mesa-vulkan-drivers \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/target/release/shutter /usr/local/bin/shutter
COPY assets /opt/shutter/assets
WORKDIR /frames
CMD ["shutter", "--help"]
