# glint in a container (docs/install.md, "Installing"): `docker build -t glint .` builds glint's .deb on Debian 12 and
# installs it, with the Debian runtime packages it depends on, into a clean Debian 12 image. The image runs
# `glint batch` as the Kubernetes Indexed Job of docs/batch.md expects: glint on the PATH, work in /data.
FROM debian:12 AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build pkg-config dpkg-dev file \
      libegl-dev libgl-dev libgles-dev libosmesa6-dev libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev \
      libopenimageio-dev libpng-dev zlib1g-dev libjpeg-dev libwebp-dev libdraco-dev libmeshoptimizer-dev libopenexr-dev \
      libcli11-dev libfmt-dev \
    && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DGLINT_BUILD_TESTS=OFF -DGLINT_BUILD_BENCHMARKS=OFF \
    && cmake --build /build --target glint \
    && cd /build && cpack -G DEB

FROM debian:12
COPY --from=build /build/glint_*.deb /tmp/
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends /tmp/glint_*.deb \
    && rm -rf /var/lib/apt/lists/* /tmp/glint_*.deb \
    && glint probe
WORKDIR /data
ENTRYPOINT ["glint"]
CMD ["--help"]
