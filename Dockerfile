# howl-server as a container image, for an Agones Fleet (deploy/agones/) or plain Docker:
#   docker build -t howl-server .
#   docker run --rm -p 7777:7777/udp howl-server
# Two stages: Debian 12 with the server's build dependencies, then a slim Debian 12 with only
# the shared libraries the binary loads.

FROM debian:bookworm AS build
# The server's share of scripts/install-deps.sh. Left out: the client's GLFW, epoxy, ImGui and GL
# (-DHOWL_BUILD_CLIENT=OFF), GTest, Google Benchmark and Python (-DHOWL_BUILD_TESTS=OFF), and
# clang, qstat and Xvfb, which only the tests use. libcpp-httplib-dev brings libssl-dev,
# zlib1g-dev and libbrotli-dev, whose pkg-config files its own refers to.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build pkg-config \
      libenet-dev libglm-dev libcereal-dev libtinygltf-dev nlohmann-json3-dev libstb-dev \
      libpng-dev libturbojpeg0-dev \
      libcli11-dev libcpp-httplib-dev \
 && rm -rf /var/lib/apt/lists/*
# The default --level is compiled in as <source>/assets/levels/arena.gltf, so the source lives
# where the runtime stage puts the levels.
WORKDIR /opt/howl
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DHOWL_BUILD_CLIENT=OFF -DHOWL_BUILD_TESTS=OFF \
 && cmake --build build --target howl-server

FROM debian:bookworm-slim
# What `ldd howl-server` lists, by package: libenet.so.7 (libenet7), libtinygltf.so.2d
# (libtinygltf2d), libstb.so.0 (libstb0), libpng16.so.16
# (libpng16-16), libturbojpeg.so.0 (libturbojpeg0), libcpp-httplib.so.0.11 (libcpp-httplib0.11, which
# pulls in libssl3, zlib1g and libbrotli1 for libssl, libcrypto, libz and libbrotli*), and
# libstdc++.so.6, libgcc_s, libc and libm (libstdc++6, libgcc-s1, libc6, already in the base).
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libenet7 libtinygltf2d libstb0 libpng16-16 libturbojpeg0 libcpp-httplib0.11 libstdc++6 \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --gid 10001 howl \
 && useradd --uid 10001 --gid 10001 --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin howl
COPY --from=build /opt/howl/build/bin/howl-server /usr/local/bin/howl-server
# The server reads only the level (its .gltf and .bin); characters and shaders are the client's.
COPY --from=build /opt/howl/assets/levels /opt/howl/assets/levels
# Numeric, so Kubernetes' runAsNonRoot can check it without reading /etc/passwd.
USER 10001:10001
EXPOSE 7777/udp
# Exec form: howl-server is PID 1 and gets SIGTERM itself (it tells its clients, sends Agones
# Shutdown and exits 0). Flags go in CMD, or the pod's args, so they can be replaced whole:
# each flag may be given once.
ENTRYPOINT ["/usr/local/bin/howl-server"]
CMD ["--port", "7777"]
