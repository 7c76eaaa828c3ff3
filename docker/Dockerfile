# Multi-stage image of the pipeline's executables (Debian bookworm).
#   docker build -f docker/Dockerfile -t reloc .
#   docker run --rm reloc sensor-simulator --describe
# The build stage has the Debian build packages; the runtime stage only the shared libraries and
# build/bin + build/share (profiles and scenarios, found beside the executables).
# Not built on the development machines (they have no Docker engine); see docker/README.md.
FROM debian:bookworm AS build
RUN apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      build-essential cmake ninja-build pkg-config python3 \
      libfastrtps-dev libfastcdr-dev fastddsgen libeigen3-dev libprotobuf-dev protobuf-compiler \
      libspdlog-dev libcli11-dev libnanoflann-dev libgtest-dev libgmock-dev libbenchmark-dev \
      libzstd-dev zlib1g-dev libwebsocketpp-dev libboost-dev nlohmann-json3-dev \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DRELOC_BUILD_TESTS=OFF \
      -DRELOC_BUILD_BENCH=OFF \
    && cmake --build /build \
    && mkdir -p /opt/reloc && cp -r /build/bin /build/share /opt/reloc/

FROM debian:bookworm-slim AS runtime
RUN apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libprotobuf32 libspdlog1.10 libzstd1 zlib1g fastdds-tools \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/reloc /opt/reloc
ENV PATH=/opt/reloc/bin:$PATH
CMD ["sensor-simulator", "--help"]
